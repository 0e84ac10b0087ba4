#pragma once
/// The HandGuide main window, kept thin: a central 3D viewport, the dock panels (Robot,
/// Guidance, Registration, Trajectories, Connections, Log), menus, toolbars with an always
/// visible Stop, a status bar (showing the session's and the headset server's warnings and
/// errors), and QSettings persistence. The panels own their logic through
/// the SessionController.

#include <QMainWindow>

class QDockWidget;
class QLabel;
class QMenu;

namespace hg {

class ConnectionsPanel;
class GuidancePanel;
class HeadsetServerAdapter;
class LogPanel;
class RobotPanel;
class SessionController;
class TrajectoriesPanel;
class ViewportWidget;

struct MainWindowOptions {
  bool use_settings = true;  ///< restore and save geometry, docks, recent files (QSettings)
};

class MainWindow : public QMainWindow {
  Q_OBJECT

 public:
  explicit MainWindow(SessionController& controller, const MainWindowOptions& options = {},
                      QWidget* parent = nullptr);
  ~MainWindow() override;

  /// The 3D view; nullptr on platforms without OpenGL widgets (see ViewportWidget).
  ViewportWidget* viewport() const { return m_viewport; }
  RobotPanel* robotPanel() const { return m_robot; }
  GuidancePanel* guidancePanel() const { return m_guidance; }
  LogPanel* logPanel() const { return m_log; }
  ConnectionsPanel* connectionsPanel() const { return m_connections; }
  TrajectoriesPanel* trajectoriesPanel() const { return m_trajectories; }
  /// The headset server the Connections panel starts and stops.
  HeadsetServerAdapter* headset() const { return m_headset; }
  /// Halts all motion at once (Esc, the toolbar's Stop button).
  QAction* stopAction() const { return m_stop; }
  QAction* collisionAction() const { return m_collision_action; }

  /// Loads a model (adds it to the recent models).
  bool openModel(const QString& file);
  /// Loads a scan (adds it to the recent scans).
  bool openScan(const QString& file);
  /// Writes the workstation to a cell file (core/cell/FORMAT.md); the trajectories go beside it
  /// in CELL.trajectories/ and the cell refers to them. False (and logged) on failure.
  bool saveCell(const QString& file);
  /// Restores a cell file: model, robot link, placement, scan, headset settings, trajectories.
  bool openCell(const QString& file);
  /// The cell file last saved or opened; empty when none.
  const QString& cellFile() const { return m_cell_file; }
  /// Permanent status-bar note about the scan (e.g. that the demo scan is missing).
  void setScanStatus(const QString& text);
  /// The window as shown, the 3D view's OpenGL content included.
  QImage screenshot();

 protected:
  void closeEvent(QCloseEvent* event) override;

 private:
  void createActions();
  void createDocks();
  /// The default layout's split: the tabbed panels take kPanelShare of the width, or up to
  /// kMaxPanelShare when their tab titles need more, the 3D view the rest; the log a strip below.
  void applyDefaultDockSizes();
  /// The width the tabbed panels' tab bar needs to show every title whole, px.
  int panelTabsWidth() const;
  /// The available area of the window's screen (QScreen::availableGeometry).
  QRect availableArea() const;
  /// Shrinks (and moves) the window into availableArea().
  void fitToScreen();
  void updateStatus();
  void updateRecentMenus();
  void addRecent(const QString& key, const QString& file);
  void saveSettings();
  void restoreSettings();

  SessionController& m_controller;
  MainWindowOptions m_options;
  HeadsetServerAdapter* m_headset = nullptr;
  ViewportWidget* m_viewport = nullptr;
  RobotPanel* m_robot = nullptr;
  GuidancePanel* m_guidance = nullptr;
  ConnectionsPanel* m_connections = nullptr;
  LogPanel* m_log = nullptr;
  TrajectoriesPanel* m_trajectories = nullptr;
  QAction* m_stop = nullptr;
  QAction* m_collision_action = nullptr;  ///< Robot → Collision Checking
  QAction* m_push_pull = nullptr;
  QAction* m_ee_drag = nullptr;
  QMenu* m_recent_models = nullptr;
  QMenu* m_recent_scans = nullptr;
  QMenu* m_view_menu = nullptr;
  QDockWidget* m_panel_dock = nullptr;  ///< the first of the tabbed panels (Robot)
  QDockWidget* m_log_dock = nullptr;
  QLabel* m_link_label = nullptr;
  QLabel* m_mode_label = nullptr;
  QLabel* m_fps_label = nullptr;
  QLabel* m_scan_label = nullptr;
  QString m_scan_note;
  QString m_cell_file;
};

}  // namespace hg
