#pragma once
/// Helpers shared by the widget tests: settings isolation, waiting on the live simulated robot,
/// the embedded default session and image measurements.

#include <QImage>
#include <QStandardPaths>
#include <QTest>
#include <functional>

#include "widgets/session_controller.hpp"
#include "widgets/startup.hpp"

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

/// Waits until the robot link reports state and its generator has settled.
inline bool waitSettled(SessionController& controller, int timeout_ms = 8000) {
  return waitFor(
      [&] {
        controller.poll();
        return controller.linkStatus().state == LinkState::Connected &&
               !controller.linkStatus().moving;
      },
      timeout_ms);
}

/// Largest absolute difference between two joint vectors.
inline double maxAbsDiff(const JointVector& a, const JointVector& b) {
  return (a - b).cwiseAbs().maxCoeff();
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
