#include "core/trajectory/recorder.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <sstream>

#include "core/common/error.hpp"
#include "core/common/numeric.hpp"
#include "core/trajectory/trajectory_io.hpp"

namespace hg {
namespace {

bool finiteOfSize(const Eigen::VectorXd& v, int size) { return v.size() == size && v.allFinite(); }

}  // namespace

Result<void> validateRecorderSettings(const RecorderSettings& settings) {
  if (settings.mode == RecordingMode::Time && !positiveFinite(settings.period_s))
    return invalidField("period_s", settings.period_s, " must be positive");
  if (settings.mode == RecordingMode::JointDistance && !positiveFinite(settings.joint_step_rad))
    return invalidField("joint_step_rad", settings.joint_step_rad, " must be positive");
  if (settings.mode == RecordingMode::TcpDistance && !positiveFinite(settings.tcp_step_m))
    return invalidField("tcp_step_m", settings.tcp_step_m, " must be positive");
  if (!(settings.autosave_interval_s > 0.0 && settings.autosave_interval_s <= 1.0))
    return invalidField("autosave_interval_s", settings.autosave_interval_s, " must be in (0, 1]");
  return ok();
}

struct TrajectoryRecorder::Impl {
  Impl(const KinematicModel& kinematic_model, const RecorderSettings& recorder_settings)
      : model(kinematic_model), settings(recorder_settings), data(kinematic_model) {
    if (const Result<void> valid = validateRecorderSettings(settings); !valid)
      throw LoadError(settings.autosave_file.string(), 0, "recorder settings",
                      valid.error().text());
    trajectory.metadata.name = settings.name;
    trajectory.metadata.robot = model.robot_name;
    trajectory.metadata.joint_names = model.joint_names;
    trajectory.metadata.created_utc = utcTimestamp();
    trajectory.metadata.source = "recording";
    if (!settings.autosave_file.empty()) {
      fd = ::open(settings.autosave_file.c_str(),
                  O_WRONLY | O_CREAT | O_TRUNC | O_APPEND | O_CLOEXEC, 0644);
      if (fd < 0)
        throw LoadError(settings.autosave_file.string(), 0, "autosave",
                        std::string("cannot create the journal: ") + std::strerror(errno));
      pending = journalHeaderLine(trajectory);
      if (!writePending()) throw LoadError(settings.autosave_file.string(), 0, "autosave", error);
    }
  }

  ~Impl() {
    if (fd >= 0) {
      writePending();
      ::close(fd);
    }
  }

  /// Appends the pending records in one write (a crash can only tear the last line).
  bool writePending() {
    if (fd < 0 || pending.empty()) return error.empty();
    std::size_t written = 0;
    while (written < pending.size()) {
      const ssize_t n = ::write(fd, pending.data() + written, pending.size() - written);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) {
        error = std::string("cannot write the journal: ") + std::strerror(errno);
        // Keep the records that did not make it; the next flush retries them.
        pending.erase(0, written);
        return false;
      }
      written += static_cast<std::size_t>(n);
    }
    pending.clear();
    if (settings.sync_to_disk && ::fdatasync(fd) != 0) {
      error = std::string("cannot sync the journal: ") + std::strerror(errno);
      return false;
    }
    error.clear();
    return true;
  }

  Eigen::Vector3d tip(const Eigen::VectorXd& q) { return tipPose(model, data, q).translation(); }

  bool due(const Eigen::VectorXd& q, double t) {
    if (trajectory.waypoints.empty()) return true;
    const Waypoint& last = trajectory.waypoints.back();
    switch (settings.mode) {
      case RecordingMode::Time:
        return t - last.t_s >= settings.period_s * (1.0 - 1e-9);
      case RecordingMode::JointDistance:
        return (q - last.q).cwiseAbs().maxCoeff() >= settings.joint_step_rad;
      case RecordingMode::TcpDistance:
        return (tip(q) - last_tip).norm() >= settings.tcp_step_m;
    }
    return true;
  }

  RecordStatus keep(Waypoint waypoint, double stream_t) {
    if (settings.mode == RecordingMode::TcpDistance) last_tip = tip(waypoint.q);
    if (fd >= 0) pending += journalWaypointLine(waypoint);
    trajectory.waypoints.push_back(std::move(waypoint));
    has_skipped = false;
    if (fd >= 0 && stream_t - last_flush_t >= settings.autosave_interval_s) {
      last_flush_t = stream_t;
      if (!writePending()) return RecordStatus::AutosaveFailed;
    }
    return RecordStatus::Recorded;
  }

  /// Steady Time mode: the grid times in (previous sample, t] become waypoints, each the linear
  /// interpolation of the previous stream sample and this one; this one is remembered as the
  /// possible last sample (finish() keeps it when it is off the grid).
  RecordStatus keepOnGrid(Waypoint sample) {
    RecordStatus status = RecordStatus::Skipped;
    const double period = settings.period_s;
    double next = trajectory.waypoints.empty()
                      ? 0.0
                      : period * (std::round(trajectory.waypoints.back().t_s / period) + 1.0);
    for (; next <= sample.t_s + 1e-9 * period; next += period) {
      Waypoint point = sample;
      if (has_previous && next < sample.t_s) {
        const double s = (next - previous.t_s) / (sample.t_s - previous.t_s);
        point.q = previous.q + s * (sample.q - previous.q);
        if (previous.measured.size() == sample.measured.size() && sample.measured.size() != 0)
          point.measured = previous.measured + s * (sample.measured - previous.measured);
      }
      point.t_s = next;
      const RecordStatus kept = keep(std::move(point), sample.t_s);
      if (status != RecordStatus::AutosaveFailed) status = kept;
    }
    previous = sample;
    has_previous = true;
    if (trajectory.waypoints.empty() || trajectory.waypoints.back().t_s < sample.t_s) {
      skipped = std::move(sample);
      has_skipped = true;
    }
    return status;
  }

  const KinematicModel& model;
  const RecorderSettings settings;
  KinematicData data;
  Trajectory trajectory;
  int fd = -1;
  std::string pending;  ///< journal records not written yet
  std::string error;
  bool finished = false;
  bool started = false;
  double t0 = 0.0;            ///< stream time of the first sample
  double last_stream_t = 0;   ///< stream time of the previous accepted sample
  double last_flush_t = 0.0;  ///< relative time of the last journal write
  Eigen::Vector3d last_tip = Eigen::Vector3d::Zero();
  bool has_skipped = false;  ///< `skipped` holds a sample after the last waypoint
  Waypoint skipped;
  bool has_previous = false;  ///< steady Time mode: `previous` holds the last stream sample
  Waypoint previous;
};

TrajectoryRecorder::TrajectoryRecorder(const KinematicModel& model,
                                       const RecorderSettings& settings)
    : m_impl(std::make_unique<Impl>(model, settings)) {}

TrajectoryRecorder::~TrajectoryRecorder() = default;

RecordStatus TrajectoryRecorder::addSample(double t_s, const Eigen::VectorXd& commanded,
                                           const Eigen::VectorXd& measured) {
  Impl& impl = *m_impl;
  const int dof = impl.model.dof();
  if (impl.finished || !std::isfinite(t_s) || !finiteOfSize(commanded, dof) ||
      (measured.size() != 0 && !finiteOfSize(measured, dof)))
    return RecordStatus::Rejected;
  if (impl.started && !(t_s > impl.last_stream_t)) return RecordStatus::Rejected;
  if (!impl.started) {
    impl.started = true;
    impl.t0 = t_s;
  }
  impl.last_stream_t = t_s;
  const double t = t_s - impl.t0;
  if (!(t > (impl.trajectory.waypoints.empty() ? -1.0 : impl.trajectory.waypoints.back().t_s)))
    return RecordStatus::Rejected;  // the relative time rounded onto the previous one
  Waypoint waypoint{t, commanded, measured};
  if (impl.settings.mode == RecordingMode::Time && impl.settings.steady)
    return impl.keepOnGrid(std::move(waypoint));
  if (!impl.due(commanded, t)) {
    impl.skipped = std::move(waypoint);
    impl.has_skipped = true;
    // Keep the journal fresh even while nothing new is due (a slow distance-mode recording).
    if (impl.fd >= 0 && !impl.pending.empty() &&
        t - impl.last_flush_t >= impl.settings.autosave_interval_s) {
      impl.last_flush_t = t;
      if (!impl.writePending()) return RecordStatus::AutosaveFailed;
    }
    return RecordStatus::Skipped;
  }
  return impl.keep(std::move(waypoint), t);
}

RecordStatus TrajectoryRecorder::addState(const RobotState& state) {
  if (!state.valid) return RecordStatus::Rejected;
  return addSample(state.stamp_s, Eigen::VectorXd(state.commanded),
                   Eigen::VectorXd(state.position));
}

bool TrajectoryRecorder::flush() { return m_impl->writePending(); }

Trajectory TrajectoryRecorder::finish() {
  Impl& impl = *m_impl;
  if (!impl.finished) {
    if (impl.has_skipped) {
      const double t = impl.skipped.t_s;
      impl.keep(std::move(impl.skipped), t);
    }
    impl.has_skipped = false;
    if (impl.fd >= 0) impl.pending += journalEndLine(impl.trajectory.size());
    impl.writePending();
    impl.finished = true;
  }
  return impl.trajectory;
}

const Trajectory& TrajectoryRecorder::trajectory() const { return m_impl->trajectory; }
bool TrajectoryRecorder::finished() const { return m_impl->finished; }
const std::string& TrajectoryRecorder::autosaveError() const { return m_impl->error; }

}  // namespace hg
