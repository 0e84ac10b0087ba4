// The Trajectories panel on the stepped simulated robot with a manual clock (no sleeping):
// record a mouse-guided motion, edit a waypoint in the table, undo and redo, retime and replay it
// on the simulated robot, save, reopen and export KRL; the unsaved-changes prompt; the decimated
// joint plot of a 100,000-waypoint trajectory; the autosave journal of a recording and the
// recovery of what a crash left at the next start.
#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QLabel>
#include <QListWidget>
#include <QPushButton>
#include <QRegularExpression>
#include <QSignalSpy>
#include <QTableView>
#include <QTemporaryDir>
#include <QTest>
#include <QTimer>
#include <QUndoGroup>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>

#include "bridge/replay_controller.hpp"
#include "bridge/resource_paths.hpp"
#include "bridge/trajectory_document.hpp"
#include "core/trajectory/interpolation.hpp"
#include "core/trajectory/trajectory_io.hpp"
#include "tests/bridge/bridge_test_support.hpp"
#include "widgets/panels/autosave_recovery_dialog.hpp"
#include "widgets/panels/joint_plot.hpp"
#include "widgets/panels/trajectory_panel.hpp"
#include "widgets/panels/trajectory_replay_bar.hpp"
#include "widgets/panels/trajectory_table_model.hpp"

using namespace hg;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

}  // namespace

class TrajectoryPanelTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() {
    test::isolateSettings();
    m_controller = test::steppedKr5(m_clock);
    QVERIFY(m_controller);
    QCOMPARE(m_controller->robot().status().state, LinkState::Connected);
    m_panel = std::make_unique<TrajectoriesPanel>(*m_controller);
    QVERIFY(m_state.isValid());
    m_panel->setAutosaveFolder(std::filesystem::path(m_state.path().toStdString()) / "autosave");
  }

  void cleanupTestCase() {
    m_panel.reset();
    m_controller.reset();
  }

  void recordsEditsReplaysSavesAndExports() {
    // Record a mouse-guided motion: the virtual hand (what the viewport's mouse teleoperation
    // sends) holds link 3 and moves sideways; A1 turns.
    QVERIFY(m_panel->startRecording());
    const Session& session = *m_controller->session();
    const int link3 = session.robot().kinematics().frameIndex("link_3");
    const ConvexZone* zone = nullptr;
    for (const ConvexZone& z : session.guidance().zones().zones())
      if (z.frame == link3) zone = &z;
    QVERIFY(zone);
    const JointVector q0 = m_controller->measuredJoints();
    const Eigen::Vector3d start = m_controller->measuredPoses()[link3] * zone->centroid;
    for (int k = 0; k <= 30; ++k) {
      m_controller->handFrame(m_clock.now_s(), start + Eigen::Vector3d(0.0, 0.01 * k, 0.0), true,
                              link3);
      test::advance(*m_controller, m_clock, 0.02);
    }
    m_controller->release();
    test::advance(*m_controller, m_clock, 1.5);
    m_panel->stopRecording();
    QCOMPARE(m_panel->documents().size(), std::size_t(1));
    TrajectoryDocument* document = m_panel->current();
    QVERIFY(document);
    const Trajectory recorded = document->trajectory();
    // The recording was journalled in the autosave folder, and the journal stays (finished)
    // until the trajectory is saved: it holds what the list shows.
    const std::filesystem::path journal = document->autosaveJournal();
    QCOMPARE(journal.parent_path(), m_panel->autosaveFolder());
    QVERIFY(std::filesystem::exists(journal));
    const JournalRecovery journalled = recoverJournal(journal);
    QVERIFY(journalled.complete);
    // The journal holds the raw 50 Hz recording; the list holds it with the standing still at
    // its ends cut: a contiguous run of the journal's waypoints, shifted in time.
    const std::vector<Waypoint>& raw = journalled.trajectory.waypoints;
    for (std::size_t i = 1; i < raw.size(); ++i)
      QVERIFY(std::abs(raw[i].t_s - raw[i - 1].t_s - 0.02) < 1e-9 || i + 1 == raw.size());
    QVERIFY(recorded.size() > 2);
    std::size_t offset = 0;  // where the kept run starts: the still pose just before it moves
    while (offset + 1 < raw.size() && !(raw[offset + 1].q == recorded.waypoints[1].q)) ++offset;
    QVERIFY(offset + recorded.size() <= raw.size());
    for (std::size_t i = 0; i < recorded.size(); ++i) {
      QVERIFY(raw[offset + i].q == recorded.waypoints[i].q);
      QVERIFY(std::abs(raw[offset + i].t_s - raw[offset].t_s -
                       (recorded.waypoints[i].t_s - recorded.waypoints[0].t_s)) < 1e-9);
    }
    // The robot stood still for most of the 1.5 s after the release: that went.
    QVERIFY2(journalled.trajectory.duration() - recorded.duration() > 1.0,
             qPrintable(QString("%1 s raw, %2 s kept")
                            .arg(journalled.trajectory.duration())
                            .arg(recorded.duration())));
    QVERIFY2(m_controller->messages().back().contains("standing still trimmed"),
             qPrintable(m_controller->messages().back()));
    qInfo("recorded %zu waypoints over %.2f s; A1 turned %.2f°", recorded.size(),
          recorded.duration(), (m_controller->measuredJoints()[0] - q0[0]) / kDeg);
    QVERIFY(recorded.size() > 20);
    QVERIFY2(std::abs(m_controller->measuredJoints()[0] - q0[0]) > 2.0 * kDeg,
             "the guided hand did not move the robot");
    QVERIFY(test::maxAbsDiff(recorded.waypoints.back().q, m_controller->measuredJoints()) < 1e-3);
    QVERIFY(std::abs(recorded.waypoints.front().q[0] - q0[0]) < 1e-3);
    QCOMPARE(m_panel->model()->rowCount(), static_cast<int>(recorded.size()));
    QCOMPARE(m_panel->model()->columnCount(), 7);

    // Edit A2 of waypoint 5 in the table (degrees), then undo and redo.
    const QModelIndex cell = m_panel->model()->index(5, 2);
    const double a2_deg = recorded.waypoints[5].q[1] / kDeg;
    QVERIFY(m_panel->model()->setData(cell, a2_deg + 10.0, Qt::EditRole));
    const Trajectory edited = document->trajectory();
    QVERIFY(std::abs(edited.waypoints[5].q[1] - (recorded.waypoints[5].q[1] + 10.0 * kDeg)) <
            1e-12);
    QCOMPARE(edited.waypoints[5].q[0], recorded.waypoints[5].q[0]);
    QVERIFY(edited.waypoints[5].measured.size() == 0);  // an edited waypoint lost its measurement
    QVERIFY(edited.waypoints[4] == recorded.waypoints[4]);
    QVERIFY(m_panel->model()->data(cell, Qt::DisplayRole).toString() ==
            QString::number(a2_deg + 10.0, 'f', 2));
    QVERIFY(document->modified());
    QVERIFY(m_panel->undoGroup()->canUndo());
    m_panel->undoGroup()->undo();
    QVERIFY(document->trajectory() == recorded);
    m_panel->undoGroup()->redo();
    QVERIFY(document->trajectory() == edited);
    // A value outside the joint limits is refused before anything changes.
    QSignalSpy refused(m_panel->model(), &TrajectoryTableModel::editRefused);
    QVERIFY(!m_panel->model()->setData(cell, 720.0, Qt::EditRole));
    QCOMPARE(refused.size(), 1);
    QVERIFY2(refused.front().at(0).toString().contains("720.00° is outside its limits"),
             qPrintable(refused.front().at(0).toString()));
    QVERIFY(document->trajectory() == edited);

    // Replay needs a time law the robot can follow: retime (undoable too), then play it.
    const double edited_s = edited.duration();
    QVERIFY(m_panel->retime());
    const Trajectory retimed = document->trajectory();
    QVERIFY2(m_controller->messages().back().contains(
                 QString("Retimed: %1 s → %2 s, within the joint limits and the TCP speed cap of ")
                     .arg(edited_s, 0, 'f', 2)
                     .arg(retimed.duration(), 0, 'f', 2)),
             qPrintable(m_controller->messages().back()));
    QCOMPARE(retimed.interpolation, Interpolation::Quintic);
    QCOMPARE(retimed.size(), edited.size());
    ReplayController& replay = *m_panel->replay();
    // Scrubbing previews a ghost robot at that time of the trajectory.
    std::size_t ghosts = 0;
    const QMetaObject::Connection preview =
        connect(m_panel.get(), &TrajectoriesPanel::previewChanged,
                [&](const std::vector<Eigen::VectorXd>& joints) { ghosts = joints.size(); });
    m_panel->findChild<QTableView*>("trajectory_table")->clearSelection();
    m_panel->replayBar()->scrubber()->setValue(m_panel->replayBar()->scrubber()->maximum() / 2);
    QCOMPARE(ghosts, std::size_t(1));
    QVERIFY2(m_panel->replayBar()->play(), qPrintable(replay.message()));
    QCOMPARE(replay.state(), ReplayState::MovingToStart);
    QCOMPARE(ghosts, std::size_t(0));  // the replay moves the robot itself
    QVERIFY(!m_panel->replayBar()->confirmButton()->isEnabled());
    auto run = [&](ReplayState until, double max_s) {
      for (double t = 0.0; t < max_s && replay.state() != until; t += 0.02) {
        test::advance(*m_controller, m_clock, 0.02);
        replay.tick();
        if (replay.state() == ReplayState::Fault) return false;
      }
      return replay.state() == until;
    };
    QVERIFY2(run(ReplayState::AwaitingConfirmation, 30.0), qPrintable(replay.stateText()));
    // Approach to start: the robot waits at the first waypoint for the confirmation.
    QVERIFY(m_panel->replayBar()->confirmButton()->isEnabled());
    QVERIFY(test::maxAbsDiff(m_controller->measuredJoints(), retimed.waypoints.front().q) < 2e-3);
    m_panel->replayBar()->confirmButton()->click();
    QCOMPARE(replay.state(), ReplayState::Playing);
    // The replay has control: the mouse and the robot panel are refused while it plays.
    QVERIFY(!m_controller->guidance().commandJoints(m_controller->guidance().homeJoints()));
    QVERIFY(m_controller->messages().back().endsWith(
        "warning: Joint command refused: replay has control"));
    m_controller->handFrame(m_clock.now_s(), Eigen::Vector3d(0.5, 0.0, 0.8), true, 3);
    QVERIFY(m_controller->messages().back().endsWith(
        "warning: Mouse guidance refused: replay has control; mouse observes"));
    m_controller->release();
    const TrajectoryInterpolant path(retimed);
    double worst = 0.0;
    for (double t = 0.0; t < retimed.duration() + 10.0 && replay.state() == ReplayState::Playing;
         t += 0.02) {
      test::advance(*m_controller, m_clock, 0.02);
      replay.tick();
      const Eigen::VectorXd expected =
          path.positionAt(retimed.waypoints.front().t_s + replay.time());
      worst = std::max(worst, test::maxAbsDiff(m_controller->measuredJoints(), expected));
    }
    qInfo("replay: %s; worst distance to the path %.2e rad", qPrintable(replay.stateText()), worst);
    QCOMPARE(replay.state(), ReplayState::Finished);
    QCOMPARE(ghosts, std::size_t(0));  // no ghost left behind at the end of the replay
    disconnect(preview);
    QVERIFY(
        !m_controller->session()->control().controller().has_value());  // given back when finished
    QVERIFY(worst < 0.02);
    // A replay whose link goes (disconnect, another robot) ends with it and gives control back.
    QVERIFY2(m_panel->replayBar()->play(), qPrintable(replay.message()));
    QVERIFY(m_controller->session()->control().controller().has_value());
    m_controller->robot().disconnectRobot();
    QCOMPARE(replay.state(), ReplayState::Idle);
    QVERIFY(!m_controller->session()->control().controller().has_value());
    replay.tick();  // nothing left that points at the old link
    std::string reconnect_error;
    QVERIFY2(m_controller->robot().connectSimulated(reconnect_error), reconnect_error.c_str());
    test::advance(*m_controller, m_clock, 0.5);
    QVERIFY(test::maxAbsDiff(m_controller->measuredJoints(), retimed.waypoints.back().q) < 1e-3);
    // The edited waypoint was visited: the path passes through it.
    QVERIFY(test::maxAbsDiff(path.positionAt(retimed.waypoints[5].t_s), edited.waypoints[5].q) <
            1e-9);

    // Save, reopen, export KRL.
    QTemporaryDir dir;
    const QString file = dir.filePath("taught.json");
    QVERIFY(m_panel->saveAs(file));
    QVERIFY(!document->modified());
    QVERIFY(!document->title().contains('*'));
    QVERIFY(!std::filesystem::exists(journal));  // saved: the journal has done its job
    QVERIFY(document->autosaveJournal().empty());
    QVERIFY(m_panel->openFile(file));
    QCOMPARE(m_panel->documents().size(), std::size_t(2));
    QVERIFY(m_panel->documents()[1]->trajectory() == retimed);
    QVERIFY(!m_panel->openFile(dir.filePath("missing.json")));
    const QString krl_dir = dir.filePath("krl");
    QVERIFY(QDir().mkpath(krl_dir));
    QVERIFY(m_panel->exportKrl(krl_dir));
    const QStringList sources = QDir(krl_dir).entryList({"*.src"});
    const QStringList data = QDir(krl_dir).entryList({"*.dat"});
    QVERIFY2(!sources.isEmpty() && sources.size() == data.size(), qPrintable(sources.join(",")));
    int points = 0;
    QString first_point;
    for (const QString& name : data) {
      QFile dat(QDir(krl_dir).filePath(name));
      QVERIFY(dat.open(QIODevice::ReadOnly));
      for (const QString& line : QString::fromUtf8(dat.readAll()).split('\n'))
        if (line.startsWith("DECL E6AXIS")) {
          if (points++ == 0) first_point = line;
        }
    }
    // Points that move no axis more than 0.01° (the ramps' ends) are dropped, and the log says
    // how many: together they are every waypoint.
    const QRegularExpression exported(R"(\((\d+) points(; (\d+) dropped)?)");
    const QRegularExpressionMatch said = exported.match(m_controller->messages().back());
    QVERIFY2(said.hasMatch(), qPrintable(m_controller->messages().back()));
    QCOMPARE(said.captured(1).toInt(), points);
    QCOMPARE(points + said.captured(3).toInt(), static_cast<int>(retimed.size()));
    QVERIFY(points >= 2);
    // The first point's A1 in degrees, as the controller reads it.
    const QString a1 = QString("A1 %1").arg(retimed.waypoints[0].q[0] / kDeg, 0, 'f', 4);
    QVERIFY2(first_point.contains(a1), qPrintable(first_point + " lacks " + a1));
    const QString csv = dir.filePath("taught.csv");
    QVERIFY(m_panel->exportCsv(csv));
    QVERIFY(m_panel->openFile(csv));
    QCOMPARE(m_panel->documents()[2]->trajectory().size(), retimed.size());

    // Unsaved changes: Cancel keeps the window open, Discard closes.
    m_panel->setCurrent(0);
    QVERIFY(m_panel->simplify(0.02));
    QVERIFY(document->trajectory().size() < retimed.size());
    QVERIFY2(m_controller->messages().back().contains(
                 QString("Simplified: %1 → %2 waypoints; each dropped one lies within 1.15° ")
                     .arg(retimed.size())
                     .arg(document->trajectory().size())),
             qPrintable(m_controller->messages().back()));
    m_panel->undoGroup()->undo();
    QVERIFY(document->trajectory() == retimed);  // Undo brings them back
    m_panel->undoGroup()->redo();
    QVERIFY(document->modified());
    QStringList asked;
    m_panel->setUnsavedPrompt([&](const QString& title) {
      asked << title;
      return TrajectoriesPanel::UnsavedChoice::Cancel;
    });
    QVERIFY(!m_panel->confirmClose());
    QVERIFY(!asked.isEmpty());
    m_panel->setUnsavedPrompt(
        [](const QString&) { return TrajectoriesPanel::UnsavedChoice::Discard; });
    QVERIFY(m_panel->confirmClose());
  }

  void recoversWhatACrashLeft() {
    // What a killed app leaves: a journal without its end record, its last line torn, and a
    // damaged file beside it.
    QTemporaryDir state;
    const std::filesystem::path folder = std::filesystem::path(state.path().toStdString());
    Trajectory taught;
    taught.metadata.name = "before the crash";
    taught.metadata.robot = m_controller->session()->robot().kinematics().robot_name;
    taught.metadata.joint_names = m_controller->session()->robot().kinematics().joint_names;
    taught.metadata.source = "recording";
    taught.metadata.created_utc = "2026-12-17T12:00:00Z";
    for (int i = 0; i < 12; ++i) {
      JointVector q = m_controller->measuredJoints();
      q[0] += 0.01 * i;
      taught.waypoints.push_back({0.05 * i, q, q});
    }
    std::string text = journalHeaderLine(taught);
    for (const Waypoint& w : taught.waypoints) text += journalWaypointLine(w);
    text += "{\"t\":0.6,\"q\":[0.1,";
    const std::filesystem::path crashed = folder / "recording-crashed.jsonl";
    std::ofstream(crashed) << text;
    const std::filesystem::path damaged = folder / "damaged.jsonl";
    std::ofstream(damaged) << "garbage\n";

    TrajectoriesPanel panel(*m_controller);
    panel.setAutosaveFolder(folder);
    std::vector<AutosaveEntry> offered;
    TrajectoriesPanel::RecoveryChoice answer;
    panel.setRecoveryPrompt([&](const std::vector<AutosaveEntry>& found) {
      offered = found;
      return answer;
    });
    // Later: nothing opened, nothing deleted, asked again next time.
    QCOMPARE(panel.recoverAutosaves(), 0);
    QCOMPARE(offered.size(), std::size_t(2));
    QVERIFY(panel.documents().empty());
    QVERIFY(std::filesystem::exists(crashed) && std::filesystem::exists(damaged));
    const std::size_t good = offered[0].file == crashed ? 0 : 1;
    QCOMPARE(offered[good].name, std::string("before the crash"));
    QCOMPARE(offered[good].waypoints, taught.size());
    QVERIFY(!offered[good].finished);
    QVERIFY(offered[1 - good].error.rfind(damaged.string() + ":1:", 0) == 0);

    // The dialog shows both, the damaged one with its reason and unchecked.
    {
      AutosaveRecoveryDialog dialog(offered);
      QCOMPARE(dialog.list()->count(), 2);
      const QString good_row = dialog.list()->item(static_cast<int>(good))->text();
      const QString bad_row = dialog.list()->item(static_cast<int>(1 - good))->text();
      QVERIFY2(
          good_row.contains("before the crash — 12 waypoints") && good_row.contains("interrupted"),
          qPrintable(good_row));
      QVERIFY2(bad_row.contains("damaged.jsonl — cannot be recovered: "), qPrintable(bad_row));
      QCOMPARE(dialog.checked(), std::vector<std::size_t>{good});
      dialog.choose(TrajectoriesPanel::RecoveryChoice::Action::Recover);
      QCOMPARE(dialog.result(), int(QDialog::Accepted));
      QCOMPARE(dialog.choice().chosen, std::vector<std::size_t>{good});
    }

    // Recover both: the good one opens as an unsaved trajectory holding the waypoints before
    // the torn line, the damaged one is refused with its reason.
    answer = {TrajectoriesPanel::RecoveryChoice::Action::Recover, {0, 1}};
    QCOMPARE(panel.recoverAutosaves(), 1);
    QCOMPARE(panel.documents().size(), std::size_t(1));
    TrajectoryDocument* recovered = panel.documents().front();
    QVERIFY(recovered->trajectory() == taught);
    QVERIFY(recovered->modified());
    QCOMPARE(m_controller->messages()
                 .filter("Cannot recover: " + QString::fromStdString(damaged.string()) + ":1:")
                 .size(),
             1);
    // Until it is saved, the journal stays: a second crash would offer it again.
    QCOMPARE(recovered->autosaveJournal(), crashed);
    QCOMPARE(findRecoverableJournals(folder, true).size(), std::size_t(2));
    QVERIFY(panel.saveAs(QString::fromStdString((folder / "recovered.json").string())));
    QVERIFY(!std::filesystem::exists(crashed));
    QVERIFY(loadTrajectory(folder / "recovered.json") == taught);

    // Delete: the damaged one is gone, and an empty folder asks nothing.
    answer = {TrajectoriesPanel::RecoveryChoice::Action::Discard, {0}};
    QCOMPARE(panel.recoverAutosaves(), 0);
    QVERIFY(!std::filesystem::exists(damaged));
    offered.clear();
    QCOMPARE(panel.recoverAutosaves(), 0);
    QVERIFY(offered.empty());
  }

  void previewsASelection() {
    m_panel->setCurrent(0);
    std::vector<Eigen::VectorXd> joints;
    int previews = 0;
    const auto connection = connect(m_panel.get(), &TrajectoriesPanel::previewChanged,
                                    [&](const std::vector<Eigen::VectorXd>& shown) {
                                      joints = shown;
                                      ++previews;
                                    });
    m_panel->table()->selectRow(1);
    QVERIFY(previews > 0);
    QCOMPARE(joints.size(), std::size_t(1));
    QVERIFY(joints[0] == m_panel->current()->trajectory().waypoints[1].q);
    m_panel->table()->selectAll();
    QCOMPARE(joints.size(), m_panel->current()->trajectory().size());
    QVERIFY(joints.back() == m_panel->current()->trajectory().waypoints.back().q);
    disconnect(connection);
  }

  void decimatesTheJointPlot() {
    // A 100,000-waypoint trajectory: the table is a model (nothing per row is built) and the plot
    // an envelope of at most 2 × 1000 points that keeps every extreme.
    Trajectory big;
    big.metadata.name = "big";
    big.metadata.joint_names = m_controller->session()->robot().kinematics().joint_names;
    big.interpolation = Interpolation::Pchip;
    constexpr int kWaypoints = 100000;
    double low = 1e9, high = -1e9;
    for (int i = 0; i < kWaypoints; ++i) {
      Waypoint w;
      w.t_s = 0.004 * i;
      w.q = m_controller->guidance().homeJoints();
      w.q[0] = 0.5 * std::sin(0.0021 * i) + (i == 77777 ? 0.3 : 0.0);  // one spike
      low = std::min(low, w.q[0]);
      high = std::max(high, w.q[0]);
      big.waypoints.push_back(w);
    }
    QTemporaryDir dir;
    const QString file = dir.filePath("big.json");
    saveTrajectory(big, file.toStdString());
    // Opened in the background: the event loop keeps turning; its longest gap is reported (a
    // measurement, not a timed assertion).
    QSignalSpy opened(m_panel.get(), &TrajectoriesPanel::opened);
    QElapsedTimer timer, gap;
    qint64 longest_gap_ms = 0;
    QTimer beat;
    beat.setInterval(2);
    connect(&beat, &QTimer::timeout,
            [&] { longest_gap_ms = std::max(longest_gap_ms, gap.restart()); });
    timer.start();
    gap.start();
    beat.start();
    m_panel->openFileInBackground(file);
    QVERIFY(opened.wait(60000));
    QTest::qWait(20);
    beat.stop();
    QCOMPARE(opened.front().at(1).toBool(), true);
    QCOMPARE(m_panel->model()->rowCount(), kWaypoints);
    const QList<QPointF> plotted = m_panel->plot()->commanded();
    qInfo(
        "100,000 waypoints: opened, tabled and plotted in %lld ms, longest GUI stall %lld ms "
        "(%lld points plotted)",
        static_cast<long long>(timer.elapsed()), static_cast<long long>(longest_gap_ms),
        static_cast<long long>(plotted.size()));
    QVERIFY(plotted.size() <= 2 * JointPlot::kBuckets);
    double plotted_low = 1e9, plotted_high = -1e9;
    for (int i = 0; i < plotted.size(); ++i) {
      if (i > 0) QVERIFY(plotted[i].x() >= plotted[i - 1].x());
      plotted_low = std::min(plotted_low, plotted[i].y());
      plotted_high = std::max(plotted_high, plotted[i].y());
    }
    QCOMPARE(plotted_low, low / kDeg);
    QCOMPARE(plotted_high, high / kDeg);  // the spike survives
  }

  void showsTheRecordingInProgress() {
    // A panel of its own, so the shared one's list stays as the tests above left it.
    TrajectoriesPanel panel(*m_controller);
    panel.setAutosaveFolder(std::filesystem::path(m_state.path().toStdString()) / "status");
    auto* dot = panel.findChild<QLabel*>("record_dot");
    QVERIFY(dot);
    QVERIFY(dot->isHidden());
    QVERIFY(panel.recordingStatus().isEmpty());
    QVERIFY(panel.startRecording());
    QVERIFY(!dot->isHidden());
    QVERIFY2(panel.recordingStatus().startsWith("Recording 0:00 · "),
             qPrintable(panel.recordingStatus()));
    // The timer moves the elapsed time and the waypoints on.
    test::advance(*m_controller, m_clock, 0.5);
    QVERIFY(
        test::waitFor([&] { return panel.recordingStatus().startsWith("Recording 0:01"); }, 3000));
    qInfo("while recording: %s", qPrintable(panel.recordingStatus()));
    // The count is the recorder's own: 50 waypoints a second of the session's clock.
    const QRegularExpression count(R"(· (\d+) waypoints$)");
    const QRegularExpressionMatch shown = count.match(panel.recordingStatus());
    QVERIFY2(shown.hasMatch(), qPrintable(panel.recordingStatus()));
    QCOMPARE(static_cast<std::size_t>(shown.captured(1).toInt()),
             m_controller->session()->link().recordedWaypoints());
    QVERIFY(m_controller->session()->link().recordedWaypoints() >= 25);
    panel.stopRecording();
    QVERIFY(dot->isHidden());
    QVERIFY(panel.recordingStatus().isEmpty());
    for (TrajectoryDocument* document : panel.documents()) document->discardAutosave();
  }

 private:
  ManualSessionClock m_clock;
  std::unique_ptr<SessionController> m_controller;
  std::unique_ptr<TrajectoriesPanel> m_panel;
  QTemporaryDir m_state;  ///< the autosave folder's parent
};

QTEST_MAIN(TrajectoryPanelTest)
#include "trajectory_panel_test.moc"
