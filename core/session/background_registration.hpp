#pragma once
/// Runs registerRobot() on a worker thread so a driver's loop (the headset server, the GUI) keeps
/// streaming while it works. One run at a time; progress and the result are polled from the
/// owner thread; cancel() (or the destructor) stops a run within the registration's cancel
/// latency.

#include <Eigen/Geometry>
#include <atomic>
#include <memory>
#include <optional>
#include <thread>

#include "core/kinematics/kinematic_model.hpp"
#include "core/model/robot_model.hpp"
#include "core/registration/robot_registration.hpp"
#include "core/registration/scan_io.hpp"

namespace hg {

class BackgroundRegistration {
 public:
  BackgroundRegistration() = default;
  ~BackgroundRegistration();
  BackgroundRegistration(const BackgroundRegistration&) = delete;
  BackgroundRegistration& operator=(const BackgroundRegistration&) = delete;

  /// Starts a run on copies of the scan, joints, guess and settings; the models must outlive
  /// the run. Returns false while a run is in progress.
  bool start(Scan scan, const RobotModel& model, const KinematicModel& kinematics,
             const Eigen::VectorXd& q, const Eigen::Isometry3d& guess,
             const RegistrationSettings& settings);
  bool running() const { return m_thread.joinable() && !m_done.load(); }
  /// 0..1, monotonic within a run.
  double progress() const { return m_progress.load(); }
  /// The finished run's result, once (the next call returns nullopt until another run ends).
  std::optional<RegistrationResult> takeResult();
  /// Asks the run to stop and waits for it.
  void cancel();

 private:
  struct Sink;
  std::thread m_thread;
  std::atomic<bool> m_done{false}, m_cancel{false};
  std::atomic<double> m_progress{0.0};
  std::unique_ptr<RegistrationResult> m_result;
};

}  // namespace hg
