#pragma once
/// The central 3D view: the robot posed live, the spatial scan, a floor grid and axes, the seed
/// cube with its gizmo, active zones, the held link, the hand point with its tracer and the
/// end-effector sphere. Mouse: left on the robot or a handle grabs (teleoperation), left
/// elsewhere orbits, right or middle (or shift+left) pans, the wheel zooms towards the pointer
/// (mouseHelp(), the view's status tip). The view frames the robot when a model opens.
/// It draws into a native OpenGL window (ViewportSurface) that fills it, only when what it
/// shows changed. On software rasterisers a moving view (the camera moving from frame to frame,
/// something dragged) draws half of the scan's points and the robot's coarse meshes; the frame
/// after the view rests, grabFramebuffer() and the screenshots draw everything in full.

#include <Eigen/Geometry>
#include <QElapsedTimer>
#include <QImage>
#include <QSurfaceFormat>
#include <QTimer>
#include <QWidget>
#include <memory>
#include <vector>

#include "widgets/viewport/camera.hpp"
#include "widgets/viewport/mouse_teleop.hpp"
#include "widgets/viewport/overlay.hpp"
#include "widgets/viewport/text_box.hpp"

class QOpenGLContext;
class QOpenGLTextureBlitter;
class QWindow;

namespace hg {

class HeadsetServerAdapter;
class SceneRenderer;
class SessionController;
class ViewportSurface;

/// What the viewport draws besides the robot.
struct ViewportDisplay {
  bool grid = true;
  bool scan = true;
  bool zones = false;
  bool seed = true;
  bool tracer = true;
  bool robot = true;
};

class ViewportWidget : public QWidget {
  Q_OBJECT

 public:
  explicit ViewportWidget(SessionController& controller, QWidget* parent = nullptr);
  ~ViewportWidget() override;

  /// False on platforms without OpenGL windows in widgets (Qt 6.4's offscreen, minimal,
  /// linuxfb, vnc): there the window uses a placeholder.
  static bool platformSupported();
  /// What the view asks of OpenGL: 3.3 core (GLES 3), depth, 4× multisampling but on software
  /// rasterisers (which pay per sample).
  static QSurfaceFormat surfaceFormat();

  OrbitCamera& camera() { return m_camera; }
  const OrbitCamera& camera() const { return m_camera; }
  MouseTeleop& teleop() { return m_teleop; }
  const ViewportDisplay& display() const { return m_display; }
  void setDisplay(const ViewportDisplay& display);
  /// Draws the connected headsets' hands as tracers (null: none). Must outlive the view.
  void setHeadset(const HeadsetServerAdapter* headset);

  /// Previews trajectory waypoints (joint space): translucent ghost robots (at most kMaxGhosts,
  /// spread evenly, first and last included) and the TCP path through all of them. Empty: none.
  void setTrajectoryPreview(const std::vector<Eigen::VectorXd>& joints);
  /// The previewed TCP path (world frame) and the ghosts' poses, as drawn.
  const std::vector<Eigen::Vector3d>& previewPath() const { return m_preview_path; }
  std::size_t previewGhosts() const { return m_ghosts.size(); }
  /// Where the grid lies: the scan's floor when it has one, else the world xy plane.
  Eigen::Isometry3d T_world_grid() const;
  /// The next-step hint shown over the view.
  QString hintText() const;
  /// The clearance line shown under the view while the closest pair is drawn (empty: none).
  QString clearanceText() const;
  /// The closest pair's clearance and the margin its stop used, when it is within `show_m`:
  /// "Clearance 3.1 cm (margin 2.0 + 0.8 cm registration)" against a scan placed by a
  /// registration with a bound (PairClearance::bound_m), "Clearance 3.1 cm (margin 2.0 cm)"
  /// otherwise; empty without a pair or beyond `show_m`.
  static QString clearanceLine(const PairClearance* closest, double show_m = 0.15);

  static constexpr int kMaxGhosts = 8;

  /// Frames the robot, and the scan with the seed once the robot is placed in it.
  void fitView();
  /// The one-line mouse help the status bar shows over the view.
  static QString mouseHelp();
  void setViewPreset(ViewPreset preset);
  /// Takes a saved camera (a cell's view) instead of framing the scene at the next frame.
  void restoreCamera(const Eigen::Vector3d& target, double distance_m, double yaw_rad,
                     double pitch_rad);
  /// The robot frame (link) under a widget pixel, or -1.
  int pickFrameAt(const QPointF& pos) const;
  /// The renderer's GL version and device; empty before the first frame or without GL.
  QString glDescription() const;
  /// True on a software rasteriser (see SceneRenderer::software()).
  bool softwareRendering() const;
  /// False when no OpenGL context could be made (e.g. no display at all).
  bool glAvailable() const { return m_gl_ok; }
  /// The view's context; null before it was first shown.
  QOpenGLContext* context() const;
  /// The native window the view draws into, over all of it: the window system's input reaches
  /// the view through it.
  QWindow* surface() const;
  /// Draws a frame into an opaque image (device pixels, the view's devicePixelRatio), its text
  /// boxes over it, as the screen shows it; a null image before the view was shown or without
  /// OpenGL.
  QImage grabFramebuffer();
  /// Draws a frame and shows it at once, without waiting for the event loop (benchmarks);
  /// false when the view is not on screen.
  bool renderNow();
  /// Asks for a frame at the next update of the window (what update() is for a widget).
  void requestFrame();

  /// The GL side, for the surface that shows the view (ViewportSurface, or a benchmark's
  /// QOpenGLWidget), each with that surface's context current: initializeGl() once, then
  /// drawFrame() per frame into `framebuffer` (`size` in widget pixels, `dpr` device pixels
  /// per widget pixel; `full_detail`: never the moving view's reduced frame), releaseGl() before
  /// the context goes.
  void initializeGl();
  void drawFrame(unsigned framebuffer, QSize size, qreal dpr, bool full_detail = false);
  void releaseGl();
  /// Records that OpenGL is unavailable and says why (glUnavailable).
  void reportGlUnavailable(const QString& reason);

  /// glFinish() after each frame so lastFrameMs() measures the whole GL work (benchmarks).
  void setMeasureFrames(bool on) { m_measure = on; }
  double lastFrameMs() const { return m_last_frame_ms; }
  /// Whether a moving view draws a reduced frame (on software rasterisers; on by default):
  /// kMovingPointShare of the scan's points (of its budget), a uniform subsample, and the robot's
  /// coarse meshes (SceneRenderer::kCoarseRobotShare of each link's triangles). The view moves
  /// while the camera changes on frames less than kMotionWindowS apart, or while a drag moves
  /// something; kRestMs after its last reduced frame it draws a full one.
  void setReduceWhileMoving(bool on) { m_reduce_while_moving = on; }
  /// True when the last frame was a moving view's reduced one.
  bool lastFrameReduced() const { return m_last_reduced; }
  static constexpr float kMovingPointShare = 0.5f;
  static constexpr double kMotionWindowS = 0.25;
  static constexpr int kRestMs = 150;
  /// Scan triangles as drawn (the level of detail on software renderers); 0 before a frame.
  std::size_t scanTrianglesDrawn() const;
  /// Scan points as drawn (the point budget on software renderers); 0 for a mesh or no scan.
  std::size_t scanPointsDrawn() const;
  /// The robot's triangles as uploaded, and as drawn in the last frame (fewer while it moves).
  std::size_t robotTriangles() const;
  std::size_t robotTrianglesDrawn() const;
  double framesPerSecond() const { return m_fps; }
  /// Frames drawn since the view was made. The view draws only when what it shows changed
  /// (the robot, the camera, the hand tracer, the collision check's closest pair, a setting).
  std::size_t framesDrawn() const { return m_frames_drawn; }

 signals:
  void framesPerSecondChanged(double fps);
  void glUnavailable(const QString& reason);

 protected:
  void resizeEvent(QResizeEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;

 private:
  /// Everything but the robot and the scan; `closest`: the collision check's closest pair (null
  /// when checking is off), drawn against `slow_down_m`.
  void buildOverlay(Overlay& overlay, const PairClearance* closest, double slow_down_m);
  /// What a poll can change in the picture, flattened into `key` (the measured joints, the held
  /// frame, the tracer's points in its window, the closest pair): a poll redraws only when it
  /// differs from the drawn frame's.
  void sceneKey(std::vector<double>& key) const;
  void updateHint();
  /// The pointer's shape over the view (the native window's, which covers the widget).
  void setViewCursor(Qt::CursorShape shape);
  double now() const;
  Ray rayAt(const QPointF& pos) const;
  /// What fitView() frames (world frame).
  Eigen::AlignedBox3d framedBox() const;

  SessionController& m_controller;
  const HeadsetServerAdapter* m_headset = nullptr;
  std::unique_ptr<SceneRenderer> m_renderer;
  std::unique_ptr<Overlay> m_overlay;
  std::unique_ptr<QOpenGLTextureBlitter> m_blitter;  ///< draws the text boxes
  QTimer m_rest_timer;                               ///< a full frame once the view rests
  ViewportSurface* m_surface = nullptr;              ///< owned by m_container
  QWidget* m_container = nullptr;
  OrbitCamera m_camera;
  MouseTeleop m_teleop;
  ViewportDisplay m_display;
  bool m_robot_dirty = true, m_scan_dirty = true, m_gl_ok = true;
  bool m_fit_pending = true;  ///< frame the scene at the next frame (a model opened)
  enum class Drag { None, Orbit, Pan, Teleop } m_drag = Drag::None;
  QPointF m_last_pos;
  int m_hover_frame = -1;
  QElapsedTimer m_clock;
  bool m_measure = false;
  bool m_reduce_while_moving = true, m_last_reduced = false;
  bool m_drag_moved = false;      ///< a drag moved the pointer since the last frame
  double m_last_change_s = -1e9;  ///< when a frame last showed a camera change or a drag
  Eigen::Matrix4d m_drawn_view = Eigen::Matrix4d::Zero(), m_drawn_projection = m_drawn_view;
  double m_last_frame_ms = 0.0, m_fps = 0.0;
  int m_frames_in_window = 0;
  double m_window_start_s = 0.0;
  std::vector<std::vector<Eigen::Isometry3d>> m_ghosts;  ///< per ghost, every frame (base)
  std::vector<FrameTint> m_tints;  ///< the closest pair's links while they slow or stop motion
  std::vector<Eigen::Vector3d> m_preview_path;  ///< TCP positions, world
  TextBox m_hint{460};                          ///< top left
  TextBox m_clearance;  ///< clearanceLine() of the closest pair, bottom left
  std::size_t m_frames_drawn = 0;
  std::vector<double> m_drawn_key, m_poll_key;  ///< sceneKey() of the last frame, of the poll
  std::vector<LineVertex> m_grid_lines;         ///< the grid at m_T_world_grid (world)
  Eigen::Isometry3d m_T_world_grid = Eigen::Isometry3d::Identity();
  std::vector<Eigen::Vector3d> m_trace_world;  ///< the tracer's points, reused every frame
};

}  // namespace hg
