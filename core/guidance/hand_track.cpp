#include "core/guidance/hand_track.hpp"

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/common/error.hpp"

namespace hg {

std::vector<HandTrackFrame> parseHandTrack(const std::string& text, const std::string& origin) {
  std::vector<HandTrackFrame> frames;
  std::istringstream lines(text);
  std::string line;
  int number = 0;
  double previous_time = -std::numeric_limits<double>::infinity();
  while (std::getline(lines, line)) {
    ++number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(line);
    } catch (const nlohmann::json::parse_error& e) {
      throw LoadError(origin, number, "track line", std::string("not JSON: ") + e.what());
    }
    if (!j.is_object()) throw LoadError(origin, number, "track line", "not a JSON object");
    HandTrackFrame frame;
    const auto t = j.find("t");
    if (t == j.end() || !t->is_number())
      throw LoadError(origin, number, "t", "missing or not a number");
    frame.time_s = t->get<double>();
    if (frame.time_s < previous_time)
      throw LoadError(origin, number, "t",
                      "time goes backwards (" + std::to_string(frame.time_s) + " s after " +
                          std::to_string(previous_time) + " s)");
    previous_time = frame.time_s;
    const auto hand = j.find("hand");
    if (hand == j.end() || !hand->is_array() || hand->size() != 3)
      throw LoadError(origin, number, "hand", "needs [x, y, z]");
    for (int i = 0; i < 3; ++i) {
      if (!(*hand)[i].is_number())
        throw LoadError(origin, number, "hand",
                        "coordinate " + std::to_string(i) + " is not a number");
      frame.hand[i] = (*hand)[i].get<double>();
    }
    const auto hold = j.find("hold");
    if (hold == j.end() || !hold->is_boolean())
      throw LoadError(origin, number, "hold", "missing or not true/false");
    frame.hold = hold->get<bool>();
    const auto link = j.find("link");
    if (link != j.end() && !link->is_null()) {
      if (!link->is_string()) throw LoadError(origin, number, "link", "not a string");
      frame.link = link->get<std::string>();
    }
    frames.push_back(std::move(frame));
  }
  return frames;
}

std::vector<HandTrackFrame> loadHandTrack(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw LoadError(file.string(), 0, "track", "cannot open the file");
  std::stringstream text;
  text << in.rdbuf();
  return parseHandTrack(text.str(), file.string());
}

}  // namespace hg
