#include "core/link/realtime.hpp"

#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

namespace hg {
namespace {

constexpr int kCapIpcLock = 14;  // linux/capability.h: CAP_IPC_LOCK

RealtimeOutcome refusalOutcome(int error) {
  return {error == EPERM ? RealtimeStatus::NotPermitted : RealtimeStatus::Failed, error};
}

/// Whether the effective capabilities (/proc/self/status "CapEff:") hold `capability`.
bool hasCapability(int capability) {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("CapEff:", 0) == 0)
      return (std::stoull(line.substr(7), nullptr, 16) >> capability) & 1U;
  return false;
}

}  // namespace

bool realtimeDisabled() {
  const char* value = std::getenv("HANDGUIDE_NO_REALTIME");
  return value != nullptr && value[0] != '\0' && std::strcmp(value, "0") != 0;
}

RealtimeOutcome requestRealtimeThread(int priority) {
  if (realtimeDisabled()) return {RealtimeStatus::Disabled, 0};
  sched_param param{};
  param.sched_priority = priority;
  // pid 0: the calling thread (Linux schedules threads, not processes).
  if (sched_setscheduler(0, SCHED_FIFO | SCHED_RESET_ON_FORK, &param) != 0)
    return refusalOutcome(errno);
  return {RealtimeStatus::Granted, 0};
}

RealtimeOutcome lockProcessMemory() {
  if (realtimeDisabled()) return {RealtimeStatus::Disabled, 0};
  rlimit limit{};
  if (getrlimit(RLIMIT_MEMLOCK, &limit) != 0) return refusalOutcome(errno);
  if (limit.rlim_cur != RLIM_INFINITY && !hasCapability(kCapIpcLock)) return refusalOutcome(EPERM);
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    const int error = errno;
    munlockall();  // nothing half-locked, no future allocation refused
    return refusalOutcome(error);
  }
  return {RealtimeStatus::Granted, 0};
}

std::string realtimeNotice(const std::vector<RealtimeRequest>& requests) {
  std::ostringstream text;
  const char* separator = "real-time scheduling refused: ";
  for (const RealtimeRequest& r : requests) {
    const RealtimeStatus s = r.outcome.status;
    if (s != RealtimeStatus::NotPermitted && s != RealtimeStatus::Failed) continue;
    text << separator << r.what;
    if (r.priority > 0) text << " (SCHED_FIFO " << r.priority << ")";
    text << ": " << std::strerror(r.outcome.error);
    separator = "; ";
  }
  if (text.tellp() == 0) return {};
  text << "; running with normal scheduling (allow it with CAP_SYS_NICE and CAP_IPC_LOCK or "
          "rtprio/memlock limits; HANDGUIDE_NO_REALTIME=1 does not ask)";
  return text.str();
}

}  // namespace hg
