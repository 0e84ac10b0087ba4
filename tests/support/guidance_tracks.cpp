#include "tests/support/guidance_tracks.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <nlohmann/json.hpp>
#include <random>

#include "core/kinematics/kinematic_model.hpp"
#include "tests/support/cli_runner.hpp"
#include "tests/support/registration_truth.hpp"
#include "tests/support/robots.hpp"
#include "tests/support/test_paths.hpp"

namespace hg::test {

std::filesystem::path link3Track(double seconds, unsigned seed) {
  const auto& kin = kr5().kinematics;
  KinematicData data(kin);
  forwardKinematics(kin, data, homePose());
  Eigen::Vector3d hand =
      data.T_base_link[kin.frameIndex("link_3")] * Eigen::Vector3d(0.2, 0.05, 0.1);
  std::mt19937 rng(seed);
  std::normal_distribution<double> step(0.0, 0.002);
  std::string text;
  const int frames = static_cast<int>(seconds * 60);
  for (int i = 0; i < frames; ++i) {
    hand += Eigen::Vector3d(step(rng), step(rng), step(rng));
    text += nlohmann::json({{"t", i / 60.0},
                            {"hand", {hand.x(), hand.y(), hand.z()}},
                            {"hold", true},
                            {"link", "link_3"}})
                .dump() +
            "\n";
  }
  return writeTemp("tracks/link3_" + std::to_string(seed) + ".jsonl", text);
}

std::filesystem::path pushTrack(double seconds, double speed, const std::string& name) {
  const auto& kin = kr5().kinematics;
  KinematicData data(kin);
  forwardKinematics(kin, data, homePose());
  Eigen::Vector3d hand =
      data.T_base_link[kin.frameIndex("link_3")] * Eigen::Vector3d(0.15, 0.0, 0.02);
  std::string text;
  const int frames = static_cast<int>(seconds * 60);
  for (int i = 0; i < frames; ++i) {
    const double t = i / 60.0;
    hand += Eigen::Vector3d(0.3 * std::sin(2 * t), 0.5, 0.8 * std::cos(1.3 * t)).normalized() *
            speed / 60.0;
    text += nlohmann::json({{"t", t}, {"hand", {hand.x(), hand.y(), hand.z()}}, {"hold", true}})
                .dump() +
            "\n";
  }
  return writeTemp("tracks/" + name + ".jsonl", text);
}

std::vector<double> guideTargets(const std::filesystem::path& track) {
  const auto r = runCli({"guide", "--joints", kr5HomeArgument(), "--track", track.string()});
  EXPECT_EQ(r.status, 0) << r.err;
  if (r.lines().empty()) return {};
  return nlohmann::json::parse(r.lines().back())["q"].get<std::vector<double>>();
}

}  // namespace hg::test

namespace hg::test {

void expectServeWithinLimits(const nlohmann::json& summary) {
  const auto& kin = kr5().kinematics;
  EXPECT_LE(summary["peak_joint_speed_rad_s"].get<double>(), 0.5 * kin.velocity_limit.maxCoeff());
  EXPECT_LE(summary["peak_joint_acceleration_rad_s2"].get<double>(),
            4 * 0.5 * kin.velocity_limit.maxCoeff() + 1e-9);
  EXPECT_LE(summary["peak_tcp_speed_mps"].get<double>(), 0.25);
  EXPECT_GT(summary["peak_tcp_speed_mps"].get<double>(), 0.0);
  expectPerJointWithinLimits(summary);
}

void expectPerJointWithinLimits(const nlohmann::json& summary) {
  // Each joint against its own limit: the generator's (half the URDF velocity, four times that
  // per second for the acceleration), recomputed here from the model.
  const auto& kin = kr5().kinematics;
  ASSERT_TRUE(summary.contains("peak_speed_fraction")) << summary.dump();
  const auto speed = summary["peak_speed_fraction"].get<std::vector<double>>();
  const auto acceleration = summary["peak_acceleration_fraction"].get<std::vector<double>>();
  ASSERT_EQ(static_cast<int>(speed.size()), kin.dof());
  ASSERT_EQ(static_cast<int>(acceleration.size()), kin.dof());
  for (int j = 0; j < kin.dof(); ++j) {
    EXPECT_GE(speed[j], 0.0) << "A" << j + 1;
    EXPECT_LE(speed[j], 1.0 + 1e-9) << "A" << j + 1 << " speed over its own limit";
    EXPECT_LE(acceleration[j], 1.0 + 1e-9) << "A" << j + 1 << " acceleration over its own limit";
  }
  // The fractions are of each joint's own limit: the largest speed is one of them.
  double largest = 0;
  for (int j = 0; j < kin.dof(); ++j)
    largest = std::max(largest, speed[j] * 0.5 * kin.velocity_limit[j]);
  EXPECT_NEAR(largest, summary["peak_joint_speed_rad_s"].get<double>(), 1e-9);
}

}  // namespace hg::test
