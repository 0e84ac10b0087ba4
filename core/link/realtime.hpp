#pragma once
/// Real-time scheduling for the threads that keep the robot's time, as ros2_control's
/// controller manager and KUKA's RSI drivers do: the link's cycle thread (and a program's input
/// thread, at a lower priority) asks for SCHED_FIFO, the program locks its memory
/// (mlockall(MCL_CURRENT | MCL_FUTURE)) so no page fault stalls a cycle. When the process is not
/// allowed (no CAP_SYS_NICE / rtprio limit, no CAP_IPC_LOCK / memlock limit), each request says
/// so in its outcome and everything runs as before; the program prints realtimeNotice() once.
/// HANDGUIDE_NO_REALTIME=1 in the environment turns every request off (docs/design.md).
///
/// A real-time thread must block between cycles (a poll, a sleep until the next deadline):
/// one that spins would take a whole core from everything else.
///
/// Threading: requestRealtimeThread() acts on the calling thread; the rest is thread-safe.

#include <string>
#include <vector>

namespace hg {

/// SCHED_FIFO priority of a link's cycle thread (ros2_control's controller manager uses 50).
inline constexpr int kCycleThreadPriority = 50;
/// SCHED_FIFO priority of a program's input thread (the headset server's event loop): below the
/// cycle, which it feeds.
inline constexpr int kInputThreadPriority = 40;

enum class RealtimeStatus {
  NotAsked,      ///< the thread was never asked for (a link without a thread of its own)
  Granted,       ///< SCHED_FIFO at the priority asked / memory locked
  Disabled,      ///< HANDGUIDE_NO_REALTIME=1: not asked for
  NotPermitted,  ///< refused (EPERM, or no memlock allowance): normal scheduling
  Failed,        ///< refused for another reason (`error`)
};

/// What one request gave.
struct RealtimeOutcome {
  RealtimeStatus status = RealtimeStatus::NotAsked;
  int error = 0;  ///< errno of a refusal
};

/// One request, named for the user's notice.
struct RealtimeRequest {
  const char* what = "";  ///< "the RSI cycle thread", "memory locking"
  int priority = 0;       ///< SCHED_FIFO priority asked; 0: the memory lock
  RealtimeOutcome outcome;
};

/// True when HANDGUIDE_NO_REALTIME is set to anything but "" or "0".
bool realtimeDisabled();

/// Puts the calling thread under SCHED_FIFO at `priority` (1–99). Threads it starts later run
/// with the normal policy (SCHED_RESET_ON_FORK): a worker never inherits the cycle's priority.
RealtimeOutcome requestRealtimeThread(int priority);

/// Locks the process's memory, now and to come, when the process may lock that much (an
/// unlimited memlock limit or CAP_IPC_LOCK; a finite limit would make later allocations fail).
RealtimeOutcome lockProcessMemory();

/// The one line to print when any request was refused (NotPermitted or Failed), naming each
/// refused one and why; "" when none was.
std::string realtimeNotice(const std::vector<RealtimeRequest>& requests);

}  // namespace hg
