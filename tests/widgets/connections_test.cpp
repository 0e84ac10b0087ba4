// The Connections panel against real peers, as an operator sets them up: rsi-sim (the KUKA
// controller simulator) connects to the RSI server the panel starts, the latency meter runs
// against the 4 ms cycle, and killing rsi-sim loses the link, stops the motion and says so;
// headset-sim pairs through the panel's token file and pairing link (shown as a QR code), guides
// the robot, and killing it stops the motion and says so.
#include <QComboBox>
#include <QLineEdit>
#include <QProcess>
#include <QPushButton>
#include <QSpinBox>
#include <QTcpServer>
#include <QTemporaryDir>
#include <QTest>
#include <QUdpSocket>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>

#include "core/headset/pairing_qr.hpp"
#include "widget_test_support.hpp"
#include "widgets/headset_server_adapter.hpp"
#include "widgets/panels/connections_panel.hpp"
#include "widgets/panels/latency_meter.hpp"
#include "widgets/panels/qr_code_view.hpp"
#include "widgets/panels/text_panels.hpp"
#include "widgets/resource_paths.hpp"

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

}  // namespace

class ConnectionsTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() {
    test::isolateSettings();
    m_controller = std::make_unique<SessionController>();  // real time, as the app runs
    std::string error;
    QVERIFY2(m_controller->loadModel(bundledKr5Urdf(), {}, error), error.c_str());
    m_headset = std::make_unique<HeadsetServerAdapter>(*m_controller);
    m_headset->setTokenFile((m_dir.path() + "/headset-token").toStdString());
    m_panel = std::make_unique<ConnectionsPanel>(*m_controller, *m_headset);
    m_log = std::make_unique<LogPanel>(*m_controller);
    m_panel->show();
  }

  void cleanupTestCase() {
    m_panel.reset();
    m_log.reset();
    m_headset.reset();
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
    QVERIFY(m_controller->commandJoints(target));
    QVERIFY(test::waitFor([&] { return m_controller->robot().status().moving; }));
    QVERIFY(m_panel->linkText().contains("moving"));
    controller.kill();
    controller.waitForFinished();
    QVERIFY(test::waitFor([&] { return m_controller->robot().status().state == LinkState::Lost; }));
    QVERIFY(test::waitFor([&] { return m_log->text().contains("Smooth stop"); }));
    QVERIFY2(m_log->text().contains("Robot link: connection lost"), qPrintable(m_log->text()));
    QVERIFY(m_panel->linkText().contains("connection lost"));
    QVERIFY(m_controller->session()->motionState() != MotionState::Moving);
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
    const int link3 = session.kinematics().frameIndex("link_3");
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
                   return m_controller->session()->motionState() == MotionState::Moving &&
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

 private:
  QTemporaryDir m_dir;
  std::unique_ptr<SessionController> m_controller;
  std::unique_ptr<HeadsetServerAdapter> m_headset;
  std::unique_ptr<ConnectionsPanel> m_panel;
  std::unique_ptr<LogPanel> m_log;
};

QTEST_MAIN(ConnectionsTest)
#include "connections_test.moc"
