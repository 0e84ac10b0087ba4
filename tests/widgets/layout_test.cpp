// The main window's layout and keys on the embedded default, headless: it fits 1366 × 768 (its
// minimum within 1280 × 720, a registration result shown or not) and opens within the screen;
// the default layout gives the 3D view at least half the width; the Registration panel folds
// its parameters away; no two actions share a key sequence on any platform's standard keys;
// toolbar tooltips name their shortcuts; Edit → Undo / Redo act on the current trajectory.
#include <QAction>
#include <QDockWidget>
#include <QHeaderView>
#include <QLayout>
#include <QMenu>
#include <QMenuBar>
#include <QScreen>
#include <QScrollArea>
#include <QScrollBar>
#include <QTableView>
#include <QTest>
#include <QToolBar>
#include <QToolButton>
#include <QUndoGroup>
#include <map>
#include <memory>

#include "bridge/registration_job.hpp"
#include "bridge/trajectory_document.hpp"
#include "tests/bridge/bridge_test_support.hpp"
#include "widgets/main_window.hpp"
#include "widgets/panels/collapsible_section.hpp"
#include "widgets/panels/registration_panel.hpp"
#include "widgets/panels/registration_settings_form.hpp"
#include "widgets/panels/trajectory_panel.hpp"

using namespace hg;

namespace {

/// Every platform's bindings of the standard keys the window uses (Qt's QPlatformTheme table:
/// Windows, macOS, X11, KDE, GNOME), beyond what this platform's theme expands them to.
QList<QKeySequence> everyPlatformsBindings(QKeySequence::StandardKey key) {
  static const std::map<QKeySequence::StandardKey, QList<QKeySequence>> table = {
      {QKeySequence::Open, {QKeySequence(Qt::CTRL | Qt::Key_O)}},
      {QKeySequence::New, {QKeySequence(Qt::CTRL | Qt::Key_N)}},
      {QKeySequence::Save, {QKeySequence(Qt::CTRL | Qt::Key_S)}},
      {QKeySequence::SaveAs, {QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_S)}},
      {QKeySequence::Quit, {QKeySequence(Qt::CTRL | Qt::Key_Q)}},
      {QKeySequence::Undo,
       {QKeySequence(Qt::CTRL | Qt::Key_Z), QKeySequence(Qt::ALT | Qt::Key_Backspace),
        QKeySequence(Qt::Key_F14)}},
      {QKeySequence::Redo,
       {QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_Z), QKeySequence(Qt::CTRL | Qt::Key_Y),
        QKeySequence(Qt::ALT | Qt::SHIFT | Qt::Key_Backspace)}},
  };
  QList<QKeySequence> keys = QKeySequence::keyBindings(key);
  if (const auto it = table.find(key); it != table.end())
    for (const QKeySequence& k : it->second)
      if (!keys.contains(k)) keys << k;
  return keys;
}

/// The key sequences an action answers to here or on another platform.
QList<QKeySequence> sequencesOf(const QAction* action) {
  QList<QKeySequence> keys = action->shortcuts();
  const QVariant standard = action->property("standardKey");
  if (standard.isValid())
    for (const QKeySequence& k :
         everyPlatformsBindings(static_cast<QKeySequence::StandardKey>(standard.toInt())))
      if (!keys.contains(k)) keys << k;
  return keys;
}

QString nameOf(const QAction* action) {
  return QString(action->text()).remove('&') + " [" + action->objectName() + "]";
}

}  // namespace

class LayoutTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() {
    test::isolateSettings();
    m_controller = std::make_unique<SessionController>();
    const StartupResult started = startSession(*m_controller, StartupRequest{});
    QVERIFY2(started.error.empty(), started.error.c_str());
    MainWindowOptions options;
    options.use_settings = false;
    m_window = std::make_unique<MainWindow>(*m_controller, options);
    m_registration = m_window->findChild<RegistrationPanel*>();
    QVERIFY(m_registration);
  }

  void cleanupTestCase() {
    m_window.reset();
    m_controller.reset();
  }

  void opensWithinTheScreen() {
    const QRect available = m_window->screen()->availableGeometry();
    qInfo("screen's available area %dx%d, window %dx%d", available.width(), available.height(),
          m_window->width(), m_window->height());
    QVERIFY(m_window->width() <= available.width());
    QVERIFY(m_window->height() <= available.height());
  }

  void fitsASmallScreen() {
    m_window->show();
    QVERIFY(QTest::qWaitForWindowExposed(m_window.get()));
    verifyMinimumWithin(QSize(1280, 720), "as opened");
    // A result with its figures and plot in the Registration panel asks for no more room.
    emit m_registration->job()->finished(test::fakeRegistrationResult(0.93, 41));
    QVERIFY(m_registration->hasPendingResult());
    for (QDockWidget* dock : m_window->findChildren<QDockWidget*>())
      if (dock->objectName() == "dock_registration") dock->raise();
    QCoreApplication::processEvents();
    verifyMinimumWithin(QSize(1280, 720), "with a registration result");
    m_window->resize(1280, 720);
    QTRY_COMPARE(m_window->size(), QSize(1280, 720));
    QVERIFY(m_registration->rejectResult());
    // Every panel scrolls in its dock (the log's text view scrolls by itself).
    for (QDockWidget* dock : m_window->findChildren<QDockWidget*>())
      if (dock->objectName() != "dock_log")
        QVERIFY2(qobject_cast<QScrollArea*>(dock->widget()), qPrintable(dock->objectName()));
  }

  void theViewTakesHalfTheWidth() {
    m_window->resize(1366, 768);
    QTRY_COMPARE(m_window->size(), QSize(1366, 768));
    QCoreApplication::processEvents();
    const int view = m_window->centralWidget()->width();
    qInfo("3D view %d of %d px", view, m_window->width());
    QVERIFY2(view >= m_window->width() / 2, qPrintable(QString::number(view)));
    // The panels share one side, tabbed.
    QList<QDockWidget*> right;
    for (QDockWidget* dock : m_window->findChildren<QDockWidget*>())
      if (m_window->dockWidgetArea(dock) == Qt::RightDockWidgetArea) right << dock;
    QCOMPARE(right.size(), 5);
    QCOMPARE(m_window->tabifiedDockWidgets(right.front()).size(), 4);
  }

  void theConnectionsAndTrajectoriesPanelsFitTheirDocks() {
    // At 1366 × 768 neither panel scrolls sideways, and no column of the waypoint table is
    // narrower than its title (the table scrolls its columns inside the dock when it must).
    m_window->show();
    QVERIFY(QTest::qWaitForWindowExposed(m_window.get()));
    m_window->resize(1366, 768);
    QTRY_COMPARE(m_window->size(), QSize(1366, 768));
    TrajectoriesPanel* panel = m_window->trajectoriesPanel();
    panel->newTrajectory();
    QVERIFY(panel->addRobotPose());
    for (const char* name : {"dock_connections", "dock_trajectories"}) {
      QDockWidget* dock = m_window->findChild<QDockWidget*>(name);
      QVERIFY2(dock, name);
      dock->raise();
      QCoreApplication::processEvents();
      auto* area = qobject_cast<QScrollArea*>(dock->widget());
      QVERIFY2(area, name);
      const int overflow = area->horizontalScrollBar()->maximum();
      QVERIFY2(overflow == 0, qPrintable(QString("%1 scrolls sideways by %2 px in a %3 px dock")
                                             .arg(name)
                                             .arg(overflow)
                                             .arg(dock->width())));
    }
    auto* table = m_window->findChild<QTableView*>("trajectory_table");
    QVERIFY(table);
    QHeaderView* header = table->horizontalHeader();
    QCOMPARE(header->count(), 7);  // t and the KR 5's six axes
    for (int i = 0; i < header->count(); ++i) {
      const QString title = table->model()->headerData(i, Qt::Horizontal).toString();
      const int needed = header->fontMetrics().horizontalAdvance(title);
      QVERIFY2(header->sectionSize(i) >= needed, qPrintable(QString("\"%1\" gets %2 of its %3 px")
                                                                .arg(title)
                                                                .arg(header->sectionSize(i))
                                                                .arg(needed)));
    }
  }

  void theRegistrationPanelFoldsItsParameters() {
    CollapsibleSection* advanced = m_registration->advancedSection();
    QVERIFY(advanced);
    QVERIFY(!advanced->expanded());
    QVERIFY(m_registration->settingsForm()->isHidden());
    QVERIFY(advanced->isAncestorOf(m_registration->settingsForm()));
    advanced->header()->click();
    QVERIFY(advanced->expanded());
    QVERIFY(!m_registration->settingsForm()->isHidden());
    advanced->setExpanded(false);
  }

  void noTwoActionsShareAKey() {
    const QList<QAction*> actions = m_window->findChildren<QAction*>();
    QStringList clashes;
    for (qsizetype i = 0; i < actions.size(); ++i)
      for (qsizetype j = i + 1; j < actions.size(); ++j)
        for (const QKeySequence& k : sequencesOf(actions[i]))
          if (!k.isEmpty() && sequencesOf(actions[j]).contains(k))
            clashes << QString("%1: %2 and %3")
                           .arg(k.toString(), nameOf(actions[i]), nameOf(actions[j]));
    QVERIFY2(clashes.isEmpty(), qPrintable(clashes.join("\n")));
    // The conventions: Ctrl+Shift+S is Save As (never the screenshot), Ctrl+T (a new tab
    // elsewhere) opens nothing, Ctrl+O opens a cell.
    const auto actionOn = [&](const QKeySequence& key) -> QAction* {
      for (QAction* a : actions)
        if (sequencesOf(a).contains(key)) return a;
      return nullptr;
    };
    QAction* save_as = actionOn(QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_S));
    QVERIFY(save_as);
    QCOMPARE(save_as->property("standardKey").toInt(), static_cast<int>(QKeySequence::SaveAs));
    QVERIFY(!actionOn(QKeySequence(Qt::CTRL | Qt::Key_T)));
    QAction* open = actionOn(QKeySequence(Qt::CTRL | Qt::Key_O));
    QVERIFY(open);
    QVERIFY2(QString(open->text()).remove('&').contains("Cell"), qPrintable(open->text()));
  }

  void toolbarTooltipsNameTheirShortcuts() {
    int named = 0;
    for (QToolBar* bar : m_window->findChildren<QToolBar*>())
      for (QAction* a : bar->actions()) {
        if (a->shortcut().isEmpty()) continue;
        const QString key = a->shortcut().toString(QKeySequence::NativeText);
        QVERIFY2(a->toolTip().contains(key), qPrintable(a->toolTip() + " lacks " + key));
        ++named;
      }
    QVERIFY(named >= 8);  // Stop, Open Model, Open Scan, Home, the modes, the views
    QVERIFY2(m_window->stopAction()->toolTip().endsWith("(Esc)"),
             qPrintable(m_window->stopAction()->toolTip()));
  }

  void editMenuUndoesTheTrajectoryEdit() {
    QMenu* edit = nullptr;
    for (QAction* a : m_window->menuBar()->actions())
      if (a->text() == "&Edit") edit = a->menu();
    QVERIFY(edit);
    QAction* undo = m_window->findChild<QAction*>("action_undo");
    QAction* redo = m_window->findChild<QAction*>("action_redo");
    QVERIFY(undo && redo);
    QVERIFY(edit->actions().contains(undo) && edit->actions().contains(redo));
    QCOMPARE(undo->shortcuts(), QKeySequence::keyBindings(QKeySequence::Undo));
    QCOMPARE(redo->shortcuts(), QKeySequence::keyBindings(QKeySequence::Redo));
    TrajectoriesPanel* panel = m_window->trajectoriesPanel();
    panel->newTrajectory();
    TrajectoryDocument* document = panel->current();
    QVERIFY(document);
    QCOMPARE(document->trajectory().size(), std::size_t(1));
    QVERIFY(!undo->isEnabled());
    QVERIFY(panel->addRobotPose());
    QCOMPARE(document->trajectory().size(), std::size_t(2));
    QVERIFY(undo->isEnabled());
    undo->trigger();
    QCOMPARE(document->trajectory().size(), std::size_t(1));
    QVERIFY(redo->isEnabled());
    redo->trigger();
    QCOMPARE(document->trajectory().size(), std::size_t(2));
    // The keys reach it from the window.
    m_window->activateWindow();
    if (QTest::qWaitForWindowActive(m_window.get())) {
      QTest::keySequence(m_window.get(), QKeySequence(QKeySequence::Undo));
      QCOMPARE(document->trajectory().size(), std::size_t(1));
    }
  }

 private:
  void verifyMinimumWithin(const QSize& limit, const char* when) {
    const QSize hint = m_window->minimumSizeHint();
    const QSize minimum = m_window->minimumSize().expandedTo(m_window->layout()->minimumSize());
    qInfo("minimum size %s: hint %dx%d, layout %dx%d", when, hint.width(), hint.height(),
          minimum.width(), minimum.height());
    QVERIFY2(hint.width() <= limit.width() && hint.height() <= limit.height(), when);
    QVERIFY2(minimum.width() <= limit.width() && minimum.height() <= limit.height(), when);
  }

  std::unique_ptr<SessionController> m_controller;
  std::unique_ptr<MainWindow> m_window;
  RegistrationPanel* m_registration = nullptr;
};

QTEST_MAIN(LayoutTest)
#include "layout_test.moc"
