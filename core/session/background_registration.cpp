#include "core/session/background_registration.hpp"

#include <string>

namespace hg {

/// Progress over stages whose count is not known up front: each new stage takes half of what
/// is left, so the figure only grows and reaches 1 when the run ends.
struct BackgroundRegistration::Sink final : ProgressSink {
  explicit Sink(BackgroundRegistration& owner) : owner(owner) {}
  bool update(std::string_view stage_name, std::size_t done, std::size_t total) override {
    if (stage_name != stage) {
      stage = std::string(stage_name);
      base += 0.5 * (1.0 - base);
      span = 0.5 * (1.0 - base);
    }
    const double fraction = total > 0 ? static_cast<double>(done) / static_cast<double>(total) : 0;
    const double value = base + span * std::min(1.0, fraction);
    if (value > owner.m_progress.load()) owner.m_progress.store(value);
    return !owner.m_cancel.load();
  }
  BackgroundRegistration& owner;
  std::string stage;
  double base = -1.0, span = 0.0;  // the first stage starts at 0
};

BackgroundRegistration::~BackgroundRegistration() { cancel(); }

bool BackgroundRegistration::start(Scan scan, const RobotModel& model,
                                   const KinematicModel& kinematics, const Eigen::VectorXd& q,
                                   const Eigen::Isometry3d& guess,
                                   const RegistrationSettings& settings) {
  if (running()) return false;
  if (m_thread.joinable()) m_thread.join();
  m_done = false;
  m_cancel = false;
  m_progress = 0.0;
  m_result.reset();
  m_thread = std::thread([this, scan = std::move(scan), &model, &kinematics, q, guess, settings]() {
    Sink sink(*this);
    auto result = std::make_unique<RegistrationResult>(
        registerRobot(scan, model, kinematics, q, guess, settings, &sink));
    m_result = std::move(result);
    m_progress = 1.0;
    m_done = true;
  });
  return true;
}

std::optional<RegistrationResult> BackgroundRegistration::takeResult() {
  if (!m_thread.joinable() || !m_done.load()) return std::nullopt;
  m_thread.join();
  if (!m_result) return std::nullopt;
  RegistrationResult result = std::move(*m_result);
  m_result.reset();
  return result;
}

void BackgroundRegistration::cancel() {
  m_cancel = true;
  if (m_thread.joinable()) m_thread.join();
}

}  // namespace hg
