#include "core/session/background_drift_check.hpp"

namespace hg {

/// Only cancels: a check is short, so it reports no progress.
struct BackgroundDriftCheck::Sink final : ProgressSink {
  explicit Sink(const std::atomic<bool>& cancel) : cancel(cancel) {}
  bool update(std::string_view, std::size_t, std::size_t) override { return !cancel.load(); }
  const std::atomic<bool>& cancel;
};

BackgroundDriftCheck::~BackgroundDriftCheck() { cancel(); }

bool BackgroundDriftCheck::start(Scan scan, const RobotModel& model,
                                 const KinematicModel& kinematics, const Eigen::VectorXd& q,
                                 const Eigen::Isometry3d& T_accepted,
                                 const RegistrationSettings& registration,
                                 const DriftSettings& settings) {
  if (running()) return false;
  if (m_thread.joinable()) m_thread.join();
  m_done = false;
  m_cancel = false;
  m_result.reset();
  m_thread = std::thread(
      [this, scan = std::move(scan), &model, &kinematics, q, T_accepted, registration, settings]() {
        Sink sink(m_cancel);
        m_result = std::make_unique<DriftCheck>(
            checkDrift(scan, model, kinematics, q, T_accepted, registration, settings, &sink));
        m_done = true;
      });
  return true;
}

std::optional<DriftCheck> BackgroundDriftCheck::takeResult() {
  if (!m_thread.joinable() || !m_done.load()) return std::nullopt;
  m_thread.join();
  if (!m_result) return std::nullopt;
  DriftCheck result = std::move(*m_result);
  m_result.reset();
  return result;
}

void BackgroundDriftCheck::cancel() {
  m_cancel = true;
  if (m_thread.joinable()) m_thread.join();
}

}  // namespace hg
