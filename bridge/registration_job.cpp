#include "bridge/registration_job.hpp"

#include <QtConcurrent/QtConcurrentRun>
#include <atomic>
#include <mutex>

#include "bridge/session_controller.hpp"
#include "core/registration/kd_tree.hpp"
#include "core/registration/robot_surface.hpp"
#include "core/registration/surface_sampling.hpp"

namespace hg {

struct RegistrationJob::Progress final : ProgressSink {
  std::atomic<bool> cancelled{false};
  std::atomic<double> fraction{0.0};
  mutable std::mutex mutex;
  std::string stage;

  bool update(std::string_view name, std::size_t done, std::size_t total) override {
    fraction.store(total ? static_cast<double>(done) / static_cast<double>(total) : 0.0);
    std::lock_guard lock(mutex);
    stage.assign(name);
    return !cancelled.load();
  }
};

std::vector<Eigen::Vector4f> distanceColors(const std::vector<Eigen::Vector3f>& scan,
                                            const TriangleMesh& robot,
                                            const std::vector<Eigen::Vector4f>& base) {
  SurfaceSamplingSettings sampling;
  sampling.samples = 60000;
  sampling.normals = false;
  const PointCloud surface = sampleSurface(robot, sampling);
  std::vector<Eigen::Vector4f> colors = base;
  colors.resize(scan.size(), Eigen::Vector4f(0.7f, 0.7f, 0.7f, 1.0f));
  if (surface.empty()) return colors;
  const KdTree tree(surface.points);
  const Eigen::Vector4f green(0.2f, 0.85f, 0.3f, 1), yellow(1.0f, 0.85f, 0.1f, 1),
      red(0.9f, 0.2f, 0.15f, 1);
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const auto nearest = tree.nearest(scan[i], 0.01f);  // within 0.1 m
    if (nearest.index < 0) continue;
    const float mm = std::sqrt(nearest.distance2) * 1000.0f;
    colors[i] = mm <= 5.0f    ? green
                : mm <= 20.0f ? green + (yellow - green) * ((mm - 5.0f) / 15.0f)
                : mm <= 50.0f ? yellow + (red - yellow) * ((mm - 20.0f) / 30.0f)
                              : red;
  }
  return colors;
}

std::vector<Eigen::Vector4f> placedRobotDistanceColors(const SessionController& controller) {
  const Session* session = controller.session();
  const ScanData& scan = controller.scans().scan();
  if (!session || scan.empty()) return {};
  TriangleMesh robot = posedRobotMesh(session->robot().model(), session->robot().kinematics(),
                                      controller.measuredJoints(), RobotGeometry::Visual);
  const Eigen::Isometry3d& T_world_base = controller.placement().T_world_base();
  for (auto& v : robot.vertices) v = (T_world_base * v.cast<double>()).cast<float>();
  return distanceColors(scan.points, robot, scan.colors);
}

RegistrationJob::RegistrationJob(QObject* parent)
    : QObject(parent), m_progress(std::make_shared<Progress>()) {
  connect(&m_watcher, &QFutureWatcher<RegistrationJobResult>::finished, this,
          [this] { emit finished(m_watcher.result()); });
}

RegistrationJob::~RegistrationJob() {
  cancel();
  m_watcher.waitForFinished();
}

bool RegistrationJob::start(const SessionController& controller,
                            const RegistrationSettings& settings, std::string& error) {
  if (running()) {
    error = tr("a registration is running already").toStdString();
    return false;
  }
  const Session* session = controller.session();
  const ScanData& data = controller.scans().scan();
  if (!session || data.empty()) {
    error = tr("registration needs a robot model and a scan").toStdString();
    return false;
  }
  Scan scan;
  scan.file = data.file;
  if (data.isMesh()) {
    scan.mesh.vertices = data.points;
    scan.mesh.triangles = data.triangles;
  } else {
    scan.cloud.points = data.points;
  }
  const Eigen::VectorXd q = controller.measuredJoints();
  const Eigen::Isometry3d guess = T_world_seed(controller.placement().seed());
  if (const Result<void> valid =
          validateRegistration(scan, session->robot().kinematics(), q, guess, settings);
      !valid) {
    error = valid.error().text();
    return false;
  }
  m_progress = std::make_shared<Progress>();
  // The worker owns copies: the session may load another model meanwhile.
  m_watcher.setFuture(QtConcurrent::run([scan = std::move(scan), model = session->robot().model(),
                                         kinematics = session->robot().kinematics(), q, guess,
                                         settings, colors = data.colors, progress = m_progress]() {
    RegistrationJobResult out;
    out.settings = settings;
    out.registration = registerRobot(scan, model, kinematics, q, guess, settings, progress.get());
    const RegistrationResult& r = out.registration;
    if (r.status == RegistrationStatus::Ok) {
      TriangleMesh robot = posedRobotMesh(model, kinematics, q, RobotGeometry::Visual);
      for (auto& v : robot.vertices) v = (r.T_world_base * v.cast<double>()).cast<float>();
      const auto& points = scan.isMesh() ? scan.mesh.vertices : scan.cloud.points;
      out.colors = distanceColors(points, robot, colors);
    }
    return out;
  }));
  return true;
}

void RegistrationJob::cancel() { m_progress->cancelled.store(true); }

double RegistrationJob::progress() const { return m_progress->fraction.load(); }

QString RegistrationJob::stage() const {
  std::lock_guard lock(m_progress->mutex);
  return QString::fromStdString(m_progress->stage);
}

}  // namespace hg
