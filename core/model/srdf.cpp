#include "core/model/srdf.hpp"

#include <tinyxml2.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>

#include "core/common/error.hpp"

namespace hg {
namespace {

std::string srdfAttribute(const tinyxml2::XMLElement* e, const char* name) {
  const char* value = e->Attribute(name);
  return value ? value : "";
}

std::string limitText(double v) {
  std::ostringstream text;
  text.precision(4);
  text << v;
  return text.str();
}

}  // namespace

std::vector<NamedPose> parseSrdf(const std::string& text, const std::string& origin,
                                 const RobotModel& model) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(text.c_str(), text.size()) != tinyxml2::XML_SUCCESS)
    throw LoadError(origin, doc.ErrorLineNum(), "xml",
                    std::string("malformed XML: ") + doc.ErrorName());
  const tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
  if (!robot) throw LoadError(origin, 1, "robot", "no <robot> root element");
  std::vector<NamedPose> poses;
  std::set<std::string> names;
  for (auto* state = robot->FirstChildElement("group_state"); state;
       state = state->NextSiblingElement("group_state")) {
    NamedPose pose;
    pose.name = srdfAttribute(state, "name");
    pose.group = srdfAttribute(state, "group");
    const std::string element = "group_state '" + pose.name + "'";
    if (pose.name.empty())
      throw LoadError(origin, state->GetLineNum(), "group_state", "missing name attribute");
    if (!names.insert(pose.name).second)
      throw LoadError(origin, state->GetLineNum(), element, "a second group state of that name");
    std::set<std::string> joints;
    for (auto* j = state->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
      const std::string name = srdfAttribute(j, "name");
      const std::string where = element + " joint '" + name + "'";
      const int index = model.jointIndex(name);
      if (index < 0 || !model.joints[index].isMovable())
        throw LoadError(origin, j->GetLineNum(), where,
                        "not a movable joint of the model '" + model.name + "'");
      if (!joints.insert(name).second)
        throw LoadError(origin, j->GetLineNum(), where, "named twice in the group state");
      const std::string written = srdfAttribute(j, "value");
      char* end = nullptr;
      const double value = std::strtod(written.c_str(), &end);
      if (written.empty() || *end != '\0' || !std::isfinite(value))
        throw LoadError(origin, j->GetLineNum(), where,
                        "value '" + written + "' is not a finite number");
      const Joint& joint = model.joints[index];
      if (value < joint.lower || value > joint.upper)
        throw LoadError(origin, j->GetLineNum(), where,
                        "value " + limitText(value) + " is outside the joint's limits [" +
                            limitText(joint.lower) + ", " + limitText(joint.upper) + "]");
      pose.joints.emplace_back(name, value);
    }
    if (pose.joints.empty())
      throw LoadError(origin, state->GetLineNum(), element, "names no joint");
    poses.push_back(std::move(pose));
  }
  return poses;
}

std::vector<NamedPose> loadSrdf(const std::filesystem::path& file, const RobotModel& model) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw LoadError(file.string(), 0, "file", "cannot open the SRDF");
  std::stringstream text;
  text << in.rdbuf();
  return parseSrdf(text.str(), file.string(), model);
}

std::filesystem::path srdfBeside(const std::filesystem::path& model_file) {
  std::string stem = model_file.filename().string();
  for (const char* suffix : {".urdf.xacro", ".xacro", ".urdf"})
    if (stem.size() > std::strlen(suffix) &&
        stem.compare(stem.size() - std::strlen(suffix), std::string::npos, suffix) == 0) {
      stem.resize(stem.size() - std::strlen(suffix));
      break;
    }
  const std::filesystem::path folder = model_file.parent_path();
  for (const std::filesystem::path& candidate :
       {folder / (stem + ".srdf"), folder.parent_path() / "config" / (stem + ".srdf")}) {
    std::error_code ec;
    if (std::filesystem::is_regular_file(candidate, ec)) return candidate;
  }
  return {};
}

}  // namespace hg
