// Registration's failure modes: bad inputs fail with one clear message (no crash), the quality gate
// rejects scans without the robot, and cancellation returns within 100 ms.
#include <gtest/gtest.h>

#include <ctime>

#include "core/registration/kd_tree.hpp"
#include "core/registration/random.hpp"
#include "core/registration/robot_surface.hpp"
#include "core/registration/surface_sampling.hpp"
#include "tests/core/registration/fixtures.hpp"
#include "tests/support/error_text.hpp"
#include "tests/support/sanitizer.hpp"

namespace hg {
namespace {

RegistrationResult run(const Scan& scan, const Eigen::Isometry3d& seed,
                       const RegistrationSettings& settings = {},
                       ProgressSink* progress = nullptr) {
  return registerRobot(scan, test::kr5().model, test::kr5().kinematics, test::homePose(), seed,
                       settings, progress);
}

void expectInvalid(const RegistrationResult& r, const std::string& text) {
  EXPECT_EQ(r.status, RegistrationStatus::InvalidInput);
  EXPECT_NE(r.message.find(text), std::string::npos) << r.message;
  EXPECT_FALSE(r.gate.accepted);
  EXPECT_EQ(r.gate.failed, "status");
  EXPECT_EQ(r.message.find('\n'), std::string::npos) << "one line";
}

TEST(RegistrationInputs, AnEmptySceneIsRefused) {
  Scan empty;
  empty.file = "scan.ply";
  expectInvalid(run(empty, Eigen::Isometry3d::Identity()), "scan.ply is empty");
}

TEST(RegistrationInputs, NonFinitePointsAreRefusedByIndex) {
  const SyntheticScene& scene = test::cachedScene(300, 16000);
  Scan scan = test::asScan(scene);
  scan.cloud.points[123].y() = std::nanf("");
  expectInvalid(run(scan, scene.T_world_base), "point 123 of 16000 is not finite");
  scan.cloud.points[123].y() = INFINITY;
  expectInvalid(run(scan, scene.T_world_base), "not finite");
  EXPECT_NE(test::errorText(validateRegistration(scan, test::kr5().kinematics, test::homePose(),
                                                 scene.T_world_base, {}))
                .find("not finite"),
            std::string::npos);
}

TEST(RegistrationInputs, APlanarSceneIsRefused) {
  Rng rng(1);
  Scan floor;
  for (int i = 0; i < 20000; ++i)
    floor.cloud.points.emplace_back(static_cast<float>(rng.uniform(-3, 3)),
                                    static_cast<float>(rng.uniform(-3, 3)),
                                    -1.6f + 0.008f * static_cast<float>(rng.normal()));
  expectInvalid(run(floor, seedPose({0.2, 0.1, -1.6}, 0.3)), "planar");
}

TEST(RegistrationInputs, ASeedFarFromTheScanIsRefused) {
  const SyntheticScene& scene = test::cachedScene(300, 16000);
  Eigen::Isometry3d seed = scene.T_world_base;
  seed.translation() += Eigen::Vector3d(10.0, 0.0, 0.0);
  expectInvalid(run(test::asScan(scene), seed), "is the seed near the robot?");
}

TEST(RegistrationInputs, WrongJointsAndBrokenGuessesAreRefused) {
  const SyntheticScene& scene = test::cachedScene(300, 16000);
  const Scan scan = test::asScan(scene);
  expectInvalid(registerRobot(scan, test::kr5().model, test::kr5().kinematics, Eigen::VectorXd(4),
                              scene.T_world_base),
                "expected 6 joint values, got 4");
  Eigen::VectorXd q = test::homePose();
  q[2] = std::nan("");
  expectInvalid(
      registerRobot(scan, test::kr5().model, test::kr5().kinematics, q, scene.T_world_base),
      "joint values are not all finite");
  Eigen::Isometry3d sheared = scene.T_world_base;
  sheared.linear()(0, 1) += 0.3;
  expectInvalid(run(scan, sheared), "not a rigid transform");
}

TEST(RegistrationInputs, AScanWithoutTheRobotIsRejectedByTheGate) {
  // The cell without the robot: every scan point near the posed robot removed.
  const SyntheticScene& scene = test::cachedScene(302, 50000);
  const PointCloud robot =
      transformed(sampleSurface(posedRobotMesh(test::kr5().model, test::kr5().kinematics,
                                               test::homePose(), RobotGeometry::Visual),
                                {.samples = 100000}),
                  scene.T_world_base);
  const KdTree near(robot.points);
  Scan empty_cell;
  for (const auto& p : scene.cloud.points)
    if (near.nearest(p, 0.06f * 0.06f).index < 0) empty_cell.cloud.points.push_back(p);
  RegistrationSettings settings;
  settings.head_world = scene.viewpoints.front();
  for (double yaw : {0.0, 90.0}) {
    const RegistrationResult r =
        run(empty_cell, test::seedNear(scene.T_world_base, {0.05, 0.05, 0}, yaw), settings);
    ASSERT_EQ(r.status, RegistrationStatus::Ok) << r.message;
    EXPECT_FALSE(r.gate.accepted) << "fitness " << r.fitness << " explained " << r.explained;
    EXPECT_FALSE(r.gate.failed.empty());
    EXPECT_FALSE(r.gate.reason.empty());
  }
}

/// Milliseconds of CPU time the calling thread has used. registerRobot() calls its progress sink
/// on the calling thread, so the time between the sink saying stop and the return is this
/// thread's work; counting CPU time, not wall time, keeps other load on the machine (a parallel
/// build, the rest of the suite) out of the measurement.
double threadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

/// Cancels once `after_ms` of thread CPU time have passed since construction; remembers when it
/// first said stop.
class TimedCancel final : public ProgressSink {
 public:
  explicit TimedCancel(double after_ms) : m_start(threadCpuMs()), m_after_ms(after_ms) {}
  bool update(std::string_view, std::size_t, std::size_t) override {
    const double now = elapsedMs();
    if (now < m_after_ms) return true;
    if (m_stopped_at < 0) m_stopped_at = now;
    return false;
  }
  double stoppedAtMs() const { return m_stopped_at; }
  double elapsedMs() const { return threadCpuMs() - m_start; }

 private:
  double m_start;
  double m_after_ms;
  double m_stopped_at = -1.0;
};

TEST(RegistrationInputs, CancelReturnsWithin100ms) {
  // Both pipelines on the paper's big and small cloud sizes, cancelled at several moments of
  // the run (PCL's MLS runs in slabs and its ICP asks once per iteration).
  struct Case {
    RegistrationMethod method;
    std::size_t points;
  };
  for (const Case c :
       {Case{RegistrationMethod::Ours, 256000}, Case{RegistrationMethod::Ours, 16000},
        Case{RegistrationMethod::Paper, 16000}, Case{RegistrationMethod::Paper, 256000}}) {
    const SyntheticScene& scene = test::cachedScene(303, c.points);
    RegistrationSettings settings;
    settings.method = c.method;
    settings.head_world = scene.viewpoints.front();
    const Eigen::Isometry3d seed = test::seedNear(scene.T_world_base, {0.04, 0.03, 0}, 8.0);
    const Scan scan = test::asScan(scene);
    double worst = 0.0;
    for (double after : {0.0, 20.0, 60.0, 150.0, 400.0, 1000.0, 3000.0}) {
      TimedCancel cancel(after);
      const RegistrationResult r = run(scan, seed, settings, &cancel);
      const double returned = cancel.elapsedMs();
      if (cancel.stoppedAtMs() < 0) continue;  // finished before the cancel time
      EXPECT_EQ(r.status, RegistrationStatus::Cancelled) << methodName(c.method) << " " << after;
      EXPECT_EQ(r.message, "cancelled");
      EXPECT_FALSE(r.gate.accepted);
      // From the moment the user asked (`after`) to the return.
      worst = std::max(worst, returned - after);
      // 100 ms of thread CPU time; sanitized code is slower, its bound scales with it.
      EXPECT_LT(returned - after, 100.0 * test::kSanitizerSlowdown)
          << methodName(c.method) << " cancelled at " << after << " ms";
    }
    RecordProperty(
        std::string(methodName(c.method)) + "_" + std::to_string(c.points) + "_worst_cancel_ms",
        std::to_string(worst));
  }
  CancelFlag flag;
  flag.cancel();
  const SyntheticScene& scene = test::cachedScene(303, 16000);
  EXPECT_EQ(run(test::asScan(scene), scene.T_world_base, {}, &flag).status,
            RegistrationStatus::Cancelled);
}

}  // namespace
}  // namespace hg
