#pragma once
/// Runs checkDrift() (core/registration/drift_check.hpp) on a worker thread, as
/// BackgroundRegistration runs a registration, so the headset server keeps streaming while it
/// works. One check at a time; the result is polled from the owner thread; cancel() (or the
/// destructor) stops a check within the ICP's cancel latency (one iteration).

#include <Eigen/Geometry>
#include <atomic>
#include <memory>
#include <optional>
#include <thread>

#include "core/registration/drift_check.hpp"

namespace hg {

class BackgroundDriftCheck {
 public:
  BackgroundDriftCheck() = default;
  ~BackgroundDriftCheck();
  BackgroundDriftCheck(const BackgroundDriftCheck&) = delete;
  BackgroundDriftCheck& operator=(const BackgroundDriftCheck&) = delete;

  /// Starts a check on copies of the scan, joints, pose and settings; the models must outlive
  /// it. Returns false while a check is in progress.
  bool start(Scan scan, const RobotModel& model, const KinematicModel& kinematics,
             const Eigen::VectorXd& q, const Eigen::Isometry3d& T_accepted,
             const RegistrationSettings& registration, const DriftSettings& settings);
  bool running() const { return m_thread.joinable() && !m_done.load(); }
  /// The finished check's verdict, once (then nullopt until another check ends).
  std::optional<DriftCheck> takeResult();
  /// Asks the check to stop and waits for it.
  void cancel();

 private:
  struct Sink;
  std::thread m_thread;
  std::atomic<bool> m_done{false}, m_cancel{false};
  std::unique_ptr<DriftCheck> m_result;
};

}  // namespace hg
