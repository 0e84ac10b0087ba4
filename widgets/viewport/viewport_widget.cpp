#include "widgets/viewport/viewport_widget.hpp"

#include <QGuiApplication>
#include <QMouseEvent>
#include <QOpenGLContext>
#include <QOpenGLFramebufferObject>
#include <QOpenGLFunctions>
#include <QOpenGLTextureBlitter>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>
#include <optional>

#include "bridge/headset_server_adapter.hpp"
#include "bridge/number_format.hpp"
#include "bridge/scan_floor.hpp"
#include "bridge/session_controller.hpp"
#include "core/collision/collision_monitor.hpp"
#include "core/kinematics/kinematic_model.hpp"
#include "widgets/viewport/overlay.hpp"
#include "widgets/viewport/scene_renderer.hpp"
#include "widgets/viewport/viewport_surface.hpp"

namespace hg {
namespace {

const Eigen::Vector4f kAxisColor[3] = {
    {0.9f, 0.25f, 0.25f, 1.0f}, {0.25f, 0.8f, 0.3f, 1.0f}, {0.3f, 0.5f, 1.0f, 1.0f}};
const Eigen::Vector4f kActive{1.0f, 0.86f, 0.1f, 1.0f};
const Eigen::Vector4f kSeedColor{0.3f, 0.9f, 0.95f, 1.0f};
const Eigen::Vector4f kHandColor{0.2f, 0.95f, 1.0f, 1.0f};
const Eigen::Vector4f kLeftHandColor{0.95f, 0.35f, 0.9f, 1.0f};
const Eigen::Vector4f kRightHandColor{0.4f, 1.0f, 0.45f, 1.0f};

bool isEeGrab(Grab g) {
  return g == Grab::EeTranslate || g == Grab::EeRotateX || g == Grab::EeRotateY ||
         g == Grab::EeRotateZ;
}

}  // namespace

ViewportWidget::ViewportWidget(SessionController& controller, QWidget* parent)
    : QWidget(parent),
      m_controller(controller),
      m_renderer(std::make_unique<SceneRenderer>()),
      m_overlay(std::make_unique<Overlay>()),
      m_blitter(std::make_unique<QOpenGLTextureBlitter>()),
      m_teleop(controller) {
  m_surface = new ViewportSurface(*this, surfaceFormat());
  m_container = QWidget::createWindowContainer(m_surface, this);
  m_container->setObjectName("viewport_surface");
  m_container->setFocusPolicy(Qt::NoFocus);
  setMinimumSize(320, 240);
  setFocusPolicy(Qt::StrongFocus);
  setMouseTracking(true);
  // The mouse help, in the main window's status bar while the pointer is over the view.
  setStatusTip(mouseHelp());
  m_clock.start();
  m_rest_timer.setSingleShot(true);
  m_rest_timer.setInterval(kRestMs);
  connect(&m_rest_timer, &QTimer::timeout, this, &ViewportWidget::requestFrame);
  connect(&controller, &SessionController::modelChanged, this, [this] {
    m_robot_dirty = true;
    m_fit_pending = true;  // a model (or a cell) just opened: frame it at the next frame
    requestFrame();
  });
  connect(&controller.scans(), &ScanAdapter::scanChanged, this, [this] {
    m_scan_dirty = true;
    requestFrame();
  });
  // The session polls at 60 Hz; a poll that changed nothing on screen draws no frame.
  connect(&controller, &SessionController::stateUpdated, this, [this] {
    if (m_drag == Drag::Teleop) m_teleop.tick(now());
    sceneKey(m_poll_key);
    if (m_drag == Drag::Teleop || m_poll_key != m_drawn_key) requestFrame();
  });
  for (auto signal : {&SessionController::modeChanged, &SessionController::stopped})
    connect(&controller, signal, this, &ViewportWidget::requestFrame);
  for (auto signal : {&PlacementAdapter::placementChanged, &PlacementAdapter::seedChanged})
    connect(&controller.placement(), signal, this, &ViewportWidget::requestFrame);
  // Stop ends any grab at once (the button may still be down); so does a model change.
  for (auto signal : {&SessionController::stopped, &SessionController::aboutToChangeModel})
    connect(&controller, signal, this, [this] {
      if (m_drag == Drag::Teleop) m_teleop.release();
      m_drag = Drag::None;
    });
  connect(&controller, &SessionController::aboutToChangeModel, this,
          [this] { setTrajectoryPreview({}); });
  // What to do next, in the corner of the view.
  connect(&controller.scans(), &ScanAdapter::scanChanged, this, &ViewportWidget::updateHint);
  connect(&controller.placement(), &PlacementAdapter::placementChanged, this,
          &ViewportWidget::updateHint);
  connect(&controller, &SessionController::modelChanged, this, &ViewportWidget::updateHint);
  updateHint();
}

std::size_t ViewportWidget::scanTrianglesDrawn() const { return m_renderer->scanTrianglesDrawn(); }

std::size_t ViewportWidget::scanPointsDrawn() const { return m_renderer->scanPointsDrawn(); }

std::size_t ViewportWidget::robotTrianglesDrawn() const {
  return m_renderer->robotTrianglesDrawn();
}

std::size_t ViewportWidget::robotTriangles() const { return m_renderer->robotTriangles(); }

QString ViewportWidget::hintText() const { return m_hint.text(); }

QString ViewportWidget::clearanceText() const { return m_clearance.text(); }

QString ViewportWidget::clearanceLine(const PairClearance* closest, double show_m) {
  if (!closest || !(closest->distance_m <= show_m)) return {};
  const QString distance = localNumber(100.0 * closest->distance_m, 1);
  const QString margin = localNumber(100.0 * (closest->stop_m - closest->bound_m), 1);
  if (closest->bound_m > 0.0)
    return tr("Clearance %1 cm (margin %2 + %3 cm registration)")
        .arg(distance, margin, localNumber(100.0 * closest->bound_m, 1));
  return tr("Clearance %1 cm (margin %2 cm)").arg(distance, margin);
}

QString ViewportWidget::mouseHelp() {
  return tr(
      "Left drag: rotate · Left drag on the robot or a handle: guide · Right, middle or "
      "Shift+left drag: pan · Wheel: zoom to the pointer");
}

void ViewportWidget::updateHint() {
  const Session* session = m_controller.session();
  QString text;
  if (!session)
    text = tr("Open a robot model (File → Open Model).");
  else if (m_controller.scans().scan().empty())
    text =
        tr("Next: open a scan of the cell (File → Open Scan) to register the robot to it, "
           "or drag a robot link to guide it with the mouse.");
  else if (session->placement().kind() == Placement::None)
    text =
        tr("The scan is in the headset's frame, the robot is not placed in it yet. Next: put "
           "the cyan seed cube on the robot base in the scan (drag it, or type it in the "
           "Registration panel), then press Register Robot to Scan.");
  else
    text =
        tr("The robot is referenced to the scan. Drag a link to guide it; record, edit and "
           "replay in the Trajectories panel.");
  m_hint.setText(text, font());
  requestFrame();
}

Eigen::Isometry3d ViewportWidget::T_world_grid() const {
  const auto& floor = m_controller.scans().floor();
  if (!floor || !m_display.scan || m_controller.scans().scan().empty())
    return Eigen::Isometry3d::Identity();
  return floorFrame(*floor, m_controller.placement().seed().position_m);
}

void ViewportWidget::setTrajectoryPreview(const std::vector<Eigen::VectorXd>& joints) {
  m_ghosts.clear();
  m_preview_path.clear();
  const Session* session = m_controller.session();
  if (session && !joints.empty()) {
    const KinematicModel& model = session->robot().kinematics();
    KinematicData data(model);
    const Eigen::Affine3d T_world_display = m_controller.placement().T_world_display();
    const std::size_t n = joints.size();
    const std::size_t ghosts = std::min<std::size_t>(n, kMaxGhosts);
    std::size_t next_ghost = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (joints[i].size() != model.dof()) continue;
      forwardKinematics(model, data, joints[i]);
      m_preview_path.push_back(T_world_display * data.T_base_link[model.tip_frame].translation());
      // Ghost k sits at index round(k·(n−1)/(ghosts−1)).
      const std::size_t at =
          ghosts <= 1 ? 0 : (next_ghost * (n - 1) + (ghosts - 1) / 2) / (ghosts - 1);
      if (next_ghost < ghosts && i == at) {
        m_ghosts.push_back(data.T_base_link);
        ++next_ghost;
      }
    }
  }
  requestFrame();
}

bool ViewportWidget::platformSupported() {
  static const QStringList without_gl_widgets = {"offscreen", "minimal", "linuxfb", "vnc"};
  return !without_gl_widgets.contains(QGuiApplication::platformName());
}

QSurfaceFormat ViewportWidget::surfaceFormat() {
  QSurfaceFormat format;
  if (QOpenGLContext::openGLModuleType() == QOpenGLContext::LibGLES) {
    format.setRenderableType(QSurfaceFormat::OpenGLES);
    format.setVersion(3, 0);
  } else {
    format.setVersion(3, 3);
    format.setProfile(QSurfaceFormat::CoreProfile);
  }
  format.setDepthBufferSize(24);
  // Software rasterisers (llvmpipe) pay per sample: a 4× multisampled 1920 × 1080 target costs
  // them a fourfold clear and a resolve every frame, so they get a single-sampled one.
  const bool software = platformSupported() && SceneRenderer::defaultContextIsSoftware();
  format.setSamples(software ? 0 : 4);
  return format;
}

ViewportWidget::~ViewportWidget() {
  // The surface (a child of the container) is still there: free the GL side in its context, and
  // delete the surface while the view it calls back is whole.
  m_surface->releaseGl();
  delete m_container;
}

QOpenGLContext* ViewportWidget::context() const { return m_surface->context(); }

QWindow* ViewportWidget::surface() const { return m_surface; }

void ViewportWidget::requestFrame() { m_surface->requestUpdate(); }

bool ViewportWidget::renderNow() { return m_surface->renderNow(); }

void ViewportWidget::reportGlUnavailable(const QString& reason) {
  m_gl_ok = false;
  emit glUnavailable(reason);
}

QImage ViewportWidget::grabFramebuffer() {
  if (!m_surface->makeCurrent()) return {};
  const qreal dpr = m_surface->devicePixelRatio();
  QOpenGLFramebufferObjectFormat format;
  format.setAttachment(QOpenGLFramebufferObject::CombinedDepthStencil);
  QOpenGLFramebufferObject target(
      QSize(static_cast<int>(width() * dpr), static_cast<int>(height() * dpr)), format);
  drawFrame(target.handle(), size(), dpr, true);
  // The window shows the colour channels alone; where translucent parts (the text boxes, the
  // tool's sphere, ghosts) left alpha below one, the image's (premultiplied) pixels are taken
  // as opaque, as on screen.
  QImage image = target.toImage();
  for (int y = 0; y < image.height(); ++y) {
    auto* line = reinterpret_cast<QRgb*>(image.scanLine(y));
    for (int x = 0; x < image.width(); ++x) line[x] |= 0xff000000u;
  }
  image.reinterpretAsFormat(QImage::Format_RGB32);
  image.setDevicePixelRatio(dpr);
  m_surface->doneCurrent();
  return image;
}

void ViewportWidget::resizeEvent(QResizeEvent* event) {
  QWidget::resizeEvent(event);
  m_container->setGeometry(rect());
}

void ViewportWidget::setViewCursor(Qt::CursorShape shape) {
  setCursor(shape);
  m_surface->setCursor(shape);
}

void ViewportWidget::setHeadset(const HeadsetServerAdapter* headset) {
  if (m_headset) disconnect(m_headset, nullptr, this, nullptr);
  m_headset = headset;
  if (m_headset)
    connect(m_headset, &HeadsetServerAdapter::handsChanged, this, &ViewportWidget::requestFrame);
  requestFrame();
}

void ViewportWidget::setDisplay(const ViewportDisplay& display) {
  m_display = display;
  requestFrame();
}

double ViewportWidget::now() const { return static_cast<double>(m_clock.nsecsElapsed()) * 1e-9; }

Ray ViewportWidget::rayAt(const QPointF& pos) const {
  return m_camera.rayThrough(pos.x(), pos.y());
}

void ViewportWidget::fitView() {
  m_fit_pending = false;
  const Eigen::AlignedBox3d box = framedBox();
  m_camera.fit(box.center(), 0.5 * box.diagonal().norm());
  requestFrame();
}

Eigen::AlignedBox3d ViewportWidget::framedBox() const {
  Eigen::AlignedBox3d box;
  const Session* session = m_controller.session();
  // The scan (and the seed in it) only once the robot is placed in it: until then the scan
  // lies in the headset's frame, often metres from the robot, and would shrink it to a dot.
  const bool placed = session && session->placement().kind() != Placement::None;
  if (placed || !session) box.extend(m_controller.placement().seed().position_m);
  if (session) {
    const auto& poses = m_controller.measuredPoses();
    const Eigen::Affine3d T_world_display = m_controller.placement().T_world_display();
    for (const Link& link : session->robot().model().links) {
      const int frame = session->robot().kinematics().frameIndex(link.name);
      if (frame < 0 || frame >= static_cast<int>(poses.size())) continue;
      for (const LinkGeometry& g : link.visuals) {
        const Eigen::Affine3d T = T_world_display * poses[frame] * g.T_link_geometry;
        for (const auto& v : g.mesh.vertices) box.extend(T * v.cast<double>());
      }
    }
  }
  if (placed && m_display.scan && !m_controller.scans().scan().empty())
    for (const auto& p : m_controller.scans().scan().points) box.extend(p.cast<double>());
  if (box.isEmpty()) box.extend(Eigen::Vector3d::Zero());
  return box;
}

void ViewportWidget::setViewPreset(ViewPreset preset) {
  m_camera.setPreset(preset);
  requestFrame();
}

void ViewportWidget::restoreCamera(const Eigen::Vector3d& target, double distance_m, double yaw_rad,
                                   double pitch_rad) {
  m_camera.setView(target, distance_m, yaw_rad, pitch_rad);
  m_fit_pending = false;
  requestFrame();
}

int ViewportWidget::pickFrameAt(const QPointF& pos) const {
  int frame = -1;
  Eigen::Vector3d point;
  const Grab grab = m_teleop.hitTest(rayAt(pos), frame, point);
  return grab == Grab::Link ? frame : -1;
}

QString ViewportWidget::glDescription() const {
  return QString::fromStdString(m_renderer->description());
}

bool ViewportWidget::softwareRendering() const { return m_renderer->software(); }

void ViewportWidget::initializeGl() {
  std::string error;
  m_gl_ok = m_renderer->initialize(error);
  m_robot_dirty = m_scan_dirty = true;
  if (!m_gl_ok) {
    reportGlUnavailable(QString::fromStdString(error));
    return;
  }
  m_blitter->create();
}

void ViewportWidget::releaseGl() {
  m_renderer->destroy();
  if (m_blitter->isCreated()) m_blitter->destroy();
  m_hint.releaseGl();
  m_clearance.releaseGl();
}

void ViewportWidget::drawFrame(unsigned framebuffer, QSize size, qreal dpr, bool full_detail) {
  const double start = now();
  QOpenGLFunctions* gl = QOpenGLContext::currentContext()->functions();
  m_camera.setViewport(size.width(), size.height());
  if (m_fit_pending) fitView();  // on open, at the view's real size
  const Session* session = m_controller.session();
  if (m_robot_dirty && m_renderer->initialized()) {
    if (session)
      m_renderer->setRobot(session->robot().model(), session->robot().kinematics());
    else
      m_renderer->clearRobot();
    m_robot_dirty = false;
  }
  if (m_scan_dirty && m_renderer->initialized()) {
    m_renderer->setScan(m_controller.scans().scan());
    m_scan_dirty = false;
  }
  // The collision check's latest report, read once for the closest pair's line and its links.
  std::optional<ClearanceReport> clearance;
  double slow_down_m = 0.0;
  m_tints.clear();
  if (const CollisionMonitor* monitor = session ? session->guard().collision() : nullptr;
      monitor && session->guard().collisionEnabled()) {
    const CollisionWorld& world = monitor->world();
    clearance = monitor->latest();
    slow_down_m = world.settings().clearance.slow_down_m;
    m_tints = clearanceTints(
        clearance->closest(),
        [&world](int object) {
          return object < world.linkObjects() ? world.linkFrame(object) : -1;
        },
        slow_down_m);
  }
  m_overlay->clear();
  buildOverlay(*m_overlay, clearance ? clearance->closest() : nullptr, slow_down_m);
  m_clearance.setText(clearanceLine(clearance ? clearance->closest() : nullptr), font());
  RenderInput input;
  input.view = m_camera.view();
  input.projection = m_camera.projection();
  input.width_px = static_cast<int>(size.width() * dpr);
  input.height_px = static_cast<int>(size.height() * dpr);
  if (session && m_display.robot) input.T_base_link = &m_controller.measuredPoses();
  input.T_world_display = m_controller.placement().T_world_display();
  input.highlight_frame = m_teleop.heldFrame();
  if (input.highlight_frame < 0 && session) input.highlight_frame = session->guidance().heldFrame();
  input.hover_frame = m_drag == Drag::None ? m_hover_frame : -1;
  input.tints = &m_tints;
  input.show_scan = m_display.scan;
  input.overlay = m_overlay.get();
  input.ghosts = &m_ghosts;
  const QSize size_px(input.width_px, input.height_px);
  // A moving view (the camera changed since the last frame and shortly before it, or a drag
  // moved something) draws fewer of the scan's points and the robot's coarse meshes; a full
  // frame follows once it rests.
  const bool changed =
      m_drag_moved || input.view != m_drawn_view || input.projection != m_drawn_projection;
  const bool moving = changed && start - m_last_change_s < kMotionWindowS;
  if (changed) m_last_change_s = start;
  m_last_reduced = !full_detail && m_reduce_while_moving && moving && m_renderer->software();
  if (!full_detail) m_drag_moved = false;
  if (m_last_reduced) {
    input.point_share = kMovingPointShare;
    input.coarse_robot = true;
    m_rest_timer.start();
  }
  gl->glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
  m_renderer->render(input);
  m_drawn_view = input.view;
  m_drawn_projection = input.projection;
  if (m_renderer->initialized()) {
    m_hint.draw(*m_blitter, QPoint(8, 8), size_px, dpr);
    m_clearance.draw(*m_blitter, QPoint(8, size.height() - m_clearance.size().height() - 8),
                     size_px, dpr);
  }
  sceneKey(m_drawn_key);
  ++m_frames_drawn;
  if (m_measure) gl->glFinish();
  m_last_frame_ms = (now() - start) * 1e3;
  ++m_frames_in_window;
  const double t = now();
  if (t - m_window_start_s >= 1.0) {
    m_fps = m_frames_in_window / (t - m_window_start_s);
    m_frames_in_window = 0;
    m_window_start_s = t;
    emit framesPerSecondChanged(m_fps);
  }
}

void ViewportWidget::sceneKey(std::vector<double>& key) const {
  key.clear();
  const Session* session = m_controller.session();
  if (!session) return;
  // Joints in whole µrad (a µm at a metre, far below a pixel): a robot settling towards its
  // target by ever smaller steps stops drawing once the steps are invisible.
  for (const double q : m_controller.measuredJoints()) key.push_back(std::round(q * 1e6));
  key.push_back(session->guidance().heldFrame());
  // The tracer shows the last 2 s of hand points: it changes as points come and expire.
  const auto& trace = m_controller.handTrace();
  if (m_display.tracer && !trace.empty()) {
    const double t_now = std::max(trace.back().time_s, now());
    const auto in_window = std::count_if(trace.begin(), trace.end(),
                                         [&](const auto& p) { return t_now - p.time_s <= 2.0; });
    key.push_back(static_cast<double>(in_window));
    key.push_back(trace.back().time_s);
  }
  if (const CollisionMonitor* monitor = session->guard().collision();
      monitor && session->guard().collisionEnabled()) {
    const ClearanceReport report = monitor->latest();
    if (const PairClearance* closest = report.closest()) {
      key.push_back(closest->distance_m);
      key.insert(key.end(), closest->point_a.data(), closest->point_a.data() + 3);
      key.insert(key.end(), closest->point_b.data(), closest->point_b.data() + 3);
    }
  }
}

void ViewportWidget::buildOverlay(Overlay& overlay, const PairClearance* closest,
                                  double slow_down_m) {
  if (m_display.grid) {
    // The grid lies on the scan's floor when there is one (the scan's own frame is the
    // headset's, often below the world origin); the axes stay at the world origin. Its lines
    // are rebuilt only when the floor moves.
    const Eigen::Isometry3d T_grid = T_world_grid();
    if (m_grid_lines.empty() || T_grid.matrix() != m_T_world_grid.matrix()) {
      Overlay grid;
      addGrid(grid, 3.0, 0.1);
      const Eigen::Isometry3f T = T_grid.cast<float>();
      for (LineVertex& v : grid.lines) v.position = T * v.position;
      m_grid_lines = std::move(grid.lines);
      m_T_world_grid = T_grid;
    }
    overlay.lines.insert(overlay.lines.end(), m_grid_lines.begin(), m_grid_lines.end());
    addAxes(overlay, Eigen::Isometry3d::Identity(), 0.25);
  }
  const Eigen::Vector4f path_color(1.0f, 0.6f, 0.15f, 1.0f);
  for (std::size_t i = 1; i < m_preview_path.size(); ++i)
    overlay.line(m_preview_path[i - 1], m_preview_path[i], path_color, true);
  if (!m_preview_path.empty()) overlay.sphere(m_preview_path.front(), 0.012, path_color);
  const HandleLayout handles = m_teleop.layout();
  const Grab active = m_teleop.active();
  if (m_display.seed) {
    const Eigen::Isometry3d& T_seed = handles.T_world_seed;
    Eigen::Affine3d T_cube(T_seed.matrix());
    T_cube.translate(Eigen::Vector3d(0, 0, handles.seed_cube_m / 2));
    // The cube and its z axis show through the robot base it is meant to sit on.
    const std::size_t cube_start = overlay.lines.size();
    addWireBox(overlay, T_cube, Eigen::Vector3d::Constant(handles.seed_cube_m), kSeedColor);
    overlay.lines_on_top.insert(overlay.lines_on_top.end(), overlay.lines.begin() + cube_start,
                                overlay.lines.end());
    overlay.lines.resize(cube_start);
    overlay.line(T_seed.translation(),
                 T_seed.translation() + T_seed.linear().col(2) * handles.seed_arrow_m,
                 {0.3f, 0.5f, 1.0f, 0.9f}, true);
    Eigen::Affine3d T_fill = T_cube * Eigen::Scaling(handles.seed_cube_m);
    overlay.box(T_fill, {kSeedColor[0], kSeedColor[1], kSeedColor[2], 0.12f});
    const Grab axes[3] = {Grab::SeedTranslateX, Grab::SeedTranslateY, Grab::SeedTranslateZ};
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d o = T_seed.translation();
      overlay.arrow(o + T_seed.linear().col(k) * handles.seed_arrow_m * 0.5,
                    o + T_seed.linear().col(k) * handles.seed_arrow_m, 0.006,
                    active == axes[k] ? kActive : kAxisColor[k]);
    }
    overlay.ring(T_seed.translation(), Eigen::Vector3d::UnitZ(), handles.seed_ring_m,
                 active == Grab::SeedRotate ? kActive : Eigen::Vector4f(0.3f, 0.9f, 0.95f, 0.8f));
  }
  const Session* session = m_controller.session();
  if (!session) return;
  const auto& poses = session->guidance().kinematics().T_base_link;
  const Eigen::Affine3d T_world_display = m_controller.placement().T_world_display();
  if (m_display.zones) {
    const ActiveZones& zones = session->guidance().zones();
    const int held = m_teleop.heldFrame();
    for (const ConvexZone& zone : zones.zones()) {
      if (zone.frame < 0 || zone.frame >= static_cast<int>(poses.size())) continue;
      addHullWireframe(overlay, zone.hull, zone.centroid, zones.zoneFactor(),
                       T_world_display * poses[zone.frame],
                       zone.frame == held ? kActive : Eigen::Vector4f(0.35f, 0.85f, 1.0f, 1.0f));
    }
  }
  // The closest pair of the collision check (scene or self), coloured by what it does to motion.
  addClearanceLine(overlay, closest, T_world_display, slow_down_m);
  // The end-effector sphere; its rotation rings in end-effector mode.
  const Eigen::Vector3d c = handles.T_world_tool.translation();
  const bool ee_mode = m_controller.mode() == GuidanceMode::EndEffectorDrag;
  overlay.sphere(c, handles.sphere_radius_m,
                 active == Grab::EeTranslate ? Eigen::Vector4f(1.0f, 0.86f, 0.1f, 0.5f)
                 : ee_mode                   ? Eigen::Vector4f(0.35f, 0.75f, 1.0f, 0.4f)
                                             : Eigen::Vector4f(0.8f, 0.8f, 0.85f, 0.22f));
  if (ee_mode) {
    const Grab rings[3] = {Grab::EeRotateX, Grab::EeRotateY, Grab::EeRotateZ};
    for (int k = 0; k < 3; ++k)
      overlay.ring(c, Eigen::Vector3d::Unit(k), handles.ring_radius_m,
                   active == rings[k] ? kActive : kAxisColor[k]);
  }
  if (isEeGrab(active))
    addAxes(overlay, m_teleop.eeTarget(), 0.12 * m_controller.placement().displayScale());
  // The hand point and a fading tracer of recent hand motion, with an arrow for its direction.
  if (!m_display.tracer) return;
  const auto& trace = m_controller.handTrace();
  const double t_now = trace.empty() ? 0.0 : std::max(trace.back().time_s, now());
  const double window_s = 2.0;
  const Eigen::Vector3d* previous = nullptr;
  std::vector<Eigen::Vector3d>& world = m_trace_world;
  world.clear();
  for (const HandTracePoint& p : trace) {
    if (t_now - p.time_s > window_s) continue;
    world.push_back(T_world_display * p.position_base);
  }
  for (std::size_t i = 0; i < world.size(); ++i) {
    const float age = static_cast<float>(i + 1) / static_cast<float>(world.size());
    if (previous) overlay.line(*previous, world[i], {0.2f, 0.95f, 1.0f, 0.15f + 0.85f * age}, true);
    previous = &world[i];
  }
  if (world.size() >= 2) {
    const Eigen::Vector3d tip = world.back();
    const Eigen::Vector3d tail = world[world.size() >= 8 ? world.size() - 8 : 0];
    if ((tip - tail).norm() > 1e-3) overlay.arrow(tail, tip, 0.003, kHandColor);
  }
  if (m_teleop.heldFrame() >= 0) overlay.sphere(m_teleop.handPoint(), 0.012, kHandColor);
  // The headsets' hands (world frame, as the headset sees them): a trail and the latest point.
  if (!m_headset) return;
  for (const HeadsetHandTrace& trace : m_headset->handTraces()) {
    const Eigen::Vector4f color =
        trace.hand == headset::Hand::Left ? kLeftHandColor : kRightHandColor;
    const auto& points = trace.points_world;
    for (std::size_t i = 1; i < points.size(); ++i) {
      const float age = static_cast<float>(i + 1) / static_cast<float>(points.size());
      overlay.line(points[i - 1], points[i], {color.x(), color.y(), color.z(), 0.15f + 0.85f * age},
                   true);
    }
    if (!points.empty()) overlay.sphere(points.back(), 0.015, color);
  }
}

void ViewportWidget::mousePressEvent(QMouseEvent* event) {
  m_last_pos = event->position();
  const bool pan = event->button() == Qt::RightButton || event->button() == Qt::MiddleButton ||
                   (event->button() == Qt::LeftButton && event->modifiers() & Qt::ShiftModifier);
  if (pan) {
    m_drag = Drag::Pan;
  } else if (event->button() == Qt::LeftButton) {
    m_drag = m_teleop.press(rayAt(event->position()), m_camera.forward(), now()) ? Drag::Teleop
                                                                                 : Drag::Orbit;
  }
  requestFrame();
}

void ViewportWidget::mouseMoveEvent(QMouseEvent* event) {
  const QPointF pos = event->position();
  const QPointF delta = pos - m_last_pos;
  m_last_pos = pos;
  if (m_drag != Drag::None) m_drag_moved = true;
  switch (m_drag) {
    case Drag::Teleop:
      m_teleop.move(rayAt(pos), now());
      break;
    case Drag::Orbit:
      m_camera.orbit(delta.x(), delta.y());
      break;
    case Drag::Pan:
      m_camera.pan(delta.x(), delta.y());
      break;
    case Drag::None: {
      int frame = -1;
      Eigen::Vector3d point;
      const Grab grab = m_teleop.hitTest(rayAt(pos), frame, point);
      setViewCursor(grab == Grab::None ? Qt::ArrowCursor : Qt::OpenHandCursor);
      if (frame == m_hover_frame) return;
      m_hover_frame = frame;
      break;
    }
  }
  requestFrame();
}

void ViewportWidget::mouseReleaseEvent(QMouseEvent* event) {
  (void)event;
  if (m_drag == Drag::Teleop) m_teleop.release();
  m_drag = Drag::None;
  requestFrame();
}

void ViewportWidget::wheelEvent(QWheelEvent* event) {
  m_camera.setViewport(width(), height());
  m_camera.zoomAt(event->angleDelta().y() / 120.0, event->position().x(), event->position().y());
  requestFrame();
}

}  // namespace hg
