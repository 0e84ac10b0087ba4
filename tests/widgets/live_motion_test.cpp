// The Guidance panel's live view on the stepped simulated KR 5: the TCP speed it shows against an
// independent finite difference of the tool tip, never above the cap, and the joint plot's last
// 10 s against the measured joints as percent of each joint's range.
#include <QRegularExpression>
#include <QTest>
#include <memory>

#include "core/kinematics/kinematic_model.hpp"
#include "tests/bridge/bridge_test_support.hpp"
#include "widgets/panels/guidance_panel.hpp"
#include "widgets/panels/live_motion_view.hpp"

using namespace hg;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

/// The number before " mm/s" in the view's text.
int shownSpeed(const QString& text) {
  const QRegularExpressionMatch m = QRegularExpression(R"(^(\d+) mm/s)").match(text);
  return m.hasMatch() ? m.captured(1).toInt() : -1;
}

}  // namespace

class LiveMotionTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() {
    test::isolateSettings();
    m_controller = test::steppedKr5(m_clock);
    QVERIFY(m_controller);
  }

  void cleanupTestCase() { m_controller.reset(); }

  void showsTheTcpSpeedAgainstTheCapAndTheJointsOverTime() {
    GuidancePanel panel(*m_controller);
    LiveMotionView& view = *panel.live();
    const KinematicModel& kin = m_controller->session()->robot().kinematics();
    KinematicData data(kin);
    test::advance(*m_controller, m_clock, 0.2);
    QCOMPARE(view.speedText(), QString("0 mm/s of 250 mm/s"));

    // A 40° turn of A1 from the robot panel's path: the arm's tip sweeps a wide arc.
    JointVector target = m_controller->measuredJoints();
    target[0] += 40.0 * kDeg;
    QVERIFY(m_controller->guidance().commandJoints(target));
    double fastest = 0.0, previous = 0.0;
    int compared = 0;
    for (int step = 0; step < 150; ++step) {
      const Eigen::Vector3d before =
          tipPose(kin, data, m_controller->measuredJoints()).translation();
      const double t0 = m_clock.now_s();
      test::advance(*m_controller, m_clock, 0.02);
      const Eigen::Vector3d after =
          tipPose(kin, data, m_controller->measuredJoints()).translation();
      const double finite_difference = (after - before).norm() / (m_clock.now_s() - t0);
      const double shown = m_controller->measuredTcpSpeed();
      QCOMPARE(shownSpeed(view.speedText()), static_cast<int>(std::lround(shown * 1000.0)));
      // The cap holds the tip to 250 mm/s (with the generator's rounding).
      QVERIFY2(shown <= 0.25 * 1.02, qPrintable(view.speedText()));
      // Cruising (the 20 ms means of two steps in a row within 1 %), the instantaneous speed and
      // the 20 ms mean agree within 3 %.
      const bool cruising = finite_difference > 0.05 &&
                            std::abs(finite_difference - previous) < 0.01 * finite_difference;
      previous = finite_difference;
      if (cruising) {
        ++compared;
        QVERIFY2(std::abs(shown - finite_difference) < 0.03 * finite_difference,
                 qPrintable(QString("shown %1 m/s, finite difference %2 m/s")
                                .arg(shown)
                                .arg(finite_difference)));
      }
      fastest = std::max(fastest, shown);
    }
    qInfo("fastest %.1f mm/s over %d cruising samples", fastest * 1000.0, compared);
    QVERIFY(compared > 10);
    QVERIFY(fastest > 0.2);

    for (int step = 0;
         step < 500 && test::maxAbsDiff(m_controller->measuredJoints(), target) > 1e-6; ++step)
      test::advance(*m_controller, m_clock, 0.02);
    test::advance(*m_controller, m_clock, 0.2);  // at rest, and plotted since

    // The plot: the last 10 s of A1, ending now, in percent of its range.
    const QList<QPointF> a1 = view.jointSeries(0);
    QVERIFY(a1.size() > 100);
    QVERIFY(a1.front().x() >= -LiveMotionView::kWindowS);
    QCOMPARE(a1.back().x(), 0.0);
    const double low = kin.lower[0], high = kin.upper[0];
    const double expected = 100.0 * (m_controller->measuredJoints()[0] - low) / (high - low);
    QVERIFY2(std::abs(a1.back().y() - expected) < 1e-4,
             qPrintable(QString("plotted %1 %, measured %2 %").arg(a1.back().y()).arg(expected)));
    QVERIFY(a1.back().y() > a1.front().y());  // A1 turned up
    QVERIFY(view.jointSeries(6).isEmpty());   // six joints
  }

 private:
  ManualSessionClock m_clock;
  std::unique_ptr<SessionController> m_controller;
};

QTEST_MAIN(LiveMotionTest)
#include "live_motion_test.moc"
