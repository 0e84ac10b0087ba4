// The Connections panel against real peers, as an operator sets them up: rsi-sim (the KUKA
// controller simulator) connects to the RSI server the panel starts, the latency meter runs
// against the 4 ms cycle, and killing rsi-sim loses the link, stops the motion and says so;
// headset-sim pairs through the panel's token file and pairing link (shown as a QR code), guides
// the robot, and killing it stops the motion and says so. The controller side: Controller
// Files writes the KUKA package (its ETHERNET file parsed back), and Test Connection runs the
// RSI doctor off the GUI thread against RsiControllerSim or silence.
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFile>
#include <QFileInfo>
#include <QLineEdit>
#include <QProcess>
#include <QProgressBar>
#include <QPushButton>
#include <QRegularExpression>
#include <QSpinBox>
#include <QTcpServer>
#include <QTemporaryDir>
#include <QTest>
#include <QUdpSocket>
#include <QXmlStreamReader>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <thread>

#include "bridge/headset_server_adapter.hpp"
#include "bridge/resource_paths.hpp"
#include "core/headset/pairing_qr.hpp"
#include "core/link/rsi_controller_sim.hpp"
#include "core/link/udp_socket.hpp"
#include "tests/bridge/bridge_test_support.hpp"
#include "tests/support/error_text.hpp"
#include "widgets/panels/connections_panel.hpp"
#include "widgets/panels/controller_files_dialog.hpp"
#include "widgets/panels/latency_meter.hpp"
#include "widgets/panels/qr_code_view.hpp"
#include "widgets/panels/rsi_doctor_box.hpp"
#include "widgets/panels/text_panels.hpp"

using namespace hg;

namespace {

quint16 freeTcpPort() {
  QTcpServer probe;
  return probe.listen(QHostAddress::LocalHost, 0) ? probe.serverPort() : 0;
}

quint16 freeUdpPort() {
  QUdpSocket probe;
  return probe.bind(QHostAddress::LocalHost, 0) ? probe.localPort() : 0;
}

/// Waits until a socket is bound to UDP `port` (read from /proc/net/udp, so the check never
/// races the doctor's own bind), processing events; false after `timeout_ms`.
bool waitForUdpPort(quint16 port, int timeout_ms = 10000) {
  const QString suffix = QString(":%1").arg(port, 4, 16, QChar('0')).toUpper();
  return test::waitFor(
      [&] {
        QFile table("/proc/net/udp");
        if (!table.open(QIODevice::ReadOnly)) return false;
        for (const QByteArray& line : table.readAll().split('\n')) {
          const QList<QByteArray> fields = line.simplified().split(' ');
          if (fields.size() > 1 && QString(fields[1]).endsWith(suffix)) return true;
        }
        return false;
      },
      timeout_ms);
}

/// The text of every element named `name` in the XML file.
QStringList xmlTexts(const QString& file, const QString& name) {
  QFile in(file);
  if (!in.open(QIODevice::ReadOnly)) return {"cannot read " + file};
  QXmlStreamReader xml(&in);
  QStringList texts;
  while (!xml.atEnd()) {
    xml.readNext();
    if (xml.isStartElement() && xml.name() == name) texts << xml.readElementText();
  }
  if (xml.hasError()) return {"XML error: " + xml.errorString()};
  return texts;
}

}  // namespace

class ConnectionsTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() {
    test::isolateSettings();
    m_controller = std::make_unique<SessionController>();  // real time, as the app runs
    std::string error;
    QVERIFY2(m_controller->loadModel(bundledKr5Urdf(), {}, error), error.c_str());
    m_headset = &m_controller->headset();
    m_headset->setTokenFile((m_dir.path() + "/headset-token").toStdString());
    m_panel = std::make_unique<ConnectionsPanel>(*m_controller, *m_headset);
    m_log = std::make_unique<LogPanel>(*m_controller);
    m_panel->show();
  }

  void cleanupTestCase() {
    m_panel.reset();
    m_log.reset();
    m_headset = nullptr;
    m_controller.reset();
  }

  void rsiSimConnectsAndItsLossStopsTheMotion() {
    const quint16 port = freeUdpPort();
    QVERIFY(port != 0);
    m_panel->rsiHostEdit()->setText("127.0.0.1");
    m_panel->rsiPortBox()->setValue(port);
    m_panel->rsiCycleBox()->setCurrentIndex(0);  // 4 ms
    m_panel->serveRsiButton()->click();
    QVERIFY2(m_controller->robot().connected(), qPrintable(m_log->text()));
    QCOMPARE(m_controller->robot().specText(), QString("rsi:127.0.0.1:%1").arg(port));
    QProcess controller;
    controller.start(HG_CLI_PATH, {"rsi-sim", "--connect", QString("127.0.0.1:%1").arg(port),
                                   "--duration", "0"});
    QVERIFY(controller.waitForStarted());
    QVERIFY2(
        test::waitFor([&] { return m_controller->robot().status().state == LinkState::Connected; },
                      15000),
        qPrintable(m_log->text()));
    QVERIFY(m_panel->linkText().contains("connected"));
    // The meter runs against the 4 ms cycle once answers flow.
    QVERIFY(m_panel->latencyMeter()->isVisible());
    QVERIFY(test::waitFor([&] { return m_controller->robot().statistics().cycles > 300; }));
    QVERIFY(
        test::waitFor([&] { return m_panel->latencyMeter()->summary().contains("of 4000 µs"); }));
    const LinkStatistics s = m_controller->robot().statistics();
    QVERIFY(s.latency_p50_us > 0 && s.latency_p50_us < 4000);
    qInfo("RSI on loopback: %llu cycles, answer latency p50 %.0f µs, p99 %.0f µs, %llu late",
          static_cast<unsigned long long>(s.cycles), s.latency_p50_us, s.latency_p99_us,
          static_cast<unsigned long long>(s.late_answers));

    // A long joint move; killing the controller mid-move loses the link and stops the motion.
    JointVector target = m_controller->measuredJoints();
    target[0] += 0.8;
    QVERIFY(m_controller->guidance().commandJoints(target));
    QVERIFY(test::waitFor([&] { return m_controller->robot().status().moving; }));
    QVERIFY(m_panel->linkText().contains("moving"));
    controller.kill();
    controller.waitForFinished();
    QVERIFY(test::waitFor([&] { return m_controller->robot().status().state == LinkState::Lost; }));
    QVERIFY(test::waitFor([&] { return m_log->text().contains("Smooth stop"); }));
    QVERIFY2(m_log->text().contains("Robot link: connection lost"), qPrintable(m_log->text()));
    QVERIFY(m_panel->linkText().contains("connection lost"));
    QVERIFY(m_controller->session()->link().motionState() != MotionState::Moving);
    QVERIFY2(test::maxAbsDiff(m_controller->measuredJoints(), target) > 0.1,
             "the robot went on to the target after its link was lost");
    m_controller->robot().disconnectRobot();
    QVERIFY(!m_panel->latencyMeter()->isVisibleTo(m_panel.get()));
  }

  void headsetSimPairsGuidesAndItsLossStopsTheMotion() {
    std::string error;
    QVERIFY2(m_controller->robot().connectSimulated(error), error.c_str());
    QVERIFY(test::waitSettled(*m_controller));
    const quint16 port = freeTcpPort();
    m_panel->headsetPortBox()->setValue(port);
    m_panel->serveButton()->click();
    QVERIFY2(m_headset->listening(), qPrintable(m_log->text()));
    // The pairing link is the page with the token in its fragment; the QR code holds it.
    const QString pairing = m_panel->pairingUrlText();
    QCOMPARE(pairing, QString("http://127.0.0.1:%1/#token=%2").arg(port).arg(m_headset->token()));
    QVERIFY(m_panel->pairingCode()->isVisible());
    const headset::QrBitmap expected = headset::encodeQr(pairing.toStdString());
    QCOMPARE(m_panel->pairingCode()->bitmap().size, expected.size);
    QVERIFY(m_panel->pairingCode()->bitmap().modules == expected.modules);
    QCOMPARE(m_panel->pairingCode()->image().width(), expected.size + 8);

    // A 20 s hold on link 3 drifting sideways, in the base frame (headset-sim converts).
    const Session& session = *m_controller->session();
    const int link3 = session.robot().kinematics().frameIndex("link_3");
    Eigen::Vector3d hand = Eigen::Vector3d::Zero();
    for (const ConvexZone& z : session.guidance().zones().zones())
      if (z.frame == link3) hand = m_controller->measuredPoses()[link3] * z.centroid;
    const QString track = m_dir.path() + "/hold.jsonl";
    {
      std::ofstream out(track.toStdString());
      for (int i = 0; i < 1200; ++i)
        out << nlohmann::json({{"t", i / 60.0},
                               {"hand", {hand.x(), hand.y() + 0.002 * i, hand.z()}},
                               {"hold", true}})
                   .dump()
            << "\n";
    }
    QProcess headset;
    headset.start(HG_CLI_PATH, {"headset-sim", "--connect", QString("ws://127.0.0.1:%1").arg(port),
                                "--token-file", m_dir.path() + "/headset-token", "--track", track});
    QVERIFY(headset.waitForStarted());
    QVERIFY2(test::waitFor(
                 [&] {
                   return m_controller->session()->link().motionState() == MotionState::Moving &&
                          m_panel->controllerText().startsWith("headset");
                 },
                 15000),
             qPrintable(m_log->text() + headset.readAllStandardError()));
    const JointVector moving = m_controller->measuredJoints();
    headset.kill();
    headset.waitForFinished();
    QVERIFY(test::waitFor([&] { return m_headset->connections().empty(); }));
    QVERIFY(test::waitFor([&] { return m_log->text().contains("connection_lost"); }));
    QVERIFY(test::waitSettled(*m_controller));
    QCOMPARE(m_panel->controllerText(), QString("none"));
    qInfo("A1 moved %.4f rad after the headset was killed (smooth stop)",
          std::abs(m_controller->measuredJoints()[0] - moving[0]));
    m_panel->serveButton()->click();
    QVERIFY(!m_headset->listening());
    QVERIFY(!m_panel->pairingCode()->isVisible());
  }

  void controllerFilesWriteThePackage() {
    const quint16 port = freeUdpPort();
    m_panel->rsiHostEdit()->setText("127.0.0.1");
    m_panel->rsiPortBox()->setValue(port);
    m_panel->rsiCycleBox()->setCurrentIndex(1);  // 12 ms
    QVERIFY(m_panel->controllerFilesButton()->isEnabled());
    m_panel->controllerFilesButton()->click();
    ControllerFilesDialog* dialog = m_panel->controllerFilesDialog();
    QVERIFY(dialog && dialog->isVisible());
    // The RSI fields' values, the robot's joints in degrees.
    QCOMPARE(dialog->addressBox()->currentText(), QString("127.0.0.1"));
    QCOMPARE(dialog->portBox()->value(), int(port));
    QCOMPARE(dialog->cycleBox()->currentData().toInt(), 12);
    const JointVector q = m_controller->measuredJoints();
    for (int i = 0; i < 6; ++i)
      QVERIFY(std::abs(dialog->startBox(i)->value() - q[i] * 180.0 / std::numbers::pi) <=
              0.005 + 1e-9);
    // Every local address is offered.
    for (const LocalAddress& a : localIpv4Addresses())
      QVERIFY(dialog->addressBox()->findText(QString::fromStdString(a.address)) >= 0);

    dialog->versionBox()->setCurrentIndex(dialog->versionBox()->findData(3));
    const double start[6] = {10, -80, 95, 5, 60, 15};
    for (int i = 0; i < 6; ++i) dialog->startBox(i)->setValue(start[i]);
    const QString folder = m_dir.path() + "/kuka/rsi3";
    dialog->folderEdit()->setText(folder);
    dialog->writeButton()->click();
    QCOMPARE(dialog->problemText(), QString());
    QStringList names;
    for (const QString& file : dialog->writtenFiles()) {
      QVERIFY2(QFileInfo(file).size() > 0, qPrintable(file));
      names << QFileInfo(file).fileName();
    }
    QCOMPARE(names, QStringList({"handguide_rsi_ethernet.xml", "handguide_rsi.rsi",
                                 "handguide_rsi.rsi.xml", "handguide_rsi.rsi.diagram",
                                 "handguide_rsi.src", "handguide_rsi.dat", "INSTALL.txt"}));
    QCOMPARE(QFileInfo(dialog->writtenFiles().front()).absolutePath(), folder);
    QVERIFY(dialog->openFolderButton()->isEnabled());
    // The ETHERNET configuration sends to the address and port given.
    const QString ethernet = folder + "/handguide_rsi_ethernet.xml";
    QCOMPARE(xmlTexts(ethernet, "IP_NUMBER"), QStringList({"127.0.0.1"}));
    QCOMPARE(xmlTexts(ethernet, "PORT"), QStringList({QString::number(port)}));
    // The KRL program starts from the pose entered.
    QFile dat(folder + "/handguide_rsi.dat");
    QVERIFY(dat.open(QIODevice::ReadOnly));
    QVERIFY(
        dat.readAll().contains("DECL E6AXIS XHG_START={A1 10.0000,A2 -80.0000,A3 95.0000,"
                               "A4 5.0000,A5 60.0000,A6 15.0000,E1 0.0000"));
    m_ethernet_file = ethernet;
    dialog->close();
  }

  void controllerFilesShowCoreProblemsAndKeepTheEntries() {
    // With the RSI field on 0.0.0.0 (every interface) the address offered is this PC's first one
    // off the loopback.
    m_panel->rsiHostEdit()->setText("0.0.0.0");
    m_panel->controllerFilesButton()->click();
    ControllerFilesDialog* dialog = m_panel->controllerFilesDialog();
    QVERIFY(dialog);
    QString lan;
    for (const LocalAddress& a : localIpv4Addresses())
      if (lan.isEmpty() && !QString::fromStdString(a.address).startsWith("127."))
        lan = QString::fromStdString(a.address);
    if (lan.isEmpty()) lan = QString::fromStdString(localIpv4Addresses().at(0).address);
    QCOMPARE(dialog->addressBox()->currentText(), lan);
    const QString folder = m_dir.path() + "/kuka/bad";
    dialog->addressBox()->setEditText("192.168.1.300");
    dialog->portBox()->setValue(50000);
    dialog->folderEdit()->setText(folder);
    QVERIFY(!dialog->writeFiles());
    QCOMPARE(dialog->problemText(),
             QString("pc_address = '192.168.1.300' must be an IPv4 address (the PC's RSI "
                     "address)"));
    QVERIFY(!QFileInfo::exists(folder));
    QVERIFY(dialog->writtenFiles().isEmpty());
    QVERIFY(!dialog->openFolderButton()->isEnabled());
    QCOMPARE(dialog->addressBox()->currentText(), QString("192.168.1.300"));
    QCOMPARE(dialog->portBox()->value(), 50000);
    QCOMPARE(dialog->folderEdit()->text(), folder);
    // A folder that cannot be made (below a file): the core's words, naming it.
    dialog->addressBox()->setEditText("192.168.1.30");
    const QString blocked = m_dir.path() + "/headset-token/kuka";
    dialog->folderEdit()->setText(blocked);
    QVERIFY(!dialog->writeFiles());
    QVERIFY2(dialog->problemText().startsWith(blocked + ": folder: cannot create the folder: "),
             qPrintable(dialog->problemText()));
    QCOMPARE(dialog->addressBox()->currentText(), QString("192.168.1.30"));
    dialog->close();
  }

  void testConnectionSaysAllGoodWithTheCycleTime() {
    const quint16 port = freeUdpPort();
    m_panel->rsiHostEdit()->setText("127.0.0.1");
    m_panel->rsiPortBox()->setValue(port);
    RsiDoctorBox* doctor = m_panel->doctorBox();
    QCOMPARE(doctor->secondsBox()->value(), 5.0);  // as the CLI's --seconds
    // A KR C2's 12 ms cycle (#IPO): on this shared, loaded machine a 4 ms one sees answers
    // delayed by the scheduler now and then, which the doctor rightly calls "too busy". The
    // controller sends for 3 s of the 4: the 2 % of late answers tolerated are 5 packets.
    doctor->secondsBox()->setValue(4.0);
    doctor->configEdit()->clear();
    doctor->testButton()->click();
    QVERIFY2(doctor->running(), qPrintable(doctor->resultLines().join('\n')));
    // The window stays live: Cancel and the progress bar show, Serve KUKA RSI waits.
    QCOMPARE(doctor->testButton()->text(), QString("Cancel"));
    QVERIFY(doctor->progressBar()->isVisible());
    QVERIFY(!m_panel->serveRsiButton()->isEnabled());
    QVERIFY(waitForUdpPort(port));
    RsiControllerSimSettings sim;
    sim.port = port;
    sim.cycle_s = 0.012;
    sim.duration_s = 3.0;
    Result<RsiControllerSimResult> played = RsiControllerSimResult{};
    std::thread controller([&] { played = runRsiControllerSim(sim); });
    const bool done = test::waitFor([&] { return !doctor->running(); }, 20000);
    controller.join();
    QVERIFY(done);
    QVERIFY2(played, (played ? std::string() : played.error().text()).c_str());
    const QStringList lines = doctor->resultLines();
    qInfo("Test Connection against RsiControllerSim: %s", qPrintable(lines.join(" | ")));
    QCOMPARE(lines.value(0), QString("all good: the controller sends every 12 ms and takes the "
                                     "answers; its axes lie within the model's limits"));
    // The cycle time as measured, against the simulator's 12 ms.
    const QStringList cycle = lines.filter(QRegularExpression("^cycle: "));
    QCOMPARE(cycle.size(), 1);
    const double mean_ms = cycle[0].section(' ', 1, 1).toDouble();
    QVERIFY2(std::abs(mean_ms - 12.0) < 1.0, qPrintable(cycle[0]));
    // One sender, the simulator.
    QCOMPARE(lines.filter(QRegularExpression("^from 127\\.0\\.0\\.1:\\d+: \\d+ packets$")).size(),
             1);
    QCOMPARE(doctor->testButton()->text(), QString("Test Connection"));
    QVERIFY(!doctor->progressBar()->isVisible());
    QVERIFY(m_panel->serveRsiButton()->isEnabled());
  }

  void testConnectionSaysNothingArrives() {
    QVERIFY(!m_ethernet_file.isEmpty());  // controllerFilesWriteThePackage wrote it
    const quint16 port = static_cast<quint16>(xmlTexts(m_ethernet_file, "PORT").value(0).toInt());
    m_panel->rsiHostEdit()->setText("127.0.0.1");
    m_panel->rsiPortBox()->setValue(port);
    RsiDoctorBox* doctor = m_panel->doctorBox();
    doctor->secondsBox()->setValue(0.5);
    doctor->configEdit()->setText(m_ethernet_file);
    QVERIFY(doctor->start());
    QVERIFY(test::waitFor([&] { return !doctor->running(); }, 10000));
    QCOMPARE(doctor->resultLines().value(0),
             QString("nothing arrived on 127.0.0.1:%1 within 0.5 s; this PC has the configured "
                     "IP_NUMBER 127.0.0.1, so a firewall or the wrong network card is the next "
                     "suspect")
                 .arg(port));
    // A file that is not an ETHERNET configuration: its loader's message, nothing runs.
    doctor->configEdit()->setText(m_dir.path() + "/headset-token");
    QVERIFY(!doctor->start());
    QVERIFY2(doctor->resultLines().value(0).startsWith(m_dir.path() + "/headset-token"),
             qPrintable(doctor->resultLines().join('\n')));
    doctor->configEdit()->clear();
  }

  void testConnectionSaysWhyItCannotListen() {
    UdpSocket taken;  // another program holds the RSI port
    QCOMPARE(test::errorText(taken.bind("127.0.0.1", 0)), std::string());
    const int port = taken.localPort();
    m_panel->rsiHostEdit()->setText("127.0.0.1");
    m_panel->rsiPortBox()->setValue(port);
    RsiDoctorBox* doctor = m_panel->doctorBox();
    doctor->secondsBox()->setValue(0.5);
    QVERIFY(doctor->start());
    QVERIFY(test::waitFor([&] { return !doctor->running(); }, 10000));
    QCOMPARE(doctor->resultLines(),
             QStringList{QString("Cannot listen on 127.0.0.1:%1: cannot bind UDP 127.0.0.1:%1: %2")
                             .arg(port)
                             .arg(QString::fromUtf8(std::strerror(EADDRINUSE)))});
  }

  void testConnectionCancelsAndRefusesWhileServing() {
    RsiDoctorBox* doctor = m_panel->doctorBox();
    const quint16 port = freeUdpPort();
    m_panel->rsiHostEdit()->setText("127.0.0.1");
    m_panel->rsiPortBox()->setValue(port);
    doctor->secondsBox()->setValue(600);
    doctor->testButton()->click();
    QVERIFY(doctor->running());
    doctor->testButton()->click();  // Cancel
    QVERIFY(test::waitFor([&] { return !doctor->running(); }, 3000));
    QVERIFY2(doctor->resultLines().value(0).startsWith("Test cancelled after "),
             qPrintable(doctor->resultLines().join('\n')));

    m_panel->serveRsiButton()->click();
    QVERIFY2(m_controller->robot().connected(), qPrintable(m_log->text()));
    QVERIFY(!doctor->start());
    QCOMPARE(doctor->resultLines(),
             QStringList({QString("The RSI server serves on port %1 now: disconnect it first, the "
                                  "test would have to listen on the same port.")
                              .arg(port)}));
    m_controller->robot().disconnectRobot();
  }

 private:
  QTemporaryDir m_dir;
  QString m_ethernet_file;  ///< the ETHERNET configuration Controller Files wrote
  std::unique_ptr<SessionController> m_controller;
  HeadsetServerAdapter* m_headset = nullptr;  // the controller's
  std::unique_ptr<ConnectionsPanel> m_panel;
  std::unique_ptr<LogPanel> m_log;
};

QTEST_MAIN(ConnectionsTest)
#include "connections_test.moc"
