#include "app/cli/link_options.hpp"

namespace hg::cli {

HostPort hostPort(const std::string& text, const std::string& option) {
  HostPort result;
  try {
    splitHostPort(text, "--" + option, result.host, result.port);
  } catch (const LinkSpecError& e) {
    throw UsageError(e.what());
  }
  return result;
}

LinkSpec robotSpec(const std::string& text) {
  try {
    return parseLinkSpec(text);
  } catch (const LinkSpecError& e) {
    throw UsageError(e.what());
  }
}

std::unique_ptr<RobotLink> makeRobotLink(const std::string& spec, const KinematicModel& model,
                                         const MotionSettings& motion,
                                         const JointVector& sim_start) {
  LinkFactoryOptions options;
  options.sim_start = sim_start;
  return hg::makeRobotLink(robotSpec(spec), model, motion, options);
}

}  // namespace hg::cli
