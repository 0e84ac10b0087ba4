#include "app/cli/robot_run.hpp"

#include <chrono>
#include <csignal>
#include <iostream>
#include <thread>
#include <vector>

#include "core/link/cyclic_link.hpp"
#include "core/link/realtime.hpp"

namespace hg::cli {
namespace {

volatile std::sig_atomic_t g_signal = 0;

void onInterrupt(int signal) {
  if (g_signal == 0) g_signal = signal;
}

}  // namespace

void installInterruptHandlers() {
  std::signal(SIGINT, onInterrupt);
  std::signal(SIGTERM, onInterrupt);
}

bool interruptRequested() { return g_signal != 0; }

std::string interruptName() {
  if (g_signal == SIGINT) return "SIGINT";
  if (g_signal == SIGTERM) return "SIGTERM";
  return {};
}

bool waitUntilAtRest(SessionRunner& runner, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (true) {
    runner.step();
    if (runner.atRest()) return true;
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

void reportInterrupt(const std::string& command, bool at_rest) {
  std::cerr << "handguide-cli " << command << ": " << interruptName()
            << (at_rest ? ": the robot was brought to a smooth stop and is at rest"
                        : ": the robot was told to stop but has not come to rest")
            << std::endl;
}

void requestRealtime(const std::string& command, const RobotLink* link, int thread_priority,
                     const char* thread_what) {
  std::vector<RealtimeRequest> requests;
  if (const auto* cyclic = dynamic_cast<const CyclicLink*>(link);
      cyclic != nullptr && cyclic->threadName() != nullptr)
    requests.push_back({"the link's cycle thread", kCycleThreadPriority, cyclic->realtime()});
  if (thread_priority > 0)
    requests.push_back({thread_what, thread_priority, requestRealtimeThread(thread_priority)});
  requests.push_back({"memory locking", 0, lockProcessMemory()});
  if (const std::string notice = realtimeNotice(requests); !notice.empty())
    std::cerr << "handguide-cli " << command << ": " << notice << std::endl;
}

nlohmann::json peakFractions(const LinkStatistics& stats, const KinematicModel& kinematics,
                             const MotionSettings& motion) {
  const MotionLimits limits = MotionLimits::fromModel(kinematics, motion);
  nlohmann::json speed = nlohmann::json::array(), acceleration = nlohmann::json::array();
  for (int i = 0; i < limits.dof(); ++i) {
    const bool known = i < stats.peak_joint_velocity_rad_s.size();
    speed.push_back(known ? stats.peak_joint_velocity_rad_s[i] / limits.max_velocity[i] : 0.0);
    acceleration.push_back(
        known ? stats.peak_joint_acceleration_rad_s2[i] / limits.max_acceleration[i] : 0.0);
  }
  return {{"peak_speed_fraction", speed}, {"peak_acceleration_fraction", acceleration}};
}

}  // namespace hg::cli
