#pragma once
// Trajectories the trajectory tests share: random ones on a model and the checked-in fixture.

#include <random>

#include "core/kinematics/kinematic_model.hpp"
#include "core/trajectory/trajectory.hpp"
#include "core/trajectory/trajectory_io.hpp"
#include "tests/support/robots.hpp"
#include "tests/support/test_paths.hpp"

namespace hg::test {

/// `n` random waypoints within the limits (shrunk by `margin`), times with random gaps, measured
/// joints on about half of them.
inline Trajectory randomTrajectory(const KinematicModel& model, std::mt19937& rng, int n,
                                   double margin = 0.05) {
  Trajectory trajectory;
  trajectory.metadata.name = "random";
  trajectory.metadata.robot = model.robot_name;
  trajectory.metadata.joint_names = model.joint_names;
  trajectory.metadata.created_utc = "2024-05-01T12:00:00Z";
  trajectory.metadata.source = "test";
  std::uniform_real_distribution<double> gap(0.01, 0.7), coin(0.0, 1.0), noise(-1e-3, 1e-3);
  double t = std::uniform_real_distribution<double>(0.0, 2.0)(rng);
  for (int i = 0; i < n; ++i) {
    Waypoint w;
    w.t_s = t;
    w.q = randomJoints(model, rng, margin);
    if (coin(rng) < 0.5) {
      w.measured = w.q;
      for (Eigen::Index j = 0; j < w.measured.size(); ++j) w.measured[j] += noise(rng);
    }
    trajectory.waypoints.push_back(w);
    t += gap(rng);
  }
  return trajectory;
}

/// A smooth, densely sampled path (as a time-mode recording gives): `n` waypoints `dt_s` apart
/// on sinusoids around the KR 5 home pose.
inline Trajectory recordedLikeTrajectory(const KinematicModel& model, std::mt19937& rng, int n,
                                         double dt_s = 0.02) {
  Trajectory trajectory;
  trajectory.metadata.name = "recorded";
  trajectory.metadata.robot = model.robot_name;
  trajectory.metadata.joint_names = model.joint_names;
  std::uniform_real_distribution<double> amplitude(0.05, 0.4), frequency(0.1, 0.6),
      phase(0.0, 6.28);
  const Eigen::VectorXd centre = 0.5 * (model.lower + model.upper);
  std::vector<double> a(model.dof()), f(model.dof()), p(model.dof());
  for (int j = 0; j < model.dof(); ++j) {
    a[j] = amplitude(rng);
    f[j] = frequency(rng);
    p[j] = phase(rng);
  }
  for (int i = 0; i < n; ++i) {
    Waypoint w;
    w.t_s = i * dt_s;
    w.q = centre;
    for (int j = 0; j < model.dof(); ++j) w.q[j] += a[j] * std::sin(6.28 * f[j] * w.t_s + p[j]);
    trajectory.waypoints.push_back(w);
  }
  return trajectory;
}

/// tests/data/trajectory/pick_and_place.json (8 KR 5 waypoints).
inline Trajectory pickAndPlace() {
  return loadTrajectory(dataDir() / "trajectory/pick_and_place.json");
}

}  // namespace hg::test
