// The Registration and Trajectories panels on the embedded default, headless (no 3D view):
// registration of the KR 5 to a synthetic scan with known ground truth, and recording.
#include <QListWidget>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>
#include <memory>

#include "core/registration/scan_io.hpp"
#include "core/registration/synthetic_scene.hpp"
#include "widget_test_support.hpp"
#include "widgets/panels/registration_panel.hpp"
#include "widgets/panels/text_panels.hpp"
#include "widgets/registration_job.hpp"

using namespace hg;

class PanelsTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() {
    test::isolateSettings();
    m_controller = std::make_unique<SessionController>();
    StartupRequest request;
    request.scan = "/nonexistent/none.ply";  // checked below: a missing --scan is an error
    StartupResult started = startSession(*m_controller, request);
    QVERIFY(started.error.find("--scan: ") == 0);
    QVERIFY2(started.error.find("/nonexistent/none.ply") != std::string::npos,
             started.error.c_str());
    QVERIFY(test::waitSettled(*m_controller));
  }

  void cleanupTestCase() { m_controller.reset(); }

  void registersTheRobotToASyntheticScan() {
    const Session& session = *m_controller->session();
    SyntheticSceneSettings scene_settings;
    scene_settings.seed = 5;
    scene_settings.viewpoints = 2;
    const SyntheticScene scene = makeSyntheticScene(session.model(), session.kinematics(),
                                                    m_controller->measuredJoints(), scene_settings);
    QTemporaryDir dir;
    const std::string file = dir.filePath("cell.ply").toStdString();
    saveCloud(file, scene.cloud);
    std::string error;
    QVERIFY2(m_controller->scans().load(file, error), error.c_str());
    // The seed: the true base 6 cm and 8° off.
    SeedPose seed;
    seed.position_m = scene.T_world_base.translation() + Eigen::Vector3d(0.05, -0.03, 0.0);
    const Eigen::Matrix3d& R = scene.T_world_base.linear();
    seed.yaw_rad = std::atan2(R(1, 0), R(0, 0)) + 8.0 * 3.14159265358979 / 180.0;
    m_controller->placement().setSeed(seed);

    RegistrationPanel panel(*m_controller);
    QSignalSpy finished(panel.job(), &RegistrationJob::finished);
    QVERIFY2(panel.startRegistration(), qPrintable(panel.resultText()));
    QVERIFY(panel.job()->running());
    QVERIFY2(!panel.startRegistration(), "a second registration started while one runs");
    QVERIFY(finished.wait(120000));
    QVERIFY2(panel.resultText().contains("accepted"), qPrintable(panel.resultText()));
    const Eigen::Isometry3d T = m_controller->placement().T_world_base();
    const double position_error = (T.translation() - scene.T_world_base.translation()).norm();
    const double angle_error = Eigen::AngleAxisd(T.linear().transpose() * R).angle();
    qInfo("registration: %s; error %.1f mm, %.2f°", qPrintable(panel.resultText()),
          position_error * 1e3, angle_error * 180 / 3.14159265358979);
    QVERIFY(position_error < 0.02);
    QVERIFY(angle_error < 2.0 * 3.14159265358979 / 180.0);
    // The scan is coloured by distance: points on the robot turn green.
    int green = 0;
    for (const Eigen::Vector4f& c : m_controller->scans().scan().colors)
      if (c.y() > 0.8f && c.x() < 0.3f) ++green;
    QVERIFY2(green > static_cast<int>(scene.robot_points) / 3,
             qPrintable(QString("%1 green of %2 robot points").arg(green).arg(scene.robot_points)));
    m_controller->placement().setT_world_base(Eigen::Isometry3d::Identity());
  }

  void cancelsARegistration() {
    RegistrationPanel panel(*m_controller);
    QSignalSpy finished(panel.job(), &RegistrationJob::finished);
    QVERIFY(panel.startRegistration());
    panel.job()->cancel();
    QVERIFY(finished.wait(60000));
    QVERIFY2(panel.resultText().contains("cancelled"), qPrintable(panel.resultText()));
  }

  void recordsSavesAndOpensATrajectory() {
    TrajectoriesPanel panel(*m_controller);
    QVERIFY(panel.startRecording());
    JointVector target = m_controller->homeJoints();
    target[0] += 0.2;
    QVERIFY(m_controller->commandJoints(target));
    QVERIFY(test::waitFor([&] { return m_controller->robot().status().moving; }, 2000));
    QVERIFY(test::waitArrived(*m_controller, target));
    QTest::qWait(300);
    panel.stopRecording();
    QCOMPARE(panel.trajectories().size(), std::size_t(1));
    const Trajectory& recorded = panel.trajectories().front();
    QVERIFY(recorded.size() > 5);
    QCOMPARE(recorded.metadata.joint_names.size(), std::size_t(6));
    QVERIFY(std::abs(recorded.waypoints.back().q[0] - target[0]) < 1e-3);
    for (std::size_t i = 1; i < recorded.size(); ++i)
      QVERIFY(recorded.waypoints[i].t_s > recorded.waypoints[i - 1].t_s);
    QTemporaryDir dir;
    const QString file = dir.filePath("taught.json");
    QVERIFY(panel.saveSelected(file));
    QVERIFY(panel.openFile(file));
    QCOMPARE(panel.trajectories().size(), std::size_t(2));
    QVERIFY(panel.trajectories()[1].waypoints == recorded.waypoints);
    QVERIFY(!panel.openFile(dir.filePath("missing.json")));
    QVERIFY(m_controller->home());
    QVERIFY(test::waitArrived(*m_controller, m_controller->homeJoints()));
  }

 private:
  std::unique_ptr<SessionController> m_controller;
};

QTEST_MAIN(PanelsTest)
#include "panels_test.moc"
