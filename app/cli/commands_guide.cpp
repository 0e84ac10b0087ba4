// handguide-cli guide: link push/pull over a recorded hand track, one JSON line per frame.
#include "app/cli/command.hpp"
#include "app/cli/guidance_options.hpp"
#include "app/cli/json_output.hpp"
#include "app/cli/robot_loading.hpp"
#include "core/common/error.hpp"
#include "core/guidance/hand_track.hpp"

namespace hg::cli {
namespace {

const char* sampleName(HandSample sample) {
  switch (sample) {
    case HandSample::Accepted:
      return "accepted";
    case HandSample::NotFinite:
      return "not_finite";
    case HandSample::Jump:
      return "jump";
  }
  return "accepted";
}

nlohmann::json reportJson(const GuidanceOutput& out) {
  nlohmann::json joints = nlohmann::json::array();
  for (int k = 0; k < out.report.steps; ++k) {
    const JointStep& step = out.report.joints[k];
    joints.push_back({{"joint", step.joint},
                      {"requested", step.requested_rad},
                      {"applied", step.applied_rad},
                      {"capped", step.capped},
                      {"clamped", step.clamped},
                      {"skipped_on_axis", step.skipped_on_axis}});
  }
  return {{"sample", sampleName(out.sample)},
          {"joints", joints},
          {"residual_m", out.report.residual_m},
          {"chain_exhausted", out.report.chain_exhausted}};
}

int guide(const std::vector<std::string>& argv) {
  auto options = robotOptions();
  options.merge(guidanceOptions());
  options.insert({"joints", "track"});
  const Arguments args(argv, options, {"report"});
  const LoadedRobot robot = loadRobot(args, /*load_meshes=*/true);
  const auto& kin = robot.kinematics;
  const Eigen::VectorXd q0 = jointsOption(args, "joints", robot.model, kin);
  if (!kin.withinLimits(q0)) throw UsageError("--joints lies outside the joint limits");
  const std::string track_file = args.require("track");
  const std::vector<HandTrackFrame> track = loadHandTrack(track_file);
  // Validate every link name before anything moves.
  std::vector<int> frames;
  for (std::size_t i = 0; i < track.size(); ++i) {
    const int frame = track[i].link.empty() ? -1 : kin.frameIndex(track[i].link);
    if (!track[i].link.empty() && frame < 0)
      throw LoadError(
          track_file, 0, "link",
          "the model has no link '" + track[i].link + "' (frame " + std::to_string(i + 1) + ")");
    frames.push_back(frame);
  }

  GuidanceEngine engine(robot.model, kin, guidanceSettings(args));
  engine.reset(q0);
  const bool report = args.flag("report");
  for (std::size_t i = 0; i < track.size(); ++i) {
    const GuidanceOutput out =
        engine.processHand({track[i].time_s, track[i].hand, track[i].hold, frames[i]});
    nlohmann::json line = {
        {"t", track[i].time_s},
        {"link", out.held_frame >= 0 ? nlohmann::json(kin.link_names[out.held_frame])
                                     : nlohmann::json(nullptr)},
        {"q", array(engine.joints())}};
    if (report) line["report"] = reportJson(out);
    printJson(line);
  }
  return 0;
}

}  // namespace

namespace {

std::vector<Command> guideCommands() {
  return {
      {"guide", "link push/pull over a hand track (one JSON line per frame)",
       "usage: handguide-cli guide [MODEL] --joints q0 --track FILE [options]\n\n"
       "Replays FILE (JSON lines {\"t\", \"hand\": [x,y,z], \"hold\", \"link\"?} in the base\n"
       "frame) through the link push/pull rules and prints {t, link, q} per frame; link is\n"
       "null when nothing is held. Targets are raw: limits beyond position belong to serve.\n\n"
       "Options:\n" +
           guidanceOptionsHelp() +
           "  --report             add the per-frame report (moved, capped, clamped, skipped)\n" +
           robotOptionsHelp(),
       guide}};
}

const CommandRegistrar registrar(guideCommands());

}  // namespace
}  // namespace hg::cli
