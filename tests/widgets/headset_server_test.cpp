// The headset server started from the Connections panel, on the stepped simulated robot and a
// manual session clock: a QWebSocket client in this process speaks protocol v1
// (core/headset/PROTOCOL.md), pairs, shows up in the panel as the controller, moves the robot
// with a held hand, and closing it stops the robot smoothly.
#include <QClipboard>
#include <QFileInfo>
#include <QGuiApplication>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLineEdit>
#include <QPushButton>
#include <QSpinBox>
#include <QTcpServer>
#include <QTemporaryDir>
#include <QTest>
#include <QTreeWidget>
#include <QWebSocket>
#include <memory>

#include "bridge/headset_server_adapter.hpp"
#include "bridge/resource_paths.hpp"
#include "core/headset/headset_messages.hpp"
#include "server/headset_server.hpp"
#include "tests/bridge/bridge_test_support.hpp"
#include "widgets/panels/connections_panel.hpp"
#include "widgets/panels/text_panels.hpp"

using namespace hg;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

quint16 freePort() {
  QTcpServer probe;
  if (!probe.listen(QHostAddress::LocalHost, 0)) return 0;
  return probe.serverPort();
}

QJsonArray array(const Eigen::Vector3d& p) { return QJsonArray{p.x(), p.y(), p.z()}; }

QString json(const QJsonObject& object) {
  return QString::fromUtf8(QJsonDocument(object).toJson(QJsonDocument::Compact));
}

}  // namespace

class HeadsetServerTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() {
    test::isolateSettings();
    m_controller = test::steppedKr5(m_clock);
    QVERIFY(m_controller);
    QCOMPARE(m_controller->robot().status().state, LinkState::Connected);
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

  void showsTheDefaultsAndAToken() {
    QCOMPARE(m_panel->headsetAddressEdit()->text(), QString("127.0.0.1"));
    QCOMPARE(m_panel->headsetPortBox()->value(), 8765);
    const QString token = m_panel->tokenEdit()->text();
    QCOMPARE(token.size(), 64);
    QCOMPARE(m_headset->token(), token);
    QVERIFY(QFileInfo::exists(m_dir.path() + "/headset-token"));
    m_panel->copyTokenButton()->click();
    QCOMPARE(QGuiApplication::clipboard()->text(), token);
    m_panel->newTokenButton()->click();
    QVERIFY(m_panel->tokenEdit()->text() != token);
    QCOMPARE(m_panel->tokenEdit()->text().size(), 64);
    QCOMPARE(m_headset->token(), m_panel->tokenEdit()->text());
    QCOMPARE(m_panel->headsetUrlText(), QString("not serving"));
  }

  void pairsGuidesAndStopsWhenTheHeadsetLeaves() {
    const quint16 port = freePort();
    QVERIFY(port != 0);
    m_panel->headsetPortBox()->setValue(port);
    m_panel->serveButton()->click();
    QVERIFY2(m_headset->listening(), qPrintable(m_log->text()));
    const QString url = QString("ws://127.0.0.1:%1").arg(port);
    QCOMPARE(m_panel->headsetUrlText(), url);
    QVERIFY(!m_panel->headsetPortBox()->isEnabled());
    QVERIFY(!m_panel->newTokenButton()->isEnabled());
    QVERIFY(m_panel->fingerprintText().contains("no TLS"));
    QVERIFY(m_log->text().contains("Headset server listening on " + url));

    // Pair with the token the panel shows.
    QWebSocket client;
    std::vector<QJsonObject> received;
    connect(&client, &QWebSocket::textMessageReceived, this, [&](const QString& text) {
      received.push_back(QJsonDocument::fromJson(text.toUtf8()).object());
    });
    client.open(QUrl(url));
    QVERIFY(test::waitFor([&] { return client.state() == QAbstractSocket::ConnectedState; }));
    client.sendTextMessage(json({{"type", "hello"},
                                 {"protocol", headset::kProtocolVersion},
                                 {"token", m_panel->tokenEdit()->text()},
                                 {"device", "Test Headset"},
                                 {"role", "control"}}));
    QVERIFY(test::waitFor([&] { return !received.empty(); }));
    QCOMPARE(received.front()["type"].toString(), QString("welcome"));
    QCOMPARE(received.front()["role"].toString(), QString("control"));
    QVERIFY(test::waitFor([&] {
      m_controller->poll();
      return m_panel->deviceList()->topLevelItemCount() == 1 &&
             m_panel->deviceList()->topLevelItem(0)->text(2) == "controls";
    }));
    QTreeWidgetItem* row = m_panel->deviceList()->topLevelItem(0);
    QCOMPARE(row->text(0), QString("127.0.0.1"));
    QCOMPARE(row->text(1), QString("Test Headset"));
    QVERIFY2(m_panel->controllerText().contains("Test Headset"),
             qPrintable(m_panel->controllerText()));
    QCOMPARE(m_controller->session()->control().controller()->kind, InputKind::Headset);

    // A held right hand on link 3 moves sideways (world +y, the headset's −z): A1 turns.
    const Session& session = *m_controller->session();
    const int link3 = session.robot().kinematics().frameIndex("link_3");
    const ConvexZone* zone = nullptr;
    for (const ConvexZone& z : session.guidance().zones().zones())
      if (z.frame == link3) zone = &z;
    QVERIFY(zone);
    const JointVector q0 = m_controller->measuredJoints();
    const Eigen::Vector3d start_world = session.placement().T_world_base() *
                                        (m_controller->measuredPoses()[link3] * zone->centroid);
    const std::uint64_t before = m_headset->server()->hub().counters().messages;
    auto send_hand = [&](int k, bool hold) {
      const Eigen::Vector3d p = start_world + Eigen::Vector3d(0.0, 0.01 * k, 0.0);
      client.sendTextMessage(json({{"type", "hand"},
                                   {"t", 0.02 * k},
                                   {"hand", "right"},
                                   {"tracked", true},
                                   {"hold", hold},
                                   {"p", array(headset::worldToHeadset(p))}}));
    };
    constexpr int kFrames = 25;
    for (int k = 0; k <= kFrames; ++k) {
      send_hand(k, true);
      QVERIFY(test::waitFor(
          [&] { return m_headset->server()->hub().counters().messages >= before + k + 1; }));
      test::advance(*m_controller, m_clock, 0.02);  // 50 Hz, well within the 100 ms watchdog
    }
    QCOMPARE(m_controller->session()->guidance().heldFrame() >= 0, true);
    QCOMPARE(m_controller->session()->link().motionState(), MotionState::Moving);
    const double turned = m_controller->measuredJoints()[0] - q0[0];
    qInfo("A1 turned %.2f° during the held hand", turned / kDeg);
    QVERIFY2(std::abs(turned) > 2.0 * kDeg, "the held hand did not move the robot");
    // The viewport's tracer has the hand's path.
    QVERIFY(!m_headset->handTraces().empty());
    QVERIFY((m_headset->handTraces().front().points_world.back() -
             (start_world + Eigen::Vector3d(0.0, 0.01 * kFrames, 0.0)))
                .norm() < 1e-4);

    // Closing the headset while it holds: a smooth stop (stopping, then idle), and the robot
    // rests without reaching the hand's last target.
    client.close();
    QVERIFY(test::waitFor([&] { return m_headset->connections().empty(); }));
    QCOMPARE(m_controller->session()->link().motionState(), MotionState::Stopping);
    m_controller->poll();
    QVERIFY2(m_log->text().contains("connection_lost"), qPrintable(m_log->text()));
    QCOMPARE(m_panel->deviceList()->topLevelItemCount(), 0);
    QCOMPARE(m_panel->controllerText(), QString("none"));
    bool idle = false;
    for (int i = 0; i < 100 && !idle; ++i) {  // at most 2 s of robot time
      test::advance(*m_controller, m_clock, 0.02);
      idle = m_controller->session()->link().motionState() == MotionState::Idle;
    }
    QVERIFY2(idle, "the robot did not come to rest after the headset left");
    test::advance(*m_controller, m_clock, 0.5);
    const JointVector rest = m_controller->measuredJoints();
    test::advance(*m_controller, m_clock, 0.5);
    QVERIFY(test::maxAbsDiff(m_controller->measuredJoints(), rest) < 1e-5);

    m_panel->serveButton()->click();
    QVERIFY(!m_headset->listening());
    QCOMPARE(m_panel->headsetUrlText(), QString("not serving"));
  }

  void refusesAPortInUse() {
    QTcpServer taken;
    QVERIFY(taken.listen(QHostAddress::LocalHost, 0));
    m_panel->headsetPortBox()->setValue(taken.serverPort());
    m_panel->serveButton()->click();
    QVERIFY(!m_headset->listening());
    QVERIFY2(m_log->text().contains("may be in use"), qPrintable(m_log->text()));
  }

 private:
  ManualSessionClock m_clock;
  QTemporaryDir m_dir;
  std::unique_ptr<SessionController> m_controller;
  HeadsetServerAdapter* m_headset = nullptr;  // the controller's
  std::unique_ptr<ConnectionsPanel> m_panel;
  std::unique_ptr<LogPanel> m_log;
};

QTEST_MAIN(HeadsetServerTest)
#include "headset_server_test.moc"
