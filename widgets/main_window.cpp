#include "widgets/main_window.hpp"

#include <QActionGroup>
#include <QApplication>
#include <QCloseEvent>
#include <QDockWidget>
#include <QFileDialog>
#include <QFileInfo>
#include <QGuiApplication>
#include <QLabel>
#include <QLineEdit>
#include <QLocale>
#include <QMenuBar>
#include <QMessageBox>
#include <QPainter>
#include <QScreen>
#include <QScrollArea>
#include <QSettings>
#include <QSpinBox>
#include <QStatusBar>
#include <QStyle>
#include <QToolBar>
#include <QUndoGroup>
#include <algorithm>

#include "bridge/cell_adapter.hpp"
#include "bridge/headset_server_adapter.hpp"
#include "bridge/number_format.hpp"
#include "bridge/session_controller.hpp"
#include "bridge/trajectory_document.hpp"
#include "core/cell/cell_file.hpp"
#include "core/common/error.hpp"
#include "core/trajectory/trajectory_io.hpp"
#include "widgets/language.hpp"
#include "widgets/panels/connections_panel.hpp"
#include "widgets/panels/guidance_panel.hpp"
#include "widgets/panels/registration_panel.hpp"
#include "widgets/panels/robot_panel.hpp"
#include "widgets/panels/text_panels.hpp"
#include "widgets/panels/trajectory_panel.hpp"
#include "widgets/viewport/viewport_widget.hpp"

namespace hg {

namespace {

/// The dock layout's version in QSettings: raised whenever the default layout changes, so an
/// older saved layout is left alone instead of bringing the old docks back.
constexpr int kDockStateVersion = 2;

constexpr int kMaxRecent = 8;
/// The window's first size; never more than the screen's available area.
constexpr QSize kDefaultSize(1440, 900);
/// The docked panels' share of the default layout's width (the 3D view keeps the rest), widened
/// up to kMaxPanelShare when the panels' tab titles need it (a narrow window, a longer language).
constexpr double kPanelShare = 0.3;
constexpr double kMaxPanelShare = 0.45;

/// `panel` in a frameless scroll area that fills the dock: a tall panel scrolls instead of
/// forcing its height (or width) on the window.
QScrollArea* scrolling(QWidget* panel, QWidget* parent) {
  auto* area = new QScrollArea(parent);
  area->setObjectName(panel->objectName().isEmpty() ? QStringLiteral("panel_scroll")
                                                    : panel->objectName() + "_scroll");
  area->setWidget(panel);
  area->setWidgetResizable(true);
  area->setFrameShape(QFrame::NoFrame);
  area->setHorizontalScrollBarPolicy(Qt::ScrollBarAsNeeded);
  return area;
}

/// "Open Model (Ctrl+Shift+M)": the tooltip with the action's first shortcut, as the platform
/// writes it (German: "Strg+Umschalt+M"), unless it names it already.
void nameShortcutInToolTip(QAction* action) {
  if (action->shortcut().isEmpty()) return;
  const QString key = action->shortcut().toString(QKeySequence::NativeText);
  QString tip = action->toolTip();
  if (tip.contains(key)) return;
  if (tip.endsWith(QChar(0x2026))) tip.chop(1);  // "Open Model…": the dialog is implied
  action->setToolTip(tip + " (" + key + ")");
}

QString linkStateText(const SessionController& controller) {
  if (!controller.session() || !controller.session()->link().hasLink())
    return MainWindow::tr("No robot");
  switch (controller.robot().status().state) {
    case LinkState::Disconnected:
      return MainWindow::tr("%1: disconnected").arg(controller.robot().name());
    case LinkState::Waiting:
      return MainWindow::tr("%1: waiting").arg(controller.robot().name());
    case LinkState::Connected:
      return controller.robot().status().moving
                 ? MainWindow::tr("%1: moving").arg(controller.robot().name())
                 : MainWindow::tr("%1: at rest").arg(controller.robot().name());
    case LinkState::Lost:
      return MainWindow::tr("%1: LOST").arg(controller.robot().name());
    case LinkState::Fault:
      return MainWindow::tr("%1: FAULT").arg(controller.robot().name());
  }
  return {};
}

}  // namespace

MainWindow::MainWindow(SessionController& controller, const MainWindowOptions& options,
                       QWidget* parent)
    : QMainWindow(parent), m_controller(controller), m_options(options) {
  setWindowTitle(tr("HandGuide"));
  setWindowIcon(QIcon(":/icons/handguide.svg"));
  setDockOptions(AnimatedDocks | AllowTabbedDocks | AllowNestedDocks);
  m_headset = &controller.headset();
  if (ViewportWidget::platformSupported()) {
    m_viewport = new ViewportWidget(controller, this);
    m_viewport->setHeadset(m_headset);
    setCentralWidget(m_viewport);
  } else {
    auto* placeholder =
        new QLabel(tr("The 3D view needs OpenGL widgets, which the '%1' platform does not provide.")
                       .arg(QGuiApplication::platformName()),
                   this);
    placeholder->setAlignment(Qt::AlignCenter);
    placeholder->setWordWrap(true);
    setCentralWidget(placeholder);
  }
  createDocks();
  createActions();

  m_link_label = new QLabel(this);
  m_mode_label = new QLabel(this);
  m_fps_label = new QLabel(this);
  m_scan_label = new QLabel(this);
  // The scan's note may be long: it gives way (elided by the frame) instead of widening the
  // window; its tooltip keeps the whole text.
  m_scan_label->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
  statusBar()->addWidget(m_scan_label, 1);
  statusBar()->addPermanentWidget(m_link_label);
  statusBar()->addPermanentWidget(m_mode_label);
  statusBar()->addPermanentWidget(m_fps_label);
  connect(&controller, &SessionController::stateUpdated, this, &MainWindow::updateStatus);
  // Stops, refusals and errors (the session's, the robot link's, the headset server's) show in
  // the status bar too; the Log panel keeps them all.
  connect(&controller, &SessionController::messageLogged, this,
          [this](int level, const QString& line) {
            if (level != SessionController::Info) statusBar()->showMessage(line, 10000);
          });
  connect(&controller, &SessionController::modeChanged, this, &MainWindow::updateStatus);
  connect(&controller.scans(), &ScanAdapter::scanChanged, this, &MainWindow::updateStatus);
  auto model_changed = [this] {
    if (!m_controller.session()) return;
    addRecent("recent/models", QString::fromStdString(m_controller.modelFile().string()));
    setWindowTitle(tr("HandGuide — %1")
                       .arg(QString::fromStdString(m_controller.session()->robot().model().name)));
  };
  auto scan_changed = [this] {
    if (!m_controller.scans().scan().empty())
      addRecent("recent/scans", QString::fromStdString(m_controller.scans().scan().file.string()));
  };
  connect(&controller, &SessionController::modelChanged, this, model_changed);
  connect(&controller.scans(), &ScanAdapter::scanChanged, this, scan_changed);
  connect(&controller, &SessionController::modeChanged, this, [this] {
    (m_controller.mode() == GuidanceMode::EndEffectorDrag ? m_ee_drag : m_push_pull)
        ->setChecked(true);
  });
  if (m_viewport) {
    connect(m_viewport, &ViewportWidget::framesPerSecondChanged, this,
            [this](double fps) { m_fps_label->setText(tr("%1 fps").arg(localNumber(fps, 0))); });
    connect(m_viewport, &ViewportWidget::glUnavailable, this, [this](const QString& reason) {
      m_controller.log(SessionController::Error, tr("3D view unavailable: %1").arg(reason));
    });
  }
  resize(kDefaultSize);
  fitToScreen();
  applyDefaultDockSizes();
  if (m_options.use_settings) restoreSettings();
  fitToScreen();    // a geometry saved on a larger screen
  model_changed();  // what the controller held before the window existed
  scan_changed();
  updateRecentMenus();
  updateStatus();
}

MainWindow::~MainWindow() = default;

void MainWindow::createDocks() {
  // Each panel scrolls inside its dock, so none forces its size on the window.
  auto dock = [this](QWidget* panel, const QString& title, const char* name,
                     Qt::DockWidgetArea area, bool scroll = true) {
    auto* widget = new QDockWidget(title, this);
    widget->setObjectName(name);
    widget->setWidget(scroll ? scrolling(panel, widget) : panel);
    addDockWidget(area, widget);
    return widget;
  };
  m_robot = new RobotPanel(m_controller, this);
  m_guidance = new GuidancePanel(m_controller, this);
  m_connections = new ConnectionsPanel(m_controller, *m_headset, this);
  m_log = new LogPanel(m_controller, this);
  auto* registration_panel = new RegistrationPanel(m_controller, this);
  registration_panel->setHeadset(m_headset);
  m_trajectories = new TrajectoriesPanel(m_controller, this);
  if (m_viewport)
    connect(m_trajectories, &TrajectoriesPanel::previewChanged, m_viewport,
            &ViewportWidget::setTrajectoryPreview);
  // The default layout: the panels tabbed on the right, the log under the 3D view, which keeps
  // the larger part of the width.
  QDockWidget* robot = dock(m_robot, tr("Robot"), "dock_robot", Qt::RightDockWidgetArea);
  QDockWidget* guidance =
      dock(m_guidance, tr("Guidance"), "dock_guidance", Qt::RightDockWidgetArea);
  QDockWidget* registration =
      dock(registration_panel, tr("Registration"), "dock_registration", Qt::RightDockWidgetArea);
  QDockWidget* trajectories =
      dock(m_trajectories, tr("Trajectories"), "dock_trajectories", Qt::RightDockWidgetArea);
  QDockWidget* connections =
      dock(m_connections, tr("Connections"), "dock_connections", Qt::RightDockWidgetArea);
  // The log's text view scrolls by itself.
  m_log_dock = dock(m_log, tr("Log"), "dock_log", Qt::BottomDockWidgetArea, false);
  for (QDockWidget* d : {guidance, registration, trajectories, connections})
    tabifyDockWidget(robot, d);
  robot->raise();
  m_panel_dock = robot;
}

int MainWindow::panelTabsWidth() const {
  // A tab is its title and the style's padding on both sides; the bar has a frame's overlap.
  const int padding = style()->pixelMetric(QStyle::PM_TabBarTabHSpace, nullptr, this) +
                      2 * style()->pixelMetric(QStyle::PM_TabBarTabOverlap, nullptr, this) + 4;
  int width = fontMetrics().horizontalAdvance(m_panel_dock->windowTitle()) + padding;
  const QList<QDockWidget*> others = tabifiedDockWidgets(m_panel_dock);
  for (const QDockWidget* d : others)
    width += fontMetrics().horizontalAdvance(d->windowTitle()) + padding;
  return width;
}

void MainWindow::applyDefaultDockSizes() {
  const int panel = std::clamp(panelTabsWidth(), static_cast<int>(width() * kPanelShare),
                               static_cast<int>(width() * kMaxPanelShare));
  resizeDocks({m_panel_dock}, {panel}, Qt::Horizontal);
  resizeDocks({m_log_dock}, {std::min(110, height() / 6)}, Qt::Vertical);
}

QRect MainWindow::availableArea() const {
  const QScreen* on = screen() ? screen() : QGuiApplication::primaryScreen();
  return on ? on->availableGeometry() : QRect(QPoint(0, 0), kDefaultSize);
}

void MainWindow::fitToScreen() {
  const QRect area = availableArea();
  // Room for the window frame: known once shown, else a title bar's worth.
  QSize frame = frameGeometry().size() - geometry().size();
  if (frame.isEmpty()) frame = QSize(0, 32);
  const QSize room = (area.size() - frame).expandedTo(QSize(320, 240));
  if (width() > room.width() || height() > room.height()) resize(size().boundedTo(room));
  // A position restored from another screen layout: back onto this one.
  if (testAttribute(Qt::WA_Moved) && !area.contains(frameGeometry()))
    move(
        std::clamp(x(), area.left(), std::max(area.left(), area.right() - width() - frame.width())),
        std::clamp(y(), area.top(),
                   std::max(area.top(), area.bottom() - height() - frame.height())));
}

void MainWindow::createActions() {
  auto action = [this](const QString& text, const QString& icon, const QKeySequence& key,
                       auto slot) {
    auto* a = new QAction(icon.isEmpty() ? QIcon() : QIcon(":/icons/" + icon + ".svg"), text, this);
    if (!key.isEmpty()) a->setShortcut(key);
    connect(a, &QAction::triggered, this, slot);
    return a;
  };
  // A platform's standard keys, all of them (Redo: Ctrl+Shift+Z and Ctrl+Y on Windows); the
  // property tells the shortcut test which standard key the action stands for.
  auto standard = [](QAction* a, QKeySequence::StandardKey key) {
    a->setShortcuts(key);
    a->setProperty("standardKey", static_cast<int>(key));
    return a;
  };
  // Shortcuts: the cell is the workstation's document (File → Open Cell: Ctrl+O); the
  // trajectories are the documents one edits (New, Save, Save As and Edit → Undo / Redo on the
  // standard keys; Open Trajectory on Ctrl+Shift+T, as Ctrl+T is the convention for a new tab).
  // The Stop action works from anywhere in the application, Esc included.
  m_stop = action(tr("&Stop All Motion"), "stop", QKeySequence(Qt::Key_Escape),
                  [this] { m_controller.stop(); });
  m_stop->setShortcutContext(Qt::ApplicationShortcut);
  m_stop->setToolTip(tr("Stop all motion now (Esc)"));
  addAction(m_stop);
  QAction* open_model =
      action(tr("Open &Model…"), "open", QKeySequence(tr("Ctrl+Shift+M")), [this] {
        const QString file =
            QFileDialog::getOpenFileName(this, tr("Open Robot Model"), QString(),
                                         tr("Robot descriptions (*.urdf *.xacro);;All files (*)"));
        if (!file.isEmpty()) openModel(file);
      });
  QAction* open_scan = action(tr("Open S&can…"), "scan", QKeySequence(tr("Ctrl+Shift+O")), [this] {
    const QString file =
        QFileDialog::getOpenFileName(this, tr("Open Spatial Scan"), QString(),
                                     tr("Scans (*.ply *.pcd *.obj *.stl);;All files (*)"));
    if (!file.isEmpty()) openScan(file);
  });
  // No shortcut: Ctrl+Shift+S is Save As on most platforms.
  QAction* save_shot = action(tr("Save Screens&hot…"), "", QKeySequence(), [this] {
    const QString file = QFileDialog::getSaveFileName(this, tr("Save Screenshot"), "handguide.png",
                                                      tr("PNG images (*.png)"));
    if (!file.isEmpty()) screenshot().save(file, "PNG");
  });
  QAction* save_cell = action(tr("Save &Cell…"), "", QKeySequence(tr("Ctrl+Alt+S")), [this] {
    const QString file = QFileDialog::getSaveFileName(
        this, tr("Save Cell"), m_cell_file.isEmpty() ? "cell.hgcell" : m_cell_file,
        tr("HandGuide cells (*.hgcell)"));
    if (!file.isEmpty()) saveCell(file);
  });
  QAction* open_cell = standard(action(tr("Open C&ell…"), "", QKeySequence(),
                                       [this] {
                                         const QString file = QFileDialog::getOpenFileName(
                                             this, tr("Open Cell"), QString(),
                                             tr("HandGuide cells (*.hgcell);;All files (*)"));
                                         if (!file.isEmpty()) openCell(file);
                                       }),
                                QKeySequence::Open);
  QAction* quit =
      standard(action(tr("&Quit"), "", QKeySequence(), [this] { close(); }), QKeySequence::Quit);
  QAction* new_trajectory = standard(action(tr("&New Trajectory"), "", QKeySequence(),
                                            [this] { m_trajectories->newTrajectory(); }),
                                     QKeySequence::New);
  QAction* open_trajectory =
      action(tr("Open &Trajectory…"), "", QKeySequence(tr("Ctrl+Shift+T")), [this] {
        const QString file = QFileDialog::getOpenFileName(
            this, tr("Open Trajectory"), QString(),
            tr("Trajectories (*.json *.journal *.csv);;All files (*)"));
        if (!file.isEmpty()) m_trajectories->openFileInBackground(file);
      });
  QAction* save_trajectory = standard(
      action(tr("&Save Trajectory"), "", QKeySequence(), [this] { m_trajectories->save(); }),
      QKeySequence::Save);
  QAction* save_trajectory_as = standard(
      action(tr("Save Trajectory &As…"), "", QKeySequence(),
             [this] {
               const QString file = QFileDialog::getSaveFileName(
                   this, tr("Save Trajectory As"), "trajectory.json", tr("Trajectories (*.json)"));
               if (!file.isEmpty()) m_trajectories->saveAs(file);
             }),
      QKeySequence::SaveAs);
  // Edit → Undo / Redo: the current trajectory's edits (the Trajectories panel's undo group).
  QAction* undo = standard(m_trajectories->undoGroup()->createUndoAction(this, tr("&Undo")),
                           QKeySequence::Undo);
  QAction* redo = standard(m_trajectories->undoGroup()->createRedoAction(this, tr("&Redo")),
                           QKeySequence::Redo);
  undo->setObjectName("action_undo");
  redo->setObjectName("action_redo");
  m_stop->setObjectName("action_stop");
  open_model->setObjectName("action_open_model");
  open_scan->setObjectName("action_open_scan");
  save_shot->setObjectName("action_save_screenshot");
  save_cell->setObjectName("action_save_cell");
  open_cell->setObjectName("action_open_cell");
  new_trajectory->setObjectName("action_new_trajectory");
  open_trajectory->setObjectName("action_open_trajectory");
  save_trajectory->setObjectName("action_save_trajectory");
  save_trajectory_as->setObjectName("action_save_trajectory_as");
  QAction* home = action(tr("&Home"), "home", QKeySequence(tr("Ctrl+H")),
                         [this] { m_controller.guidance().home(); });
  QAction* connect_sim = action(tr("Connect &Simulated Robot"), "", QKeySequence(), [this] {
    std::string error;
    m_controller.robot().connectSimulated(error);
  });
  QAction* disconnect = action(tr("&Disconnect Robot"), "", QKeySequence(),
                               [this] { m_controller.robot().disconnectRobot(); });
  QAction* fit = action(tr("&Fit View"), "fit", QKeySequence(tr("F")), [this] {
    if (m_viewport) m_viewport->fitView();
  });
  home->setObjectName("action_home");
  connect_sim->setObjectName("action_connect_simulated");
  disconnect->setObjectName("action_disconnect_robot");
  fit->setObjectName("action_fit_view");
  QAction* front = action(tr("F&ront View"), "view-front", QKeySequence(tr("1")), [this] {
    if (m_viewport) m_viewport->setViewPreset(ViewPreset::Front);
  });
  QAction* side = action(tr("&Side View"), "view-side", QKeySequence(tr("3")), [this] {
    if (m_viewport) m_viewport->setViewPreset(ViewPreset::Side);
  });
  QAction* top = action(tr("&Top View"), "view-top", QKeySequence(tr("7")), [this] {
    if (m_viewport) m_viewport->setViewPreset(ViewPreset::Top);
  });
  auto toggle = [this](const QString& text, const QString& icon, const QKeySequence& key,
                       bool ViewportDisplay::*field) {
    auto* a = new QAction(icon.isEmpty() ? QIcon() : QIcon(":/icons/" + icon + ".svg"), text, this);
    a->setCheckable(true);
    a->setChecked(ViewportDisplay{}.*field);
    a->setEnabled(m_viewport != nullptr);
    if (!key.isEmpty()) a->setShortcut(key);
    connect(a, &QAction::toggled, this, [this, field](bool on) {
      if (!m_viewport) return;
      ViewportDisplay display = m_viewport->display();
      display.*field = on;
      m_viewport->setDisplay(display);
    });
    return a;
  };
  front->setObjectName("action_front_view");
  side->setObjectName("action_side_view");
  top->setObjectName("action_top_view");
  QAction* zones =
      toggle(tr("Active &Zones"), "zones", QKeySequence(tr("Z")), &ViewportDisplay::zones);
  QAction* scan = toggle(tr("S&can"), "", QKeySequence(tr("S")), &ViewportDisplay::scan);
  QAction* grid = toggle(tr("&Grid"), "", QKeySequence(tr("G")), &ViewportDisplay::grid);
  QAction* seed = toggle(tr("Seed &Cube"), "", QKeySequence(), &ViewportDisplay::seed);
  QAction* tracer = toggle(tr("Hand &Tracer"), "", QKeySequence(), &ViewportDisplay::tracer);
  auto* modes = new QActionGroup(this);
  m_push_pull = action(tr("Link &Push/Pull"), "push-pull", QKeySequence(tr("Ctrl+1")),
                       [this] { m_controller.setMode(GuidanceMode::LinkPushPull); });
  m_ee_drag = action(tr("&End-Effector Drag"), "ee-drag", QKeySequence(tr("Ctrl+2")),
                     [this] { m_controller.setMode(GuidanceMode::EndEffectorDrag); });
  m_push_pull->setObjectName("action_link_push_pull");
  m_ee_drag->setObjectName("action_end_effector_drag");
  for (QAction* a : {m_push_pull, m_ee_drag}) {
    a->setCheckable(true);
    modes->addAction(a);
  }
  (m_controller.mode() == GuidanceMode::EndEffectorDrag ? m_ee_drag : m_push_pull)
      ->setChecked(true);
  QAction* about = action(tr("&About HandGuide"), "", QKeySequence(), [this] {
    QMessageBox::about(this, tr("About HandGuide"),
                       tr("<b>HandGuide</b> %1<br>Sensorless hand guidance of industrial robots."
                          "<br>3D view: %2")
                           .arg(QApplication::applicationVersion(),
                                m_viewport ? m_viewport->glDescription() : tr("none")));
  });

  QMenu* file = menuBar()->addMenu(tr("&File"));
  file->addActions({open_model, open_scan});
  m_recent_models = file->addMenu(tr("Recent Models"));
  m_recent_scans = file->addMenu(tr("Recent Scans"));
  file->addSeparator();
  file->addActions({open_cell, save_cell});
  file->addSeparator();
  file->addActions({new_trajectory, open_trajectory, save_trajectory, save_trajectory_as});
  file->addSeparator();
  file->addAction(save_shot);
  file->addSeparator();
  file->addAction(quit);
  QMenu* edit = menuBar()->addMenu(tr("&Edit"));
  edit->addActions({undo, redo});
  m_view_menu = menuBar()->addMenu(tr("&View"));
  m_view_menu->addActions({fit, front, side, top});
  m_view_menu->addSeparator();
  m_view_menu->addActions({zones, scan, grid, seed, tracer});
  m_view_menu->addSeparator();
  addLanguageMenu(*m_view_menu, m_options.use_settings);
  QMenu* panels = m_view_menu->addMenu(tr("Panels"));
  for (QDockWidget* d : findChildren<QDockWidget*>()) panels->addAction(d->toggleViewAction());
  QMenu* robot = menuBar()->addMenu(tr("&Robot"));
  robot->addActions({m_stop, home});
  robot->addSeparator();
  robot->addActions({connect_sim, disconnect});
  robot->addSeparator();
  m_collision_action = new QAction(tr("&Collision Checking"), this);
  m_collision_action->setObjectName("action_collision_checking");
  m_collision_action->setCheckable(true);
  m_collision_action->setChecked(m_controller.collision().checking());
  m_collision_action->setToolTip(
      tr("Slow down near the scan and near the robot's own links, and stop short of them (the "
         "scan once the robot is placed in it)"));
  connect(m_collision_action, &QAction::toggled, this,
          [this](bool on) { m_controller.collision().setChecking(on); });
  robot->addAction(m_collision_action);
  QMenu* guidance = menuBar()->addMenu(tr("&Guidance"));
  guidance->addActions({m_push_pull, m_ee_drag});
  menuBar()->addMenu(tr("&Help"))->addAction(about);

  auto* safety = addToolBar(tr("Safety"));
  safety->setObjectName("toolbar_safety");
  safety->setMovable(false);
  safety->toggleViewAction()->setVisible(false);  // Stop can never be hidden
  safety->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
  safety->addAction(m_stop);
  auto* main = addToolBar(tr("Main"));
  main->setObjectName("toolbar_main");
  main->addActions({open_model, open_scan});
  main->addSeparator();
  main->addAction(home);
  main->addSeparator();
  main->addActions({m_push_pull, m_ee_drag});
  main->addSeparator();
  main->addActions({fit, front, side, top, zones});
  for (QToolBar* bar : {safety, main})
    for (QAction* a : bar->actions()) nameShortcutInToolTip(a);
}

bool MainWindow::openModel(const QString& file) { return m_robot->loadModel(file); }

bool MainWindow::saveCell(const QString& file) {
  namespace fs = std::filesystem;
  const fs::path cell_path = fs::absolute(file.toStdString());
  CellWindowState state;
  state.headset_address = m_connections->headsetAddressEdit()->text().trimmed();
  state.headset_port = m_connections->headsetPortBox()->value();
  state.token_file = fs::absolute(m_headset->tokenFile());
  state.headset_serving = m_headset->listening();
  if (const auto* registration = findChild<RegistrationPanel*>())
    state.registration_result = registration->shownResult();
  if (m_viewport) {
    const OrbitCamera& camera = m_viewport->camera();
    state.camera =
        CellView::Camera{camera.target(), camera.distance(), camera.yaw(), camera.pitch()};
  }
  Cell cell = captureCell(m_controller, state);
  try {
    // The trajectories go beside the cell, one file each, and the cell refers to them.
    std::vector<Trajectory> trajectories;
    for (const TrajectoryDocument* document : m_trajectories->documents())
      trajectories.push_back(document->trajectory());
    const fs::path dir = fs::path(cell_path).replace_extension(".trajectories");
    if (!trajectories.empty()) fs::create_directories(dir);
    for (std::size_t i = 0; i < trajectories.size(); ++i) {
      const fs::path path = dir / (std::to_string(i + 1) + ".json");
      saveTrajectory(trajectories[i], path);
      cell.trajectories.push_back({path, trajectories[i]});
    }
    hg::saveCell(cell, cell_path);
  } catch (const std::exception& e) {
    m_controller.log(SessionController::Error,
                     tr("Cannot save the cell: %1").arg(QString::fromStdString(e.what())));
    return false;
  }
  m_cell_file = QString::fromStdString(cell_path.string());
  m_controller.log(SessionController::Info, tr("Saved the cell %1.").arg(m_cell_file));
  return true;
}

bool MainWindow::openCell(const QString& file) {
  Cell cell;
  try {
    cell = hg::loadCell(file.toStdString());
  } catch (const std::exception& e) {
    m_controller.log(SessionController::Error,
                     tr("Cannot open the cell: %1").arg(QString::fromStdString(e.what())));
    return false;
  }
  std::string error;
  if (!restoreCell(m_controller, cell, error)) {
    m_controller.log(SessionController::Error,
                     tr("Cannot open the cell %1: %2").arg(file, QString::fromStdString(error)));
    return false;
  }
  if (auto* registration = findChild<RegistrationPanel*>())
    registration->showRestoredResult(
        cell.registration_result
            ? std::optional<RegistrationResult>(registrationResult(*cell.registration_result))
            : std::nullopt);
  if (m_viewport && cell.view.camera)
    m_viewport->restoreCamera(cell.view.camera->target, cell.view.camera->distance_m,
                              cell.view.camera->yaw_rad, cell.view.camera->pitch_rad);
  QStringList paths;
  for (const auto& p : cell.package_paths) paths << QString::fromStdString(p.string());
  m_robot->setPackagePaths(paths);
  m_connections->headsetAddressEdit()->setText(QString::fromStdString(cell.headset.address));
  m_connections->headsetPortBox()->setValue(cell.headset.port);
  if (!cell.headset.token_file.empty()) {
    m_headset->stop();
    m_headset->setTokenFile(cell.headset.token_file);
  }
  if (cell.headset.start_at_open) {
    std::string headset_error;
    m_headset->start(QString::fromStdString(cell.headset.address),
                     static_cast<quint16>(cell.headset.port), headset_error);
  }
  // loadCell() has read every trajectory, the referenced files and the inline documents alike.
  if (auto* list = findChild<TrajectoriesPanel*>())
    for (CellTrajectory& t : cell.trajectories)
      if (t.trajectory)
        list->addFromCell(std::move(*t.trajectory), QString::fromStdString(t.file.string()));
  m_cell_file = QString::fromStdString(std::filesystem::absolute(file.toStdString()).string());
  m_controller.log(SessionController::Info, tr("Opened the cell %1.").arg(m_cell_file));
  return true;
}

bool MainWindow::openScan(const QString& file) {
  std::string error;
  if (!m_controller.scans().load(file.toStdString(), error)) {
    statusBar()->showMessage(tr("Cannot load the scan: %1").arg(QString::fromStdString(error)),
                             8000);
    return false;
  }
  m_scan_note.clear();
  return true;
}

void MainWindow::setScanStatus(const QString& text) {
  m_scan_note = text;
  updateStatus();
}

QImage MainWindow::screenshot() {
  QImage image = grab().toImage();
  // Compose the 3D view from its framebuffer (its hint and clearance line drawn in it): the
  // view's native GL window is not part of QWidget::grab().
  const QImage view = m_viewport ? m_viewport->grabFramebuffer() : QImage();
  if (!view.isNull()) {
    QPainter painter(&image);
    const QPoint at = m_viewport->mapTo(this, QPoint(0, 0));
    painter.drawImage(QRectF(at, QSizeF(m_viewport->size())), view,
                      QRectF(QPointF(0, 0), QSizeF(view.size())));
  }
  return image;
}

void MainWindow::updateStatus() {
  m_link_label->setText(linkStateText(m_controller));
  m_mode_label->setText(m_controller.mode() == GuidanceMode::EndEffectorDrag
                            ? tr("Mode: end-effector drag")
                            : tr("Mode: link push/pull"));
  const ScanData& scan = m_controller.scans().scan();
  m_scan_label->setText(!scan.empty()
                            ? tr("Scan: %1 (%2 points)")
                                  .arg(QString::fromStdString(scan.file.filename().string()))
                                  .arg(scan.points.size())
                        : !m_scan_note.isEmpty() ? m_scan_note
                                                 : tr("No scan loaded"));
  m_scan_label->setToolTip(m_scan_label->text());
}

void MainWindow::addRecent(const QString& key, const QString& file) {
  if (!m_options.use_settings || file.isEmpty()) return;
  QSettings settings;
  QStringList files = settings.value(key).toStringList();
  const QString absolute = QFileInfo(file).absoluteFilePath();
  files.removeAll(absolute);
  files.prepend(absolute);
  while (files.size() > kMaxRecent) files.removeLast();
  settings.setValue(key, files);
  updateRecentMenus();
}

void MainWindow::updateRecentMenus() {
  QSettings settings;
  for (auto [menu, key] :
       {std::pair{m_recent_models, "recent/models"}, std::pair{m_recent_scans, "recent/scans"}}) {
    menu->clear();
    const QStringList files =
        m_options.use_settings ? settings.value(key).toStringList() : QStringList();
    for (const QString& file : files) {
      const bool models = menu == m_recent_models;
      menu->addAction(QFileInfo(file).fileName(), this,
                      [this, file, models] { models ? openModel(file) : openScan(file); })
          ->setToolTip(file);
    }
    menu->setEnabled(!files.isEmpty());
  }
}

void MainWindow::saveSettings() {
  if (!m_options.use_settings) return;
  QSettings settings;
  settings.setValue("window/geometry", saveGeometry());
  settings.setValue("window/state", saveState(kDockStateVersion));
  settings.setValue("robot/package_paths", m_robot->packagePaths());
  settings.setValue("connection/robot", m_connections->robotSpec());
  settings.setValue("headset/address", m_connections->headsetAddressEdit()->text());
  settings.setValue("headset/port", m_connections->headsetPortBox()->value());
  settings.setValue("guidance/tcp_speed_cap_mps", m_controller.robot().tcpSpeedCap());
}

void MainWindow::restoreSettings() {
  QSettings settings;
  restoreGeometry(settings.value("window/geometry").toByteArray());
  // A layout saved by a build with other docks is not restored (the version differs).
  restoreState(settings.value("window/state").toByteArray(), kDockStateVersion);
  m_robot->setPackagePaths(settings.value("robot/package_paths").toStringList());
  if (settings.contains("headset/address"))
    m_connections->headsetAddressEdit()->setText(settings.value("headset/address").toString());
  if (settings.contains("headset/port"))
    m_connections->headsetPortBox()->setValue(settings.value("headset/port").toInt());
  // A raised cap (or "off") lasts for the session it was raised in, never into the next start.
  if (settings.contains("guidance/tcp_speed_cap_mps")) {
    const double saved = settings.value("guidance/tcp_speed_cap_mps").toDouble();
    const double cap = restoredTcpSpeedCap(saved);
    m_controller.robot().setTcpSpeedCap(cap);
    if (cap != saved)
      m_controller.log(SessionController::Info,
                       tr("The TCP speed cap starts at %1 mm/s: a raised cap or no cap lasts "
                          "for the session it was set in only.")
                           .arg(QLocale().toString(cap * 1000.0, 'f', 0)));
  }
}

void MainWindow::closeEvent(QCloseEvent* event) {
  if (!m_trajectories->confirmClose()) {  // unsaved trajectories: the user cancelled
    event->ignore();
    return;
  }
  saveSettings();
  m_controller.stop();
  m_headset->stop();
  event->accept();
}

}  // namespace hg
