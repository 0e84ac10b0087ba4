// The SessionController's adapters each drive the Session they were built with, one Session for the
// controller's lifetime: a model load switches its robot (the headset server serving on), a
// refused switch leaves everything as it was, the TCP speed cap reaches the link at every connect
// and model load, a refused joint command is logged once and an
// accepted one announced through the controller, a replay's control refuses the robot panel until
// it is given back, and collision checking switched off stays off across a model load.
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>

#include "tests/bridge/bridge_test_support.hpp"
#include "tests/support/error_text.hpp"

using namespace hg;

namespace {

/// The log lines (without their time stamps) that end with `text`.
int linesEndingWith(const SessionController& controller, const QString& text) {
  int n = 0;
  for (const QString& line : controller.messages()) n += line.endsWith(text) ? 1 : 0;
  return n;
}

}  // namespace

class BridgeAdaptersTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() { test::isolateSettings(); }

  void aModelLoadSwitchesTheRobotOfTheOneSession() {
    ManualSessionClock clock;
    auto controller = test::steppedKr5(clock);
    QVERIFY(controller);
    const Session* session = controller->session();
    Eigen::Isometry3d T_world_base = Eigen::Isometry3d::Identity();
    T_world_base.translation() = Eigen::Vector3d(1.0, 2.0, 0.0);
    controller->placement().placeManually(T_world_base);
    QTemporaryDir dir;
    controller->headset().setTokenFile((dir.path() + "/headset-token").toStdString());
    std::string error;
    QVERIFY2(controller->headset().start("127.0.0.1", 0, error), error.c_str());
    const quint16 port = controller->headset().port();
    QSignalSpy stopped(controller.get(), &SessionController::stopped);
    QSignalSpy about(controller.get(), &SessionController::aboutToChangeModel);

    QVERIFY2(controller->loadModel(bundledKr5Urdf(), {}, error), error.c_str());
    test::advance(*controller, clock, 0.1);  // polls the switch's events
    QCOMPARE(controller->session(), session);
    QCOMPARE(about.count(), 1);
    QVERIFY(controller->headset().listening());
    QCOMPARE(controller->headset().port(), port);
    // As a new session starts: no place, and the simulated robot connected again.
    QCOMPARE(controller->placement().placement(), Placement::None);
    QVERIFY(controller->placement().T_world_base().isApprox(Eigen::Isometry3d::Identity()));
    QVERIFY(controller->robot().isSimulated());
    QCOMPARE(controller->robot().status().state, LinkState::Connected);
    QVERIFY(test::maxAbsDiff(controller->guidance().commandedJoints(),
                             controller->guidance().homeJoints()) < 1e-12);
    // The switch's own stop is no Stop from a headset.
    QCOMPARE(stopped.count(), 0);
    QCOMPARE(linesEndingWith(*controller, "Stop requested by a headset."), 0);
    controller->headset().stop();
  }

  void aModelThatCannotBeLoadedOrSwitchedInLeavesTheRobot() {
    ManualSessionClock clock;
    auto controller = test::steppedKr5(clock);
    QVERIFY(controller);
    const Session* session = controller->session();
    std::string error;
    QVERIFY(!controller->loadModel("/nonexistent/robot.urdf", {}, error));
    QVERIFY2(error.find("/nonexistent/robot.urdf") != std::string::npos, error.c_str());
    QCOMPARE(linesEndingWith(*controller, QString::fromStdString(
                                              "Cannot load /nonexistent/robot.urdf: " + error)),
             1);

    RecorderSettings recording;
    QVERIFY2(controller->robot().startRecording(recording, error), error.c_str());
    QSignalSpy changed(controller.get(), &SessionController::modelChanged);
    QVERIFY(!controller->loadModel(bundledKr5Urdf(), {}, error));
    const std::string refused =
        "robot: a recording is running: stop it before switching the robot (its waypoints are "
        "the current robot's joints)";
    QCOMPARE(error, refused);
    QCOMPARE(changed.count(), 1);  // the panels show the robot that stays
    QCOMPARE(controller->session(), session);
    QVERIFY(controller->robot().recording());
    QCOMPARE(controller->robot().status().state, LinkState::Connected);
    QVERIFY(controller->robot().stopRecording().has_value());
  }

  void speedCapReachesTheLinkAtEveryConnectAndModelLoad() {
    ManualSessionClock clock;
    auto controller = test::steppedKr5(clock);
    QVERIFY(controller);
    QSignalSpy changed(&controller->robot(), &RobotLinkAdapter::speedCapChanged);
    controller->robot().setTcpSpeedCap(0.1);
    QCOMPARE(changed.count(), 1);
    QCOMPARE(controller->session()->link().tcpSpeedCap(), 0.1);

    controller->robot().disconnectRobot();
    controller->robot().setTcpSpeedCap(0.05);
    std::string error;
    QVERIFY2(controller->robot().connectSimulated(error), error.c_str());
    QCOMPARE(controller->session()->link().tcpSpeedCap(), 0.05);

    // A new model means a new Session (and link): it starts with the cap the operator set.
    QVERIFY2(controller->loadModel(bundledKr5Urdf(), {}, error), error.c_str());
    QVERIFY(controller->robot().connected());
    QCOMPARE(controller->session()->link().tcpSpeedCap(), 0.05);
  }

  void aRefusedJointCommandIsLoggedOnceUntilOneGoesThrough() {
    ManualSessionClock clock;
    auto controller = test::steppedKr5(clock);
    QVERIFY(controller);
    GuidanceAdapter& guidance = controller->guidance();
    const KinematicModel& kin = controller->session()->robot().kinematics();
    JointVector outside = guidance.homeJoints();
    outside[0] = kin.upper[0] + 0.5;  // A1 half a radian past its upper limit
    QSignalSpy targets(controller.get(), &SessionController::targetsChanged);

    QVERIFY(!guidance.commandJoints(outside));
    QVERIFY(!guidance.commandJoints(outside));  // a slider drag sends many
    const QString refused = "warning: Joint command refused: the joints lie outside the limits";
    QCOMPARE(linesEndingWith(*controller, refused), 1);
    QCOMPARE(targets.count(), 0);
    QVERIFY(test::maxAbsDiff(guidance.commandedJoints(), guidance.homeJoints()) < 1e-12);

    JointVector inside = guidance.homeJoints();
    inside[0] += 0.2;
    QVERIFY(guidance.commandJoints(inside));
    QCOMPARE(targets.count(), 1);  // the robot panel hears of it through the controller
    QVERIFY(test::maxAbsDiff(guidance.commandedJoints(), inside) < 1e-12);
    QVERIFY(!guidance.commandJoints(outside));
    QCOMPARE(linesEndingWith(*controller, refused), 2);
  }

  void aReplaysControlRefusesTheRobotPanelUntilGivenBack() {
    ManualSessionClock clock;
    auto controller = test::steppedKr5(clock);
    QVERIFY(controller);
    GuidanceAdapter& guidance = controller->guidance();
    const Result<RobotLink*> replay_link = guidance.beginReplay();
    QVERIFY2(replay_link, test::errorText(replay_link).c_str());
    QVERIFY(*replay_link == controller->session()->link().get());
    QVERIFY(!guidance.home());
    QCOMPARE(linesEndingWith(*controller, "Joint command refused: replay has control"), 1);

    QSignalSpy targets(controller.get(), &SessionController::targetsChanged);
    guidance.endReplay();
    QCOMPARE(targets.count(), 1);
    QVERIFY(guidance.home());
    QCOMPARE(linesEndingWith(*controller, "Moving home."), 1);
  }

  void collisionCheckingOffStaysOffAcrossAModelLoad() {
    ManualSessionClock clock;
    auto controller = test::steppedKr5(clock);
    QVERIFY(controller);
    std::string error;
    QVERIFY2(controller->scans().load(demoScanFile(), error), error.c_str());
    // A placed robot brings the collision world (the runner builds it off the GUI thread).
    const auto placeAndSettle = [&] {
      controller->placement().placeManually(Eigen::Isometry3d::Identity());
      return test::settleCollisionScene(*controller);
    };
    QVERIFY(placeAndSettle());
    QVERIFY(controller->collision().checking());
    QVERIFY(controller->session()->guard().collisionEnabled());
    QVERIFY(controller->collision().scanActive());
    controller->collision().setChecking(false);
    QVERIFY(!controller->session()->guard().collisionEnabled());
    QVERIFY(!controller->collision().scanActive());
    QCOMPARE(linesEndingWith(*controller, "Collision checking off."), 1);

    QVERIFY2(controller->loadModel(bundledKr5Urdf(), {}, error), error.c_str());
    QVERIFY(placeAndSettle());
    QVERIFY(!controller->collision().checking());
    QVERIFY(!controller->session()->guard().collisionEnabled());
    QVERIFY(!controller->collision().scanActive());
    controller->collision().setChecking(true);  // the world is there: checking was what was off
    QVERIFY(controller->session()->guard().collisionEnabled());
    QVERIFY(controller->collision().scanActive());
    QCOMPARE(linesEndingWith(*controller, "Collision checking on."), 1);
  }

  void withoutAModelEveryAdapterRefusesWithOneMessage() {
    SessionControllerOptions options;
    options.poll_timer = false;
    SessionController controller(options);
    std::string error;
    QVERIFY(!controller.robot().connectSimulated(error));
    QCOMPARE(error, std::string("No robot model is loaded."));
    error.clear();
    QVERIFY(!controller.robot().startRecording(RecorderSettings{}, error));
    QCOMPARE(error, std::string("No robot model is loaded."));
    error.clear();
    QVERIFY(!controller.headset().start("127.0.0.1", 0, error));
    QCOMPARE(error, std::string("No robot model is loaded."));
    QCOMPARE(test::errorText(controller.guidance().beginReplay()),
             std::string("no robot model is loaded"));
    QVERIFY(!controller.guidance().commandJoints(JointVector::Zero(6)));
    QVERIFY(controller.guidance().commandedJoints().size() == 0);
    QCOMPARE(controller.collision().scene(), nullptr);
  }
};

QTEST_GUILESS_MAIN(BridgeAdaptersTest)
#include "bridge_adapters_test.moc"
