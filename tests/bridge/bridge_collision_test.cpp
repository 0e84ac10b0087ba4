// Collision checking in the app: the demo scan joins the collision world once the robot is placed
// in it, a joint command into the table stops short of it (and reaches it with checking off), and
// the scan leaves the world when the placement is withdrawn.
#include <QRegularExpression>
#include <QSignalSpy>
#include <QTest>
#include <chrono>
#include <thread>

#include "core/collision/collision_monitor.hpp"
#include "tests/bridge/bridge_test_support.hpp"
#include "tests/support/placements.hpp"

using namespace hg;

namespace {

/// The demo scan's true T_world_base (resources/scans/README.md), its 0.25° tilt left out.
Eigen::Isometry3d demoPlacement() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() =
      Eigen::AngleAxisd(72.207 * M_PI / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.962195450, 0.679254924, -1.688499508);
  return T;
}

/// The Session as the headset server drives it (HeadsetServerAdapter, built on the controller's
/// SessionSlot, calls it directly; the app hears of it only through the Session's events).
Session& headsetServersView(const SessionController& controller) {
  return const_cast<Session&>(*controller.session());
}

bool logged(const SessionController& controller, const QString& text) {
  return !controller.messages().filter(text).isEmpty();
}

}  // namespace

class CollisionTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() { test::isolateSettings(); }

  void theScanJoinsOncePlacedAndStopsACommandShortOfTheTable() {
    ManualSessionClock clock;
    auto controller = test::steppedKr5(clock);
    QVERIFY(controller);
    std::string error;
    QVERIFY2(controller->scans().load(demoScanFile(), error), error.c_str());
    QVERIFY(test::settleCollisionScene(*controller));
    QVERIFY(!controller->collision().scanActive());  // no place in the scan yet
    controller->placement().placeManually(demoPlacement());
    QVERIFY(test::settleCollisionScene(*controller));
    QVERIFY(controller->collision().scanActive());
    QVERIFY(controller->session()->guard().collisionEnabled());
    QVERIFY(logged(*controller, "Collision checking against the scan (30000 points)"));

    // Over the table, then down into it: the wrist would end 8 cm under the table top.
    JointVector over = controller->guidance().homeJoints(), into = over;
    over[0] = into[0] = -M_PI / 2;
    into[1] = -1.0;
    QVERIFY(driveTo(*controller, clock, over));
    QVERIFY2(test::maxAbsDiff(controller->measuredJoints(), over) < 1e-3,
             qPrintable(controller->messages().join("\n")));
    QVERIFY(driveTo(*controller, clock, into));
    const double short_of_it = std::abs(controller->measuredJoints()[1] - into[1]);
    QVERIFY2(short_of_it > 0.05, qPrintable(QString::number(short_of_it)));
    QVERIFY(logged(*controller, "blocked by collision"));
    const ClearanceReport report = controller->session()->guard().collision()->latest();
    qInfo("stopped %.3f rad short of the command, %.1f mm from the scan", short_of_it,
          1000 * report.scene_m);
    QVERIFY2(report.scene_m >= 0.02 && report.scene_m < 0.06,
             qPrintable(QString::number(report.scene_m)));
    // After the stop the commanded state is the robot's: the panel and the ghost show where it
    // stopped, the motion rests, and the stop line names the clearance measured, not the stop
    // distance.
    QVERIFY2(test::maxAbsDiff(controller->guidance().commandedJoints(),
                              controller->measuredJoints()) < 2e-3,
             qPrintable(QString::number(test::maxAbsDiff(controller->guidance().commandedJoints(),
                                                         controller->measuredJoints()))));
    QCOMPARE(static_cast<int>(controller->session()->link().motionState()),
             static_cast<int>(MotionState::Idle));
    const QString line = controller->messages().filter("blocked by collision").last();
    const QRegularExpressionMatch cm =
        QRegularExpression(R"(scan, ([0-9]+[.,][0-9]) cm)").match(line);
    QVERIFY2(cm.hasMatch(), qPrintable(line));
    const double logged_m = QString(cm.captured(1)).replace(',', '.').toDouble() / 100.0;
    QVERIFY2(std::abs(logged_m - report.scene_m) < 0.01,
             qPrintable(line + " against " + QString::number(report.scene_m)));
    // A command away from the table is taken: back up over it.
    QVERIFY(driveTo(*controller, clock, over));
    QVERIFY2(test::maxAbsDiff(controller->measuredJoints(), over) < 1e-3,
             qPrintable(controller->messages().join("\n")));

    // Recolouring the scan rebuilds nothing; withdrawing the placement takes the scan out.
    const std::size_t messages = controller->messages().size();
    controller->scans().setColors(controller->scans().scan().colors,
                                  controller->scans().coloring());
    QCOMPARE(controller->messages().size(), messages);
    controller->placement().setT_world_base(demoPlacement() * Eigen::Translation3d(0.2, 0, 0));
    QVERIFY(test::settleCollisionScene(*controller));
    QVERIFY(!controller->collision().scanActive());
    QCOMPARE(controller->session()->guard().collision()->world().scanPoints(), std::size_t{0});

    // With checking off the same command goes into the table: it was the scan that stopped it.
    controller->placement().placeManually(demoPlacement());
    QVERIFY(test::settleCollisionScene(*controller));
    QVERIFY(controller->collision().scanActive());
    controller->collision().setChecking(false);
    QVERIFY(!controller->collision().scanActive());
    QVERIFY(!controller->session()->guard().collisionEnabled());
    QVERIFY(driveTo(*controller, clock, over));
    QVERIFY(driveTo(*controller, clock, into));
    QVERIFY(test::maxAbsDiff(controller->measuredJoints(), into) < 1e-3);
  }

  // The headset server calls the Session directly: its accepted registration reaches the app
  // through the Session's PlacementChanged event, once, dated, with its figures unknown.
  void aHeadsetsAcceptedRegistrationMovesTheRobotIntoTheScan() {
    ManualSessionClock clock;
    auto controller = test::steppedKr5(clock);
    QVERIFY(controller);
    std::string error;
    QVERIFY2(controller->scans().load(demoScanFile(), error), error.c_str());
    const Eigen::Isometry3d off = demoPlacement() * Eigen::Translation3d(0.3, 0, 0);
    QSignalSpy announced(&controller->placement(), &PlacementAdapter::placementChanged);
    controller->placement().placeManually(off);
    QCOMPARE(announced.count(), 1);
    QVERIFY(test::settleCollisionScene(*controller));
    QVERIFY(controller->collision().scanActive());
    const QString rebuilt = "Collision checking against the scan";
    QCOMPARE(controller->messages().filter(rebuilt).size(), 1);
    controller->poll();  // the workstation's own placement was announced when it was made
    QCOMPARE(announced.count(), 1);

    headsetServersView(*controller)
        .placement()
        .acceptRegistration(test::registrationAt(demoPlacement(), "rms 5.1 mm, fitness 0.88"));
    QCOMPARE(controller->messages().filter(rebuilt).size(), 1);  // not before the event is seen
    controller->poll();
    QCOMPARE(announced.count(), 2);
    QVERIFY(test::settleCollisionScene(*controller));
    QCOMPARE(controller->messages().filter(rebuilt).size(), 2);  // rebuilt at the new place
    QVERIFY(controller->collision().scanActive());
    QVERIFY(logged(*controller, "A headset's registration was accepted: rms 5.1 mm, fitness 0.88"));
    QVERIFY(!controller->placement().current().date_utc.empty());
    QCOMPARE(controller->placement().current().figures.rms_mm, -1.0);
    QCOMPARE(controller->placement().current().figures.fitness, -1.0);
    controller->poll();
    QCOMPARE(announced.count(), 2);

    // The headset relocalised: the placement goes stale, announced and logged once.
    headsetServersView(*controller).placement().worldReset("the head moved 0.40 m in 0.02 s");
    controller->poll();
    QCOMPARE(announced.count(), 3);
    QCOMPARE(controller->placement().placement(), Placement::Stale);
    QCOMPARE(controller->messages().filter("The headset's world frame was reset").size(), 1);
    headsetServersView(*controller)
        .placement()
        .acceptRegistration(test::registrationAt(demoPlacement(), "rms 5.1 mm, fitness 0.88"));
    controller->poll();
    QCOMPARE(announced.count(), 4);

    // Moved elsewhere without an accept: announced, and the scan leaves the collision world.
    headsetServersView(*controller).placement().setT_world_base(off);
    controller->poll();
    QCOMPARE(announced.count(), 5);
    QVERIFY(test::settleCollisionScene(*controller));
    QVERIFY(!controller->collision().scanActive());
  }

  // Opening a cell for another robot switches it in (the placement starts anew) and then accepts
  // the cell's registration: that is the workstation's own accept, with its figures.
  void anAcceptAfterAModelLoadKeepsItsFigures() {
    ManualSessionClock clock;
    auto controller = test::steppedKr5(clock);
    QVERIFY(controller);
    controller->placement().placeManually(demoPlacement());
    controller->poll();
    std::string error;
    QVERIFY2(controller->loadModel(bundledKr5Urdf(), {}, error), error.c_str());
    controller->placement().acceptRegistration(test::registrationAt(
        demoPlacement(), "from the cell", {4.2, 0.9, 0, 0}, "2026-01-02T03:04:05Z"));
    QSignalSpy announced(&controller->placement(), &PlacementAdapter::placementChanged);
    controller->poll();
    QCOMPARE(announced.count(), 0);
    QCOMPARE(controller->placement().current().date_utc, std::string("2026-01-02T03:04:05Z"));
    QCOMPARE(controller->placement().current().figures.rms_mm, 4.2);
    QVERIFY(!logged(*controller, "A headset's registration was accepted"));
  }

 private:
  /// Commands `q` and steps the robot until it has stood still for 0.5 s, giving the 100 Hz
  /// collision worker real time to keep up with the stepped robot.
  static bool driveTo(SessionController& controller, ManualSessionClock& clock,
                      const JointVector& q) {
    if (!controller.guidance().commandJoints(q)) return false;
    int at_rest = 0;  // held by a collision stop the target stays pending: rest is "still"
    JointVector last = controller.measuredJoints();
    for (int i = 0; i < 3000; ++i) {
      test::advance(controller, clock, 0.02);
      std::this_thread::sleep_for(std::chrono::milliseconds(3));
      const JointVector now = controller.measuredJoints();
      at_rest = test::maxAbsDiff(now, last) < 1e-7 ? at_rest + 1 : 0;
      last = now;
      if (i > 50 && at_rest >= 25) return true;
    }
    return false;
  }
};

QTEST_MAIN(CollisionTest)
#include "bridge_collision_test.moc"
