#pragma once
/// Helpers shared by the widget tests: settings isolation, waiting on the live simulated robot or
/// stepping the simulated one, the embedded default session and image measurements.

#include <QElapsedTimer>
#include <QImage>
#include <QStandardPaths>
#include <QTest>
#include <cmath>
#include <functional>
#include <memory>

#include "core/session/session_clock.hpp"

#include "bridge/registration_job.hpp"
#include "bridge/resource_paths.hpp"
#include "bridge/session_controller.hpp"
#include "bridge/startup.hpp"
#include "core/registration/robot_registration.hpp"

namespace hg::test {

/// Keeps the tests' QSettings away from the user's.
inline void isolateSettings() {
  QStandardPaths::setTestModeEnabled(true);
  QCoreApplication::setOrganizationName("HandGuideTest");
  QCoreApplication::setApplicationName("handguide_widget_tests");
}

/// Polls (processing events) until `done` holds or `timeout_ms` passes.
inline bool waitFor(const std::function<bool()>& done, int timeout_ms = 5000) {
  return QTest::qWaitFor(done, timeout_ms);
}

/// Moves the stepped robot and the manual session clock on by `seconds` (whole generator
/// cycles), polling the controller at 50 Hz as its timer would: deterministic, no sleeping.
/// A finished registration run as the job reports it (rms 7.734 mm, 41 iterations, `iterations`
/// residual samples), judged by the real gate with the default settings.
inline RegistrationJobResult fakeRegistrationResult(double fitness, std::size_t iterations) {
  RegistrationJobResult job;
  RegistrationResult& r = job.registration;
  r.status = RegistrationStatus::Ok;
  r.T_world_base.translation() = Eigen::Vector3d(0.01, 0.02, 0.0);
  r.rms_mm = 7.734;
  r.fitness = fitness;
  r.overlap = 0.4;
  r.explained = 0.95;
  r.ambiguity = 0.2;
  r.iterations = 41;
  r.total_ms = 900.0;
  for (std::size_t i = 0; i < iterations; ++i) r.residual_history_mm.push_back(6.0 - 0.02 * i);
  r.gate = qualityGate(r, job.settings);
  return job;
}

/// Polls the controller until the collision scene has built and installed what the session's
/// place asks for (the runner builds collision worlds off the GUI thread). False after
/// `timeout_ms`.
inline bool settleCollisionScene(SessionController& controller, int timeout_ms = 20000) {
  controller.poll();  // starts a build for a change made since the last poll
  return waitFor(
      [&] {
        controller.poll();
        const CollisionScene* scene = controller.collision().scene();
        return scene && scene->status() != CollisionScene::Status::Building;
      },
      timeout_ms);
}

inline void advance(SessionController& controller, ManualSessionClock& clock, double seconds) {
  const double cycle_s = controller.session()->settings().motion.cycle_s;
  const int cycles = static_cast<int>(std::lround(seconds / cycle_s));
  for (int i = 1; i <= cycles; ++i) {
    clock.advance(cycle_s);
    controller.robot().stepSimulation();
    if (i % 5 == 0 || i == cycles) controller.poll();
  }
}

/// The bundled KR 5 on the stepped simulated robot with `clock` as the session's clock and no
/// poll timer (advance() drives both), connected and polled for 0.1 s; null with a QTest
/// failure when that does not work.
inline std::unique_ptr<SessionController> steppedKr5(ManualSessionClock& clock) {
  SessionControllerOptions options;
  options.clock = &clock;
  options.sim_real_time = false;  // the robot moves only when the test steps it
  options.poll_timer = false;
  auto controller = std::make_unique<SessionController>(options);
  std::string error;
  if (!controller->loadModel(bundledKr5Urdf(), {}, error) ||
      !controller->robot().connectSimulated(error)) {
    QTest::qFail(error.c_str(), __FILE__, __LINE__);
    return nullptr;
  }
  advance(*controller, clock, 0.1);
  return controller;
}

/// Largest absolute difference between two joint vectors.
inline double maxAbsDiff(const JointVector& a, const JointVector& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

/// Waits until the robot link is connected, its generator at rest and the measured joints still
/// (unchanged by more than 1e-6 rad over 150 ms). A target posted a moment ago may not have
/// started moving yet, so "not moving" alone proves nothing.
inline bool waitSettled(SessionController& controller, int timeout_ms = 8000) {
  QElapsedTimer still;
  JointVector last = controller.measuredJoints();
  return waitFor(
      [&] {
        controller.poll();
        const JointVector q = controller.measuredJoints();
        const bool at_rest = controller.robot().status().state == LinkState::Connected &&
                             !controller.robot().status().moving && q.size() == last.size() &&
                             maxAbsDiff(q, last) < 1e-6;
        last = q;
        if (!at_rest) still.invalidate();
        if (at_rest && !still.isValid()) still.start();
        return still.isValid() && still.elapsed() >= 150;
      },
      timeout_ms);
}

/// Waits until the measured joints are within `tolerance` of `q` and the robot is at rest.
inline bool waitArrived(SessionController& controller, const JointVector& q, int timeout_ms = 15000,
                        double tolerance = 1e-3) {
  return waitFor(
             [&] {
               controller.poll();
               return maxAbsDiff(controller.measuredJoints(), q) < tolerance;
             },
             timeout_ms) &&
         waitSettled(controller, timeout_ms);
}

/// Pixels whose colour differs from `background` by more than a small tolerance.
inline int countNot(const QImage& image, QRgb background) {
  int n = 0;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) {
      const QRgb c = image.pixel(x, y);
      if (std::abs(qRed(c) - qRed(background)) + std::abs(qGreen(c) - qGreen(background)) +
              std::abs(qBlue(c) - qBlue(background)) >
          24)
        ++n;
    }
  return n;
}

/// KUKA orange as the shaded robot shows it (the URDF's 0.96, 0.47, 0.0).
inline bool isOrange(QRgb c) {
  return qRed(c) > 120 && qGreen(c) > 0.3 * qRed(c) && qGreen(c) < 0.7 * qRed(c) &&
         qBlue(c) < 0.25 * qRed(c);
}

/// The held-link highlight (1.0, 0.86, 0.1).
inline bool isYellow(QRgb c) {
  return qRed(c) > 120 && qGreen(c) > 0.75 * qRed(c) && qBlue(c) < 0.4 * qRed(c);
}

}  // namespace hg::test
