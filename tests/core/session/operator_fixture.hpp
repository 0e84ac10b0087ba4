#pragma once
// What the operator-protection tests share (operator_protection_test.cpp,
// operator_replay_test.cpp): the stepped simulated KR 5 on a stepped clock with the operator's head
// placed in the base frame, and brute-force distances from the head sphere and the body capsule to
// the posed collision meshes (tests/support/brute_distance.hpp), independent of the collision
// world.
#include <gtest/gtest.h>

#include <functional>
#include <map>

#include "core/collision/collision_monitor.hpp"
#include "core/link/simulated_link.hpp"
#include "core/session/session_runner.hpp"
#include "tests/support/brute_distance.hpp"
#include "tests/support/registration_truth.hpp"
#include "tests/support/robots.hpp"
#include "tests/support/test_paths.hpp"

namespace hg::operator_test {

inline constexpr double kCycle = 0.004;
inline constexpr double kDeg = M_PI / 180.0;
inline const InputId kHeadset{InputKind::Headset, 1};

/// The collision meshes of the moving links posed at q (base frame), by link name.
inline std::map<std::string, test::BruteMesh> posedLinks(const Eigen::VectorXd& q) {
  const KinematicModel& kin = test::kr5().kinematics;
  KinematicData data(kin);
  forwardKinematics(kin, data, q);
  std::map<std::string, test::BruteMesh> out;
  for (const Link& link : test::kr5().model.links) {
    const int frame = kin.frameIndex(link.name);
    bool moves = false;
    for (int i = 0; frame >= 0 && i < kin.dof(); ++i) moves = moves || kin.moves[i][frame];
    if (!moves) continue;
    test::BruteMesh& mesh = out[link.name];
    for (const LinkGeometry& part : link.collisions) {
      const test::BruteMesh posed =
          test::bruteMesh(part.mesh, data.T_base_link[frame] * part.T_link_geometry);
      mesh.triangles.insert(mesh.triangles.end(), posed.triangles.begin(), posed.triangles.end());
      mesh.centres.insert(mesh.centres.end(), posed.centres.begin(), posed.centres.end());
      mesh.radii.insert(mesh.radii.end(), posed.radii.begin(), posed.radii.end());
    }
  }
  return out;
}

/// Distance from a link's mesh to the head sphere (centre distance less the radius), brute force.
inline double headDistance(const test::BruteMesh& link, const Eigen::Vector3d& head) {
  return test::pointsDistance({head}, link) - OperatorProtectionSettings{}.head_radius_m;
}

/// Distance from a link's mesh to the body capsule below a head (world = base frame, floor at
/// z = 0): from 0.15 + 0.20 m below the head down to 0.20 m above the floor, radius 0.20 m.
/// Brute force: the axis's endpoints and its distances to every triangle edge.
inline double bodyDistance(const test::BruteMesh& link, const Eigen::Vector3d& head) {
  const OperatorProtectionSettings defaults;
  const test::V3 top =
      head - Eigen::Vector3d(0, 0, defaults.head_radius_m + defaults.body_radius_m);
  const test::V3 bottom(head.x(), head.y(), defaults.body_radius_m);
  double best = test::pointsDistance({top, bottom}, link);
  for (const auto& t : link.triangles)
    for (int k = 0; k < 3; ++k)
      best = std::min(best, test::segmentDistance(top, bottom, t[k], t[(k + 1) % 3]));
  return best - defaults.body_radius_m;
}

/// Where the head stands in link_3's path at q: 0.1 m beyond the elbow's outermost point, so the
/// head sphere overlaps the ring link_3 sweeps as A1 turns.
inline Eigen::Vector3d inLink3sPath(const Eigen::VectorXd& q) {
  Eigen::Vector3d outer = Eigen::Vector3d::Zero();
  const test::BruteMesh link = posedLinks(q).at("link_3");  // kept: the map is a temporary
  for (const auto& t : link.triangles)
    for (const auto& v : t)
      if (std::hypot(v.x(), v.y()) > std::hypot(outer.x(), outer.y())) outer = v;
  const Eigen::Vector3d radial = Eigen::Vector3d(outer.x(), outer.y(), 0).normalized();
  return outer + 0.1 * radial;
}

/// The mean of link_3's collision-mesh vertices posed at q.
inline Eigen::Vector3d link3Centre(const Eigen::VectorXd& q) {
  const test::BruteMesh mesh = posedLinks(q).at("link_3");
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const auto& t : mesh.triangles) sum += t[0] + t[1] + t[2];
  return sum / (3.0 * static_cast<double>(mesh.triangles.size()));
}

inline Eigen::VectorXd withA1(double a1_rad) {
  Eigen::VectorXd q = test::homePose();
  q[0] = a1_rad;
  return q;
}

/// The arm reaching out (the elbow 0.64 m from the base axis, 0.79 m high), turned to A1.
inline Eigen::VectorXd reachingOut(double a1_rad) {
  Eigen::VectorXd q = withA1(a1_rad);
  q[1] = -0.7;
  q[2] = 0.7;
  return q;
}

class OperatorProtection : public ::testing::Test {
 protected:
  /// The session, with the operator's body or without (the head alone).
  void makeSession(bool with_body) {
    SessionSettings settings;
    settings.model_file = test::kr5Urdf();
    settings.clock = &clock;
    if (!with_body) settings.operator_protection.body_radius_m = 0.0;
    session = std::make_unique<Session>(settings);
    session->guard().setCollisionEnabled(false);  // no worker thread: advance() queries in step
    CollisionWorldSettings world;
    world.cache_dir = std::filesystem::temp_directory_path() / "hg_operator_test_cache";
    runner = std::make_unique<SessionRunner>(*session, world);
  }

  /// The stepped simulated KR 5 at `q`, placed at the world's origin (base on the floor), and
  /// the operator's head at `head` (world = base frame): the links-only world is built.
  void start(const Eigen::VectorXd& q, const Eigen::Vector3d& head_at, bool with_body) {
    makeSession(with_body);
    LinkFactoryOptions options;
    options.sim_start = q;
    options.sim_real_time = false;
    const Result<RobotLink*> attached = runner->attach(LinkSpec{}, options);
    ASSERT_TRUE(attached) << attached.error().text();
    sim = dynamic_cast<SimulatedLink*>(*attached);
    ASSERT_NE(sim, nullptr);
    sim->step();
    session->link().syncGuidanceToRobot();
    session->link().setTcpSpeedCap(1.0);  // swing fast: the stop has to come from the governor
    session->placement().placeManually(Eigen::Isometry3d::Identity());
    head = head_at;
    session->guard().trackOperator(OperatorPart::Head, head);
    runner->scene().update();
    runner->scene().finishBuild();
    runner->scene().update();
    ASSERT_NE(session->guard().collision(), nullptr);
  }

  /// Advances clock and robot by `seconds`, ticking the session every cycle; the head is sent
  /// at 50 Hz while `head` is set (std::nullopt: the headset went silent), the collision world
  /// is queried every 3 cycles (12 ms, slower than the worker's 10 ms), then `each_cycle` runs.
  /// Tracks the smallest distance to the head or the body of every link and of all but `exempt`
  /// (brute force).
  void advance(double seconds, const std::string& exempt = "") {
    const int cycles = static_cast<int>(std::lround(seconds / kCycle));
    for (int i = 0; i < cycles; ++i) {
      clock.advance(kCycle);
      if (head && i % 5 == 0) session->guard().trackOperator(OperatorPart::Head, head);
      sim->step();
      if (i % 3 == 0) const_cast<CollisionMonitor*>(session->guard().collision())->updateNow();
      for (const SessionEvent& e : runner->step()) events.push_back(e);
      if (each_cycle) each_cycle();
      if (!head || i % 5 != 0) continue;
      RobotState state;
      ASSERT_TRUE(session->link().robotState(state));
      for (const auto& [name, mesh] : posedLinks(state.position)) {
        double d = headDistance(mesh, *head);
        if (session->settings().operator_protection.body_radius_m > 0.0)
          d = std::min(d, bodyDistance(mesh, *head));
        if (name != exempt) closest_other = std::min(closest_other, d);
        closest_any = std::min(closest_any, d);
      }
    }
  }

  double a1() const {
    RobotState state;
    return session->link().robotState(state) ? state.position[0] : NAN;
  }

  std::vector<std::string> stopMessages() const {
    std::vector<std::string> out;
    for (const SessionEvent& e : events)
      if (e.kind == SessionEvent::Kind::CollisionBlocked) out.push_back(e.message);
    return out;
  }

  ManualSessionClock clock;
  std::unique_ptr<Session> session;
  std::unique_ptr<SessionRunner> runner;
  SimulatedLink* sim = nullptr;
  std::optional<Eigen::Vector3d> head;
  std::vector<SessionEvent> events;
  std::function<void()> each_cycle;  ///< called every cycle after the session's step
  double closest_any = INFINITY, closest_other = INFINITY;
};

}  // namespace hg::operator_test
