#pragma once
/// Hand tracks the end-to-end tests play (serve with a track, a headset, ROS hand topics),
/// `handguide-cli guide` as their oracle, and the limits serve's summary must keep. Needs
/// tests/support/cli_runner.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace hg::test {

/// A random walk on link_3 at 60 Hz from the home pose, held throughout, naming link_3.
std::filesystem::path link3Track(double seconds, unsigned seed);
/// A smooth push on link_3 at about `speed` m/s for `seconds` at 60 Hz, held throughout, with no
/// link names (the active zones decide, as for a headset). Written to `name`.jsonl.
std::filesystem::path pushTrack(double seconds, double speed, const std::string& name);
/// `guide --joints home --track FILE`'s last targets (a failed run fails the test).
std::vector<double> guideTargets(const std::filesystem::path& track);
/// A serve summary's peaks lie within serve's default limits for the KR 5 (half the URDF speed,
/// a = 4·v, the TCP cap 0.25 m/s), and something moved.
void expectServeWithinLimits(const nlohmann::json& summary);
/// Each joint's peak speed and acceleration (`peak_speed_fraction`, `peak_acceleration_fraction`
/// of serve's and trajectory replay's summaries) within that joint's own limit.
void expectPerJointWithinLimits(const nlohmann::json& summary);

}  // namespace hg::test
