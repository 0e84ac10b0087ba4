// handguide-cli guide on the KR 5 follows core/guidance/RULES.md (checked by an independent
// implementation on KDL) to 1e-6 rad on long random hand tracks for every link; with
// --min-lever 0.001 --max-step 0 it gives exactly the output of the paper's rules (recorded
// before the minimum lever and the cap), and it refuses bad rule values with one line.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "core/kinematics/kinematic_model.hpp"
#include "tests/support/cli_runner.hpp"
#include "tests/support/guidance_tracks.hpp"
#include "tests/support/push_pull_reference.hpp"
#include "tests/support/robots.hpp"
#include "tests/support/test_paths.hpp"

namespace hg {
namespace {

struct TrackFrame {
  double t;
  Eigen::Vector3d hand;
  bool hold;
};

/// A random walk near `link` with holds and releases; the track names the link on each line.
std::vector<TrackFrame> randomTrack(const Eigen::Vector3d& start, std::mt19937& rng, int n) {
  std::normal_distribution<double> step(0.0, 0.008);
  std::vector<TrackFrame> track;
  Eigen::Vector3d hand = start;
  bool hold = true;
  for (int i = 0; i < n; ++i) {
    if (i % 97 == 96) hold = !hold;  // release now and then
    hand += Eigen::Vector3d(step(rng), step(rng), step(rng));
    track.push_back({i / 60.0, hand, hold});
  }
  return track;
}

TEST(CliGuide, FollowsTheRulesOnLongRandomTracksForEveryLink) {
  const auto& kin = test::kr5().kinematics;
  const test::PushPullReference reference(test::kr5Urdf(), "base_link", "tool0", kin.lower,
                                          kin.upper);
  KinematicData data(kin);
  Eigen::VectorXd q0(6);
  q0 << 0.2, -1.4, 1.3, 0.4, 0.9, -0.3;
  forwardKinematics(kin, data, q0);
  std::mt19937 rng(2024);
  for (const std::string& link : kin.link_names) {
    const int frame = kin.frameIndex(link);
    const auto track =
        randomTrack(data.T_base_link[frame] * Eigen::Vector3d(0.04, 0.05, 0.03), rng, 1500);
    std::string text;
    for (const auto& f : track)
      text += nlohmann::json({{"t", f.t},
                              {"hand", {f.hand.x(), f.hand.y(), f.hand.z()}},
                              {"hold", f.hold},
                              {"link", link}})
                  .dump() +
              "\n";
    const auto file = test::writeTemp("guide/" + link + ".jsonl", text);
    std::string joints;
    for (int i = 0; i < 6; ++i) joints += (i ? "," : "") + std::to_string(q0[i]);
    const auto r = test::runCli({"guide", "--joints", joints, "--track", file.string()});
    ASSERT_EQ(r.status, 0) << r.err;
    const auto lines = r.lines();
    ASSERT_EQ(lines.size(), track.size());

    Eigen::VectorXd expected(6);
    for (int i = 0; i < 6; ++i) expected[i] = std::stod(std::to_string(q0[i]));
    for (std::size_t i = 0; i < track.size(); ++i) {
      if (i > 0 && track[i].hold && track[i - 1].hold)
        expected = reference.step(expected, link, track[i - 1].hand, track[i].hand);
      const auto j = nlohmann::json::parse(lines[i]);
      const auto q = j["q"].get<std::vector<double>>();
      for (int k = 0; k < 6; ++k)
        ASSERT_NEAR(q[k], expected[k], 1e-6) << link << " frame " << i << " joint " << k;
      if (track[i].hold)
        EXPECT_EQ(j["link"], link);
      else
        EXPECT_TRUE(j["link"].is_null());
    }
  }
}

TEST(CliGuide, ZonesDecideWhenTheTrackNamesNoLinkAndGainScales) {
  const auto& kin = test::kr5().kinematics;
  KinematicData data(kin);
  const Eigen::VectorXd q0 = test::kr5Home();
  forwardKinematics(kin, data, q0);
  // Grab the rotating column (link_1) off its axis and swing it about A1: only A1 can move.
  const int link_1 = kin.frameIndex("link_1");
  const Eigen::Vector3d grab = data.T_base_link[link_1] * Eigen::Vector3d(0.12, 0.0, -0.1);
  std::string text;
  for (int i = 0; i < 30; ++i) {
    const Eigen::Vector3d hand = Eigen::AngleAxisd(0.003 * i, Eigen::Vector3d::UnitZ()) * grab;
    text +=
        nlohmann::json({{"t", i * 0.02}, {"hand", {hand.x(), hand.y(), hand.z()}}, {"hold", true}})
            .dump() +
        "\n";
  }
  const auto file = test::writeTemp("guide/zones.jsonl", text);
  const std::string& joints = test::kr5HomeArgument();
  const auto full =
      test::runCli({"guide", "--joints", joints, "--track", file.string(), "--zones", "1.5"});
  const auto half = test::runCli({"guide", "--joints", joints, "--track", file.string(), "--zones",
                                  "1.5", "--gain", "0.5", "--report"});
  ASSERT_EQ(full.status, 0) << full.err;
  ASSERT_EQ(half.status, 0) << half.err;
  const auto last_full = nlohmann::json::parse(full.lines().back());
  const auto last_half = nlohmann::json::parse(half.lines().back());
  EXPECT_EQ(last_full["link"], "link_1");
  const double a1_full = last_full["q"][0].get<double>(), a1_half = last_half["q"][0].get<double>();
  // A1's axis points down in this URDF (link_1 is flipped, as in ROS-Industrial's KR 5), so a
  // swing counter-clockwise about the world z axis is a negative A1 angle.
  EXPECT_NEAR(a1_full, -0.003 * 29, 1e-9);
  EXPECT_NEAR(a1_half, 0.5 * a1_full, 1e-9);
  EXPECT_TRUE(last_half.contains("report"));
}

/// The q of every line of `guide`'s output.
std::vector<std::vector<double>> outputJoints(const test::CliResult& r) {
  std::vector<std::vector<double>> joints;
  for (const auto& line : r.lines())
    joints.push_back(nlohmann::json::parse(line)["q"].get<std::vector<double>>());
  return joints;
}

// tests/data/guidance/forearm_track.jsonl: 1250 frames at 60 Hz from kForearmJoints, every line
// naming its link: 200 frames of 4 mm steps (σ per axis) from 2 cm off the forearm's (A4) axis,
// then 150 frames of 8 mm steps from a point on each of link_1 … link_6 and tool0; the last frame
// of each segment releases. forearm_track.paper_guide.jsonl is `guide --joints kForearmJoints
// --track forearm_track.jsonl` as it printed before the minimum lever and the cap (commit
// 8fc6483), forearm_track.paper_reference.jsonl the reference's joints after each frame at the
// same commit.
const std::string kForearmJoints = "0.2,-1.4,1.3,0.4,0.9,-0.3";

TEST(CliGuide, PaperRulesGiveExactlyTheOldOutput) {
  const auto track = test::dataDir() / "guidance/forearm_track.jsonl";
  const auto paper = test::runCli({"guide", "--joints", kForearmJoints, "--track", track.string(),
                                   "--min-lever", "0.001", "--max-step", "0"});
  ASSERT_EQ(paper.status, 0) << paper.err;
  EXPECT_EQ(paper.out,
            test::readText(test::dataDir() / "guidance/forearm_track.paper_guide.jsonl"));
  // The defaults do change it: the hand starts within the minimum lever of A4.
  const auto bounded =
      test::runCli({"guide", "--joints", kForearmJoints, "--track", track.string()});
  ASSERT_EQ(bounded.status, 0) << bounded.err;
  EXPECT_NE(bounded.out, paper.out);
  const auto paper_q = outputJoints(paper), bounded_q = outputJoints(bounded);
  ASSERT_EQ(paper_q.size(), bounded_q.size());
  // The paper's rules whip A4 in single frames near its axis; the defaults never step a joint
  // by more than 0.1 rad.
  double paper_worst = 0, bounded_worst = 0;
  for (std::size_t i = 1; i < paper_q.size(); ++i)
    for (int k = 0; k < 6; ++k) {
      paper_worst = std::max(paper_worst, std::abs(paper_q[i][k] - paper_q[i - 1][k]));
      bounded_worst = std::max(bounded_worst, std::abs(bounded_q[i][k] - bounded_q[i - 1][k]));
    }
  EXPECT_GT(paper_worst, 0.3);
  EXPECT_LE(bounded_worst, 0.1 + 1e-15);
}

TEST(CliGuide, TheReferenceUnderThePaperRulesIsExactlyTheOldReference) {
  const auto& kin = test::kr5().kinematics;
  const test::PushPullReference reference(test::kr5Urdf(), "base_link", "tool0", kin.lower,
                                          kin.upper);
  std::istringstream track(test::readText(test::dataDir() / "guidance/forearm_track.jsonl"));
  std::istringstream old(
      test::readText(test::dataDir() / "guidance/forearm_track.paper_reference.jsonl"));
  Eigen::VectorXd q(6);
  q << 0.2, -1.4, 1.3, 0.4, 0.9, -0.3;
  nlohmann::json previous;
  std::string line, old_line;
  int frames = 0;
  while (std::getline(track, line)) {
    const auto j = nlohmann::json::parse(line);
    if (frames > 0 && j["hold"].get<bool>() && previous["hold"].get<bool>() &&
        j["link"] == previous["link"])
      q = reference.step(
          q, j["link"].get<std::string>(),
          Eigen::Vector3d(previous["hand"][0].get<double>(), previous["hand"][1].get<double>(),
                          previous["hand"][2].get<double>()),
          Eigen::Vector3d(j["hand"][0].get<double>(), j["hand"][1].get<double>(),
                          j["hand"][2].get<double>()),
          test::kPaperRules);
    ASSERT_TRUE(std::getline(old, old_line)) << "frame " << frames;
    const auto expected = nlohmann::json::parse(old_line).get<std::vector<double>>();
    for (int k = 0; k < 6; ++k)
      ASSERT_EQ(q[k], expected[k]) << "frame " << frames << " joint " << k;
    previous = j;
    ++frames;
  }
  EXPECT_EQ(frames, 1250);
}

TEST(CliGuide, AHandNearTheForearmAxisMovesA4OnlyUnderThePaperRules) {
  // Issue 26: hold the forearm 2 cm off A4's axis and move 3 cm sideways in one frame.
  const auto& kin = test::kr5().kinematics;
  KinematicData data(kin);
  const Eigen::VectorXd q0 = test::kr5Home();
  forwardKinematics(kin, data, q0);
  const Eigen::Isometry3d& T_base_link4 = data.T_base_link[kin.frameIndex("link_4")];
  const Eigen::Vector3d h0 = T_base_link4 * Eigen::Vector3d(0.02, 0.0, -0.3);
  const Eigen::Vector3d h1 = h0 + T_base_link4.linear() * Eigen::Vector3d(0.0, 0.03, 0.0);
  std::string text;
  for (const auto& [t, h] : {std::pair{0.0, h0}, std::pair{1 / 60.0, h1}})
    text += nlohmann::json(
                {{"t", t}, {"hand", {h.x(), h.y(), h.z()}}, {"hold", true}, {"link", "link_4"}})
                .dump() +
            "\n";
  const auto file = test::writeTemp("guide/forearm.jsonl", text);
  const auto bounded = test::runCli(
      {"guide", "--joints", test::kr5HomeArgument(), "--track", file.string(), "--report"});
  const auto paper = test::runCli({"guide", "--joints", test::kr5HomeArgument(), "--track",
                                   file.string(), "--min-lever", "0.001", "--max-step", "0"});
  ASSERT_EQ(bounded.status, 0) << bounded.err;
  ASSERT_EQ(paper.status, 0) << paper.err;
  const auto last = nlohmann::json::parse(bounded.lines().back());
  EXPECT_EQ(last["q"][3].get<double>(), 0.0);  // A4 stays where it was
  EXPECT_EQ(last["report"]["joints"][0]["joint"], 3);
  EXPECT_EQ(last["report"]["joints"][0]["skipped_on_axis"], true);
  const double a4 = nlohmann::json::parse(paper.lines().back())["q"][3].get<double>();
  EXPECT_NEAR(a4, std::atan2(0.03, 0.02), 1e-9);  // 56.3°
}

TEST(CliGuide, BadRuleValuesNameTheOption) {
  const auto file =
      test::writeTemp("guide/one.jsonl", "{\"t\": 0, \"hand\": [0, 0, 1], \"hold\": true}\n");
  const std::pair<std::vector<std::string>, std::string> cases[] = {
      {{"--min-lever", "-0.01"}, "--min-lever must not be negative"},
      {{"--min-lever", "nan"}, "--min-lever: 'nan' is not a finite number"},
      {{"--max-step", "-0.1"}, "--max-step must not be negative"},
      {{"--max-step", "NaN"}, "--max-step: 'NaN' is not a finite number"},
  };
  for (const auto& [option, message] : cases) {
    std::vector<std::string> args = {"guide", "--joints", "0,0,0,0,0,0", "--track", file.string()};
    args.insert(args.end(), option.begin(), option.end());
    const auto r = test::runCli(args);
    EXPECT_EQ(r.status, 2) << option[0];
    EXPECT_EQ(r.err, "handguide-cli guide: " + message + "\n");
    EXPECT_TRUE(r.out.empty());
  }
  const auto serve = test::runCli({"serve", "--min-lever", "-1"});
  EXPECT_EQ(serve.err, "handguide-cli serve: --min-lever must not be negative\n");
  for (const std::string command : {"guide", "serve"}) {
    const auto help = test::runCli({command, "--help"});
    EXPECT_NE(help.out.find("--min-lever M"), std::string::npos) << command;
    EXPECT_NE(help.out.find("--max-step RAD"), std::string::npos) << command;
    EXPECT_NE(help.out.find("(default 0.03)"), std::string::npos) << command;
    EXPECT_NE(help.out.find("(default 0.1; 0: no cap)"), std::string::npos) << command;
  }
}

TEST(CliGuide, BadTrackLinesNameTheFileAndLine) {
  const auto file = test::writeTemp("guide/bad.jsonl",
                                    "{\"t\": 0, \"hand\": [0, 0, 1], \"hold\": true}\n{\"t\": 0.1, "
                                    "\"hand\": [0, 0], \"hold\": true}\n");
  const auto r = test::runCli({"guide", "--joints", "0,0,0,0,0,0", "--track", file.string()});
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.err, "handguide-cli guide: " + file.string() + ":2: hand: needs [x, y, z]\n");
  EXPECT_TRUE(r.out.empty());
}

}  // namespace
}  // namespace hg
