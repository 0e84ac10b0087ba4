// Cell files in the app: File → Save Cell writes the workstation (model and package paths,
// robot link, headset settings with the token file, the accepted registration with its date and
// figures, the registration seed, the last result's figures, the scan and its colouring, the
// camera and the trajectories), and opening it in a fresh window restores it all: Register
// works right after opening the demo cell.
#include <QDir>
#include <QFile>
#include <QLineEdit>
#include <QSignalSpy>
#include <QSpinBox>
#include <QTemporaryDir>
#include <QTest>
#include <memory>
#include <random>

#include "bridge/headset_server_adapter.hpp"
#include "bridge/registration_job.hpp"
#include "bridge/resource_paths.hpp"
#include "bridge/trajectory_document.hpp"
#include "core/cell/cell_file.hpp"
#include "core/trajectory/trajectory_io.hpp"
#include "tests/bridge/bridge_test_support.hpp"
#include "tests/support/placements.hpp"
#include "tests/support/registration_truth.hpp"
#include "widgets/main_window.hpp"
#include "widgets/panels/connections_panel.hpp"
#include "widgets/panels/registration_panel.hpp"
#include "widgets/panels/registration_results.hpp"
#include "widgets/panels/robot_panel.hpp"
#include "widgets/panels/text_panels.hpp"
#include "widgets/panels/trajectory_panel.hpp"
#include "widgets/viewport/viewport_widget.hpp"

using namespace hg;

namespace {

std::vector<Trajectory> trajectoriesOf(const TrajectoriesPanel& panel) {
  std::vector<Trajectory> out;
  for (const TrajectoryDocument* document : panel.documents())
    out.push_back(document->trajectory());
  return out;
}

Trajectory taughtPath(const KinematicModel& model, int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  Trajectory t;
  t.metadata.name = "taught " + std::to_string(seed);
  t.metadata.robot = model.robot_name;
  t.metadata.joint_names = model.joint_names;
  t.metadata.created_utc = "2026-12-17T18:30:00Z";
  t.metadata.source = "recording";
  for (int i = 0; i < n; ++i) {
    Waypoint w;
    w.t_s = 0.1 * i;
    w.q = JointVector::Zero(model.dof());
    for (int j = 0; j < model.dof(); ++j) w.q[j] = u(rng);
    t.waypoints.push_back(w);
  }
  return t;
}

Eigen::Isometry3d registrationPose() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(1.047, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(1.01, 0.59, -1.7);
  return T;
}

}  // namespace

class CellTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() { test::isolateSettings(); }

  void saveCellAndReopenRestoresTheWorkstation() {
    const QString cell_file = m_dir.path() + "/line 3/welding.hgcell";
    QDir().mkpath(m_dir.path() + "/line 3");
    std::vector<Trajectory> saved;
    {
      SessionController controller;
      QVERIFY(startSession(controller, {}).error.empty());  // KR 5, simulated, demo scan
      MainWindowOptions options;
      options.use_settings = false;
      MainWindow window(controller, options);
      window.headset()->setTokenFile((m_dir.path() + "/line 3/token").toStdString());
      window.connectionsPanel()->headsetPortBox()->setValue(9876);
      window.connectionsPanel()->headsetAddressEdit()->setText("0.0.0.0");
      controller.placement().acceptRegistration(test::registrationAt(
          registrationPose(), "RMS 1.8 mm — accepted", {1.8, 0.93, 0, 0}, "2026-12-17T18:00:00Z"));
      auto* list = window.findChild<TrajectoriesPanel*>();
      QVERIFY(list);
      for (unsigned seed : {1u, 2u}) {
        const QString file = m_dir.path() + QString("/path%1.json").arg(seed);
        saveTrajectory(taughtPath(controller.session()->robot().kinematics(), 30, seed),
                       file.toStdString());
        QVERIFY(list->openFile(file));
      }
      saved = trajectoriesOf(*list);
      QVERIFY(window.saveCell(cell_file));
      QCOMPARE(window.cellFile(), cell_file);
    }
    // The document on disk: no token in it, the registration with its figures.
    const Cell on_disk = loadCell(cell_file.toStdString());
    QCOMPARE(on_disk.model_file, bundledKr5Urdf());
    QVERIFY(on_disk.registration.has_value());
    QCOMPARE(on_disk.registration->figures.rms_mm, 1.8);
    QCOMPARE(on_disk.trajectories.size(), std::size_t(2));

    SessionController controller;
    // A different start: no robot link, no scan; the cell brings them.
    StartupRequest bare;
    bare.robot = StartupRequest::Robot::None;
    QVERIFY(startSession(controller, bare).error.empty());
    MainWindowOptions options;
    options.use_settings = false;
    MainWindow window(controller, options);
    QVERIFY2(window.openCell(cell_file), qPrintable(controller.messages().join("\n")));
    QCOMPARE(controller.modelFile(), bundledKr5Urdf());
    QCOMPARE(controller.robot().specText(), QString("sim"));
    // Restored unverified: a headset's world frame is new every session.
    QCOMPARE(controller.placement().placement(), Placement::Unverified);
    QVERIFY(controller.placement().T_world_base().matrix() == registrationPose().matrix());
    QCOMPARE(controller.placement().current().date_utc, std::string("2026-12-17T18:00:00Z"));
    QCOMPARE(controller.placement().current().figures.fitness, 0.93);
    QCOMPARE(controller.session()->placement().registrationQuality(),
             std::string("RMS 1.8 mm — accepted"));
    QCOMPARE(controller.scans().scan().file, demoScanFile());
    QCOMPARE(window.connectionsPanel()->headsetPortBox()->value(), 9876);
    QCOMPARE(window.connectionsPanel()->headsetAddressEdit()->text(), QString("0.0.0.0"));
    QCOMPARE(window.headset()->tokenFile(),
             std::filesystem::path((m_dir.path() + "/line 3/token").toStdString()));
    auto* list = window.findChild<TrajectoriesPanel*>();
    const std::vector<Trajectory> reopened = trajectoriesOf(*list);
    QCOMPARE(reopened.size(), saved.size());
    for (std::size_t i = 0; i < saved.size(); ++i)
      QVERIFY2(reopened[i] == saved[i], "a trajectory changed on the way");
  }

  void theSeedTheResultTheColouringAndTheCameraReopen() {
    const QString cell_file = m_dir.path() + "/demo/demo.hgcell";
    QDir().mkpath(m_dir.path() + "/demo");
    // Near the demo robot's base (resources/scans/README.md), not the startup's seed.
    CellSeed seed;
    seed.position_m = Eigen::Vector3d(1.0, 0.65, -1.66);
    seed.yaw_rad = 66.0 * M_PI / 180.0;
    const Eigen::Vector3d target(0.9, 0.7, -1.2);
    const RegistrationResult shown = test::fakeRegistrationResult(0.93, 12).registration;
    std::vector<Eigen::Vector4f> colors;
    QStringList metrics;
    const QStringList names = {"rms",       "fitness", "overlap", "explained",
                               "ambiguity", "time",    "gate"};
    {
      SessionController controller;
      QVERIFY(startSession(controller, {}).error.empty());  // KR 5, simulated, demo scan
      MainWindowOptions options;
      options.use_settings = false;
      MainWindow window(controller, options);
      QVERIFY2(window.viewport(), "the camera needs the 3D view (xvfb-run)");
      controller.placement().setSeed(seed);
      controller.placement().acceptRegistration(
          test::registrationAt(test::demoScanTruth(), "RMS 1.8 mm", {1.8, 0.93, 0, 0}));
      controller.scans().setColors(placedRobotDistanceColors(controller), ScanColoring::Distance);
      colors = controller.scans().scan().colors;
      auto* panel = window.findChild<RegistrationPanel*>();
      panel->showRestoredResult(shown);
      for (const QString& name : names) metrics << panel->results()->metric(name);
      window.viewport()->restoreCamera(target, 2.75, -0.9, 0.45);
      QVERIFY(window.saveCell(cell_file));
    }
    // The distance colouring is green where the robot stands in the scan (within 5 mm).
    const Eigen::Vector4f green(0.2f, 0.85f, 0.3f, 1.0f);
    const auto greens = std::count(colors.begin(), colors.end(), green);
    qInfo("distance colouring: %lld of %zu scan points within 5 mm of the robot",
          static_cast<long long>(greens), colors.size());
    QVERIFY2(greens > 100, qPrintable(QString::number(greens)));

    SessionController controller;
    StartupRequest bare;  // no robot link, no scan, so no startup seed
    bare.robot = StartupRequest::Robot::None;
    QVERIFY(startSession(controller, bare).error.empty());
    MainWindowOptions options;
    options.use_settings = false;
    MainWindow window(controller, options);
    QVERIFY(controller.placement().seed().position_m != seed.position_m);
    QVERIFY2(window.openCell(cell_file), qPrintable(controller.messages().join("\n")));
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QTest::qWait(200);  // the view's first frames, which frame the robot unless a camera came
    QVERIFY(controller.placement().seed().position_m == seed.position_m);
    QCOMPARE(controller.placement().seed().yaw_rad, seed.yaw_rad);
    QCOMPARE(controller.scans().coloring(), ScanColoring::Distance);
    QCOMPARE(controller.scans().scan().colors.size(), colors.size());
    float worst = 0.0f;
    for (std::size_t i = 0; i < colors.size(); ++i)
      worst =
          std::max(worst, (controller.scans().scan().colors[i] - colors[i]).cwiseAbs().maxCoeff());
    QVERIFY2(worst < 1e-6f, qPrintable(QString::number(worst)));
    const OrbitCamera& camera = window.viewport()->camera();
    QVERIFY(camera.target() == target);
    QCOMPARE(camera.distance(), 2.75);
    QCOMPARE(camera.yaw(), -0.9);
    QCOMPARE(camera.pitch(), 0.45);
    auto* panel = window.findChild<RegistrationPanel*>();
    QStringList reopened;
    for (const QString& name : names) reopened << panel->results()->metric(name);
    QCOMPARE(reopened, metrics);
    QVERIFY2(reopened[0] == "7.73 mm" && reopened[5].contains("41 iterations"),
             qPrintable(reopened.join(" | ")));
    QVERIFY(!panel->hasPendingResult());

    // Register right away: the restored seed is where registration starts, and it passes.
    QSignalSpy finished(panel->job(), &RegistrationJob::finished);
    QVERIFY2(panel->startRegistration(), qPrintable(panel->resultText()));
    QVERIFY(finished.wait(120000));
    QVERIFY2(panel->resultText().contains("passes the gate"), qPrintable(panel->resultText()));
    const test::PoseError e =
        test::poseError(test::demoScanTruth(), panel->shownResult()->T_world_base);
    qInfo("Register after reopening: %s; error %.1f mm, %.2f°", qPrintable(panel->resultText()),
          e.mm, e.deg);
    QVERIFY2(e.mm < 5.0 && e.deg < 0.5, qPrintable(QString("%1 mm, %2°").arg(e.mm).arg(e.deg)));
  }

  void inlineTrajectoriesAreListedUnmodified() {
    SessionController controller;
    QVERIFY(startSession(controller, {}).error.empty());
    const KinematicModel& kin = controller.session()->robot().kinematics();
    const Trajectory inline_path = taughtPath(kin, 12, 7);
    const Trajectory file_path = taughtPath(kin, 20, 8);
    const QString file = m_dir.path() + "/referenced.json";
    saveTrajectory(file_path, file.toStdString());
    Cell cell;
    cell.model_file = bundledKr5Urdf();
    cell.trajectories.push_back({{}, inline_path});
    cell.trajectories.push_back({file.toStdString(), file_path});
    const QString cell_file = m_dir.path() + "/inline.hgcell";
    saveCell(cell, cell_file.toStdString());
    const QString text = [&] {
      QFile f(cell_file);
      return f.open(QIODevice::ReadOnly) ? QString::fromUtf8(f.readAll()) : QString();
    }();
    QVERIFY2(text.contains("\"document\""), "the test needs an inline document");

    MainWindowOptions options;
    options.use_settings = false;
    MainWindow window(controller, options);
    QVERIFY2(window.openCell(cell_file), qPrintable(controller.messages().join("\n")));
    auto* list = window.findChild<TrajectoriesPanel*>();
    const std::vector<TrajectoryDocument*> documents = list->documents();
    QCOMPARE(documents.size(), std::size_t(2));
    QVERIFY(documents[0]->trajectory() == inline_path);
    QVERIFY(documents[0]->file().isEmpty());
    QVERIFY(!documents[0]->modified());  // it is stored in the cell
    QVERIFY(!documents[0]->title().contains("*"));
    QVERIFY(documents[1]->trajectory() == file_path);
    QCOMPARE(documents[1]->file(), file);
    QVERIFY(!documents[1]->modified());
    for (const QString& message : controller.messages())
      QVERIFY2(!message.contains("warning") && !message.contains("error"), qPrintable(message));
  }

  void aNewerCellIsRefusedNamingItsVersion() {
    const QString file = m_dir.path() + "/future.hgcell";
    QFile f(file);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write(R"({"format":"handguide-cell","schema_version":3,"model":{"file":"x.urdf"}})");
    f.close();
    SessionController controller;
    QVERIFY(startSession(controller, {}).error.empty());
    MainWindowOptions options;
    options.use_settings = false;
    MainWindow window(controller, options);
    QVERIFY(!window.openCell(file));
    QVERIFY2(controller.messages().last().contains(
                 "schema_version: 3 is newer than this HandGuide reads (1)"),
             qPrintable(controller.messages().last()));
    QCOMPARE(controller.modelFile(), bundledKr5Urdf());  // nothing changed
  }

 private:
  QTemporaryDir m_dir;
};

QTEST_MAIN(CellTest)
#include "cell_test.moc"
