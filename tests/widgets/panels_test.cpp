// The Registration and Trajectories panels on the embedded default, headless (no 3D view):
// registration of the KR 5 to a synthetic scan with known ground truth (results, Accept and
// Reject through the Session, the rule shown), Cancel, and recording.
#include <QApplication>
#include <QGroupBox>
#include <QListWidget>
#include <QPushButton>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>
#include <memory>

#include "bridge/registration_job.hpp"
#include "bridge/trajectory_document.hpp"
#include "core/registration/scan_io.hpp"
#include "synthetic/synthetic_scene.hpp"
#include "tests/bridge/bridge_test_support.hpp"
#include "tests/support/placements.hpp"
#include "widgets/panels/registration_panel.hpp"
#include "widgets/panels/registration_results.hpp"
#include "widgets/panels/registration_settings_form.hpp"
#include "widgets/panels/trajectory_panel.hpp"

using namespace hg;

namespace {

QPushButton* button(const QWidget& parent, const QString& text) {
  for (QPushButton* b : parent.findChildren<QPushButton*>())
    if (b->text() == text) return b;
  return nullptr;
}

/// The focus is not inside the group box titled `title`.
void verifyFocusNotIn(const QWidget& parent, const QString& title) {
  QWidget* focus = QApplication::focusWidget();
  for (QGroupBox* box : parent.findChildren<QGroupBox*>())
    if (box->title().startsWith(title))
      QVERIFY2(!focus || !box->isAncestorOf(focus),
               qPrintable(QString("the focus went to a %1 in \"%2\"")
                              .arg(focus->metaObject()->className(), box->title())));
}

}  // namespace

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
    const SyntheticScene scene =
        makeSyntheticScene(session.robot().model(), session.robot().kinematics(),
                           m_controller->measuredJoints(), scene_settings);
    QTemporaryDir dir;
    const std::string file = dir.filePath("cell.ply").toStdString();
    saveCloud(file, scene.cloud);
    std::string error;
    QVERIFY2(m_controller->scans().load(file, error), error.c_str());
    // The seed: the true base 6 cm and 8° off.
    CellSeed seed;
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
    QVERIFY2(panel.resultText().contains("passes the gate"), qPrintable(panel.resultText()));
    QVERIFY(panel.hasPendingResult());
    // Before Accept the hologram shows the result, but the Session has accepted nothing.
    QCOMPARE(m_controller->placement().placement(), Placement::None);
    const RegistrationResult& r =
        finished.front().at(0).value<RegistrationJobResult>().registration;
    QCOMPARE(panel.results()->metric("rms"), QString("%1 mm").arg(r.rms_mm, 0, 'f', 2));
    QCOMPARE(panel.results()->metric("gate"), QString("passed"));
    QVERIFY(r.bound_mm > 0.0);
    QCOMPARE(panel.results()->metric("bound"),
             QString("%1 mm, %2° (the collision stop against the scan adds it)")
                 .arg(r.bound_mm, 0, 'f', 1)
                 .arg(r.bound_deg, 0, 'f', 2));
    // The RMS plot: one point per iteration of the final alignment, ending at its last residual.
    const QList<QPointF> plotted = panel.results()->plottedRms();
    QVERIFY(!plotted.isEmpty());
    QCOMPARE(plotted.size(), static_cast<qsizetype>(r.residual_history_mm.size()));
    QCOMPARE(plotted.back().y(), r.residual_history_mm.back());
    for (const QPointF& p : plotted)  // point-to-plane residuals within the 5 cm pair limit
      QVERIFY2(p.y() > 0.0 && p.y() < 50.0, qPrintable(QString::number(p.y())));
    qInfo("RMS per iteration: %lld iterations, %.2f mm → %.2f mm",
          static_cast<long long>(plotted.size()), plotted.front().y(), plotted.back().y());
    QVERIFY(panel.acceptResult());
    QCOMPARE(m_controller->placement().placement(), Placement::Registered);
    // The session keeps the accepted result's bound with the placement.
    QCOMPARE(m_controller->placement().current().bound().translation_m, r.bound_mm / 1000.0);
    QCOMPARE(m_controller->placement().current().bound().rotation_rad, r.bound_deg * M_PI / 180.0);
    // With the result's figures, dated by the accept.
    const RobotPlacement accepted = m_controller->placement().current();
    QCOMPARE(accepted.figures, (RegistrationFigures{r.rms_mm, r.fitness, r.bound_mm, r.bound_deg}));
    QVERIFY(!accepted.date_utc.empty());
    QVERIFY(!panel.acceptResult());  // nothing pending any more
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

    // A second run from another seed, rejected: the accepted placement comes back, and so do
    // the colours. While it waits for the decision the hologram shows it, unaccepted.
    const std::vector<Eigen::Vector4f> colors = m_controller->scans().scan().colors;
    seed.position_m += Eigen::Vector3d(-0.04, 0.05, 0.0);
    m_controller->placement().setSeed(seed);
    QSignalSpy again(panel.job(), &RegistrationJob::finished);
    QVERIFY(panel.startRegistration());
    QVERIFY(again.wait(120000));
    QVERIFY(panel.hasPendingResult());
    QVERIFY(!m_controller->placement().T_world_base().isApprox(T, 1e-12));
    QCOMPARE(m_controller->placement().placement(), Placement::None);
    QVERIFY(panel.rejectResult());
    QCOMPARE(m_controller->placement().placement(), Placement::Registered);
    QVERIFY(m_controller->placement().T_world_base().isApprox(T, 1e-12));
    // With its own figures, date and quality, not the rejected run's.
    QCOMPARE(m_controller->placement().current().figures, accepted.figures);
    QCOMPARE(m_controller->placement().current().date_utc, accepted.date_utc);
    QCOMPARE(m_controller->placement().current().quality, accepted.quality);
    QVERIFY(m_controller->scans().scan().colors == colors);
    m_controller->placement().setT_world_base(Eigen::Isometry3d::Identity());
  }

  void saysWhatTheResultIsAfterTheDecision() {
    // A finished run as the job reports it (no registration needed): the line asks for the
    // decision until it is made, then says what was decided, and the focus stays out of the
    // Manual placement boxes (a key press there would move the robot's placement).
    RegistrationPanel panel(*m_controller);
    panel.show();
    QVERIFY(QTest::qWaitForWindowExposed(&panel));
    panel.activateWindow();
    const bool active = QTest::qWaitForWindowActive(&panel);
    if (!active) qInfo("the panel's window did not activate: the focus is not checked");
    emit panel.job()->finished(test::fakeRegistrationResult(0.93, 41));
    QVERIFY(panel.hasPendingResult());
    QVERIFY2(panel.resultText().contains("passes the gate: Accept or Reject it"),
             qPrintable(panel.resultText()));
    QPushButton* accept = button(panel, "Accept");
    QVERIFY(accept && accept->isEnabled());
    accept->setFocus();
    QTest::mouseClick(accept, Qt::LeftButton);
    QCOMPARE(m_controller->placement().placement(), Placement::Registered);
    QVERIFY2(panel.resultText().startsWith("Accepted: RMS 7.7 mm"), qPrintable(panel.resultText()));
    QVERIFY2(panel.resultText().endsWith("passes the gate"), qPrintable(panel.resultText()));
    QVERIFY2(!panel.resultText().contains("Accept or Reject"), qPrintable(panel.resultText()));
    if (active) verifyFocusNotIn(panel, "Manual placement");
    // Reject after a new result: the line says so, without the request either.
    emit panel.job()->finished(test::fakeRegistrationResult(0.93, 41));
    QPushButton* reject = button(panel, "Reject");
    reject->setFocus();
    QTest::mouseClick(reject, Qt::LeftButton);
    QVERIFY2(panel.resultText().startsWith("Rejected: ") &&
                 !panel.resultText().contains("Accept or Reject"),
             qPrintable(panel.resultText()));
    if (active) verifyFocusNotIn(panel, "Manual placement");
    m_controller->placement().setT_world_base(Eigen::Isometry3d::Identity());
  }

  void showsEnoughDigitsToTellTheFitnessFromItsLimit() {
    RegistrationPanel panel(*m_controller);
    emit panel.job()->finished(test::fakeRegistrationResult(0.347, 5));  // the limit is 0.35
    QVERIFY(panel.hasPendingResult());
    QVERIFY2(panel.resultText().contains("fails the gate: fitness 0.347 is below 0.350"),
             qPrintable(panel.resultText()));
    QVERIFY2(panel.results()->metric("gate").contains("0.347 is below 0.350"),
             qPrintable(panel.results()->metric("gate")));
    QVERIFY(!panel.acceptResult());
    QVERIFY(panel.rejectResult());
    m_controller->placement().setT_world_base(Eigen::Isometry3d::Identity());
  }

  void aRejectionOnAOneSidedScanSaysWhereToScanFrom() {
    RegistrationPanel panel(*m_controller);
    RegistrationJobResult job = test::fakeRegistrationResult(0.347, 5);
    job.registration.side_coverage = {.front = 0.34, .back = 0.42, .left = 0.71, .right = 0.08};
    job.registration.advice = secondViewAdvice(job.registration.side_coverage);
    emit panel.job()->finished(job);
    const QString advice("the scan shows the robot's left side only: scan it from its right");
    QCOMPARE(panel.results()->metric("advice"), advice);
    QVERIFY2(panel.resultText().endsWith("0.350: the model does not match the scan; " + advice),
             qPrintable(panel.resultText()));
    QVERIFY(panel.rejectResult());
    emit panel.job()->finished(test::fakeRegistrationResult(0.9, 5));
    QCOMPARE(panel.results()->metric("advice"), QString("not needed"));
    QVERIFY(panel.rejectResult());
    m_controller->placement().setT_world_base(Eigen::Isometry3d::Identity());
  }

  void plotsWholeIterations() {
    RegistrationResults results;
    // Two iterations: ticks at 1 and 2 (the default five ticks over 1..2 read "1 1 1 1 2").
    results.show(test::fakeRegistrationResult(0.93, 2).registration);
    QCOMPARE(results.iterationAxisMin(), 1.0);
    QCOMPARE(results.iterationAxisMax(), 2.0);
    QCOMPARE(results.iterationTickInterval(), 1.0);
    // 41: whole steps with at most about eight ticks; the points are the plotted residuals.
    const RegistrationResult r = test::fakeRegistrationResult(0.93, 41).registration;
    results.show(r);
    QCOMPARE(results.iterationAxisMax(), 41.0);
    const double step = results.iterationTickInterval();
    QCOMPARE(step, std::round(step));
    QVERIFY((41.0 - 1.0) / step <= 8.0);
    QCOMPARE(results.plottedRms().size(), qsizetype(41));
    QCOMPARE(results.plottedRms().front().y(), r.residual_history_mm.front());
    // What is plotted and what the RMS row says are told apart.
    QVERIFY2(results.metric("plot_note").contains("41 iterations of the final alignment") &&
                 results.metric("plot_note").contains("point-to-plane"),
             qPrintable(results.metric("plot_note")));
  }

  void showsTheSessionsRule() {
    RegistrationPanel panel(*m_controller);
    // On the simulated robot the Session lets headset input through unreferenced.
    m_controller->placement().setT_world_base(Eigen::Isometry3d::Identity());
    QVERIFY2(panel.ruleText().contains("not referenced") &&
                 panel.ruleText().contains("may move the robot"),
             qPrintable(panel.ruleText()));
    m_controller->placement().placeManually(Eigen::Isometry3d::Identity());
    QVERIFY2(panel.ruleText().contains("teleoperation mode"), qPrintable(panel.ruleText()));
    m_controller->placement().setT_world_base(Eigen::Isometry3d::Identity());
  }

  void showsTheDriftFigureAndLogsIt() {
    RegistrationPanel panel(*m_controller);
    m_controller->placement().acceptRegistration(
        test::registrationAt(Eigen::Isometry3d::Identity(), "rms 5.0 mm"));
    m_controller->poll();
    // The headset hub's drift watch reports on the session it drives; here the test does.
    Session& session = const_cast<Session&>(*m_controller->session());
    session.placement().noteDrift(
        {0.0024, 0.1 * M_PI / 180.0, false},
        "the spatial map moved 2 mm / 0.1° under the robot (within 10 mm / 1°)");
    m_controller->poll();
    QVERIFY2(panel.ruleText().contains(
                 "Last drift check: the spatial map moved 2.4 mm / 0.10° under the robot, within "
                 "the bound."),
             qPrintable(panel.ruleText()));
    QVERIFY2(m_controller->messages().last().contains(
                 "Drift check: the spatial map moved 2 mm / 0.1° under the robot (within 10 mm / "
                 "1°)."),
             qPrintable(m_controller->messages().last()));
    session.placement().noteDrift(
        {0.031, 0.4 * M_PI / 180.0, true},
        "the spatial map moved 31 mm / 0.4° under the robot: register again");
    m_controller->poll();
    QVERIFY2(panel.ruleText().contains("The spatial map moved 31.0 mm / 0.40° under the robot: the "
                                       "registration is stale."),
             qPrintable(panel.ruleText()));
    QVERIFY2(m_controller->messages().join('\n').contains(
                 "Drift check: the spatial map moved 31 mm / 0.4° under the robot: register again. "
                 "The robot was stopped and the registration is stale"),
             qPrintable(m_controller->messages().join('\n')));
    m_controller->placement().setT_world_base(Eigen::Isometry3d::Identity());
    m_controller->poll();
  }

  void refusesAFailedResult() {
    // Gate thresholds no result can meet: the gate fails it, Accept is refused, Reject works.
    RegistrationPanel panel(*m_controller);
    RegistrationSettings settings = panel.settingsForm()->settings();
    settings.max_rms_mm = 0.5;
    settings.min_fitness = 1.0;
    panel.settingsForm()->setSettings(settings);
    QCOMPARE(panel.settingsForm()->settings().max_rms_mm, 0.5);
    QSignalSpy finished(panel.job(), &RegistrationJob::finished);
    QVERIFY(panel.startRegistration());
    QVERIFY(finished.wait(120000));
    QVERIFY2(panel.resultText().contains("fails the gate"), qPrintable(panel.resultText()));
    QVERIFY(panel.results()->metric("gate").startsWith("failed"));
    QVERIFY(!panel.acceptResult());
    QCOMPARE(m_controller->placement().placement(), Placement::None);
    QVERIFY(panel.rejectResult());
    QVERIFY(m_controller->placement().T_world_base().isApprox(Eigen::Isometry3d::Identity()));
  }

  void cancelsARegistration() {
    RegistrationPanel panel(*m_controller);
    QSignalSpy finished(panel.job(), &RegistrationJob::finished);
    QVERIFY(panel.startRegistration());
    // Cancel once the search runs (a full run takes far longer than that stage's start).
    QVERIFY(test::waitFor([&] { return panel.job()->progress() > 0.0; }, 60000));
    const QString stage = panel.job()->stage();
    panel.job()->cancel();
    QVERIFY(finished.wait(60000));
    QVERIFY2(panel.resultText().contains("cancelled"), qPrintable(panel.resultText()));
    const RegistrationJobResult result = finished.front().at(0).value<RegistrationJobResult>();
    qInfo("cancelled during stage '%s'", qPrintable(stage));
    QCOMPARE(result.registration.status, RegistrationStatus::Cancelled);
    QVERIFY(result.colors.empty());
    QVERIFY(!panel.hasPendingResult());
  }

  void recordsSavesAndOpensATrajectory() {
    TrajectoriesPanel panel(*m_controller);
    QVERIFY(panel.startRecording());
    JointVector target = m_controller->guidance().homeJoints();
    target[0] += 0.2;
    QVERIFY(m_controller->guidance().commandJoints(target));
    QVERIFY(test::waitFor([&] { return m_controller->robot().status().moving; }, 2000));
    QVERIFY(test::waitArrived(*m_controller, target));
    QTest::qWait(300);
    panel.stopRecording();
    QCOMPARE(panel.documents().size(), std::size_t(1));
    const Trajectory& recorded = panel.documents().front()->trajectory();
    QVERIFY(recorded.size() > 5);
    QCOMPARE(recorded.metadata.joint_names.size(), std::size_t(6));
    QVERIFY(std::abs(recorded.waypoints.back().q[0] - target[0]) < 1e-3);
    for (std::size_t i = 1; i < recorded.size(); ++i)
      QVERIFY(recorded.waypoints[i].t_s > recorded.waypoints[i - 1].t_s);
    QTemporaryDir dir;
    const QString file = dir.filePath("taught.json");
    QVERIFY(panel.saveSelected(file));
    QVERIFY(panel.openFile(file));
    QCOMPARE(panel.documents().size(), std::size_t(2));
    QVERIFY(panel.documents()[1]->trajectory().waypoints == recorded.waypoints);
    QVERIFY(!panel.openFile(dir.filePath("missing.json")));
    QVERIFY(m_controller->guidance().home());
    QVERIFY(test::waitArrived(*m_controller, m_controller->guidance().homeJoints()));
  }

 private:
  std::unique_ptr<SessionController> m_controller;
};

QTEST_MAIN(PanelsTest)
#include "panels_test.moc"
