// Real-time scheduling (core/link/realtime.hpp): what each request gave against the kernel's own
// view of the thread (sched_getscheduler, /proc/self/task/<tid>/stat), the refusal path forced
// in a child process that drops CAP_SYS_NICE and CAP_IPC_LOCK (so it runs on a root machine and
// on a CI runner without the rights alike), HANDGUIDE_NO_REALTIME, the user's one-line notice,
// and the links' cycle threads blocking between cycles. No test depends on getting SCHED_FIFO.
#include <gtest/gtest.h>
#include <linux/capability.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "core/link/realtime.hpp"
#include "core/link/rsi_link.hpp"
#include "core/link/simulated_link.hpp"
#include "tests/support/error_text.hpp"
#include "tests/support/robots.hpp"
#include "tests/support/sanitizer.hpp"

namespace hg {
namespace {

/// HANDGUIDE_NO_REALTIME set for one scope (the suite's own value restored after).
class NoRealtimeVariable {
 public:
  explicit NoRealtimeVariable(const char* value) {
    if (const char* before = std::getenv(kName)) m_before = before;
    setenv(kName, value, 1);
  }
  ~NoRealtimeVariable() {
    if (m_before)
      setenv(kName, m_before->c_str(), 1);
    else
      unsetenv(kName);
  }

 private:
  static constexpr const char* kName = "HANDGUIDE_NO_REALTIME";
  std::optional<std::string> m_before;
};

/// The calling thread's policy (SCHED_OTHER, SCHED_FIFO, ...) and priority, from the kernel.
struct Scheduling {
  int policy = -1;
  int priority = -1;
};

Scheduling ownScheduling() {
  sched_param param{};
  sched_getparam(0, &param);
  return {sched_getscheduler(0) & ~SCHED_RESET_ON_FORK, param.sched_priority};
}

/// Fields 3… of /proc/self/task/<tid>/stat (after the name), so field k is at [k - 3].
std::vector<std::string> taskStat(const std::filesystem::path& task) {
  std::ifstream in(task / "stat");
  const std::string line((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::istringstream rest(line.substr(line.rfind(')') + 2));
  std::vector<std::string> fields;
  for (std::string field; rest >> field;) fields.push_back(field);
  return fields;
}

/// This process's thread named `name` (its /proc/self/task entry), if there is one.
std::optional<std::filesystem::path> findThread(const std::string& name) {
  for (const auto& task : std::filesystem::directory_iterator("/proc/self/task")) {
    std::ifstream comm(task.path() / "comm");
    std::string got;
    std::getline(comm, got);
    if (got == name) return task.path();
  }
  return std::nullopt;
}

Scheduling threadScheduling(const std::filesystem::path& task) {
  const std::vector<std::string> f = taskStat(task);
  return {std::stoi(f.at(41 - 3)), std::stoi(f.at(40 - 3))};  // policy, rt_priority
}

/// utime + stime of a thread, clock ticks.
long threadCpuTicks(const std::filesystem::path& task) {
  const std::vector<std::string> f = taskStat(task);
  return std::stol(f.at(14 - 3)) + std::stol(f.at(15 - 3));
}

void expectSchedulingMatches(const RealtimeOutcome& outcome, const Scheduling& got, int priority) {
  if (outcome.status == RealtimeStatus::Granted) {
    EXPECT_EQ(got.policy, SCHED_FIFO);
    EXPECT_EQ(got.priority, priority);
  } else {  // refused, or not asked for (HANDGUIDE_NO_REALTIME=1 around the whole suite)
    EXPECT_TRUE(outcome.status == RealtimeStatus::NotPermitted ||
                outcome.status == RealtimeStatus::Disabled)
        << "status " << static_cast<int>(outcome.status) << ", errno " << outcome.error;
    EXPECT_EQ(got.policy, SCHED_OTHER);
  }
}

TEST(Realtime, AThreadRunsWhatItsRequestSaysAndItsOwnThreadsRunNormally) {
  RealtimeOutcome outcome;
  Scheduling own, child;
  std::thread([&] {
    outcome = requestRealtimeThread(kCycleThreadPriority);
    own = ownScheduling();
    std::thread([&] { child = ownScheduling(); }).join();
  }).join();
  expectSchedulingMatches(outcome, own, kCycleThreadPriority);
  EXPECT_EQ(child.policy, SCHED_OTHER);  // SCHED_RESET_ON_FORK: a worker never inherits it
  EXPECT_EQ(child.priority, 0);
}

TEST(Realtime, HandguideNoRealtimeAsksForNothing) {
  const NoRealtimeVariable off("1");
  EXPECT_TRUE(realtimeDisabled());
  RealtimeOutcome thread_outcome, memory_outcome;
  Scheduling own;
  std::thread([&] {
    thread_outcome = requestRealtimeThread(kCycleThreadPriority);
    memory_outcome = lockProcessMemory();
    own = ownScheduling();
  }).join();
  EXPECT_EQ(thread_outcome.status, RealtimeStatus::Disabled);
  EXPECT_EQ(memory_outcome.status, RealtimeStatus::Disabled);
  EXPECT_EQ(own.policy, SCHED_OTHER);
  EXPECT_EQ(realtimeNotice({RealtimeRequest{"x", 50, thread_outcome}}), "");
}

TEST(Realtime, HandguideNoRealtimeEmptyOrZeroLeavesItOn) {
  {
    const NoRealtimeVariable zero("0");
    EXPECT_FALSE(realtimeDisabled());
  }
  const NoRealtimeVariable empty("");
  EXPECT_FALSE(realtimeDisabled());
}

/// The kernel's "VmLck:" of this process, kB.
long lockedKilobytes() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("VmLck:", 0) == 0) return std::stol(line.substr(6));
  return -1;
}

TEST(Realtime, MemoryIsLockedWhenTheRequestSaysSo) {
  const RealtimeOutcome outcome = lockProcessMemory();
  const long locked_kb = lockedKilobytes();
  munlockall();
  if (outcome.status == RealtimeStatus::Granted) {
    // The sanitizers' runtimes answer mlockall() without locking anything.
    if (!test::kSanitized) {
      EXPECT_GT(locked_kb, 1000);
    }
  } else {
    EXPECT_TRUE(outcome.status == RealtimeStatus::NotPermitted ||
                outcome.status == RealtimeStatus::Disabled)
        << "status " << static_cast<int>(outcome.status) << ", errno " << outcome.error;
    EXPECT_EQ(locked_kb, 0);
  }
}

/// Drops `capabilities` from the calling process's effective set (raw capset: no libcap).
bool dropCapabilities(std::initializer_list<int> capabilities) {
  __user_cap_header_struct header{_LINUX_CAPABILITY_VERSION_3, 0};
  std::array<__user_cap_data_struct, _LINUX_CAPABILITY_U32S_3> data{};
  if (syscall(SYS_capget, &header, data.data()) != 0) return false;
  for (const int c : capabilities) data[c / 32].effective &= ~(1U << (c % 32));
  return syscall(SYS_capset, &header, data.data()) == 0;
}

TEST(Realtime, WithoutTheRightsBothRequestsAreRefusedAndNothingChanges) {
  // A child without CAP_SYS_NICE and CAP_IPC_LOCK, its rtprio limit 0 and memlock 64 kB: what a
  // user's shell gives. Exit status: 0 when every check held, else the first one that failed.
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const rlimit no_rtprio{0, 0}, small_memlock{64 * 1024, 64 * 1024};
    unsetenv("HANDGUIDE_NO_REALTIME");  // the refusal itself, whatever the suite runs with
    if (setrlimit(RLIMIT_RTPRIO, &no_rtprio) != 0 ||
        setrlimit(RLIMIT_MEMLOCK, &small_memlock) != 0 ||
        !dropCapabilities({CAP_SYS_NICE, CAP_IPC_LOCK}))
      _exit(10);
    const RealtimeOutcome thread_outcome = requestRealtimeThread(kCycleThreadPriority);
    if (thread_outcome.status != RealtimeStatus::NotPermitted || thread_outcome.error != EPERM)
      _exit(11);
    if (ownScheduling().policy != SCHED_OTHER) _exit(12);
    const RealtimeOutcome memory_outcome = lockProcessMemory();
    if (memory_outcome.status != RealtimeStatus::NotPermitted) _exit(13);
    if (lockedKilobytes() != 0) _exit(14);
    _exit(0);
  }
  int status = -1;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "check " << WEXITSTATUS(status) << " failed";
}

TEST(RealtimeNotice, NamesEachRefusedRequestAndWhy) {
  const std::vector<RealtimeRequest> requests{
      RealtimeRequest{"the link's cycle thread", 50, {RealtimeStatus::NotPermitted, EPERM}},
      RealtimeRequest{"the event loop", 40, {RealtimeStatus::Granted, 0}},
      RealtimeRequest{"memory locking", 0, {RealtimeStatus::Failed, ENOMEM}}};
  EXPECT_EQ(realtimeNotice(requests),
            "real-time scheduling refused: the link's cycle thread (SCHED_FIFO 50): Operation "
            "not permitted; memory locking: Cannot allocate memory; running with normal "
            "scheduling (allow it with CAP_SYS_NICE and CAP_IPC_LOCK or rtprio/memlock limits; "
            "HANDGUIDE_NO_REALTIME=1 does not ask)");
}

TEST(RealtimeNotice, IsEmptyWhenNothingWasRefused) {
  const std::vector<RealtimeRequest> requests{
      RealtimeRequest{"a", 50, {RealtimeStatus::Granted, 0}},
      RealtimeRequest{"b", 40, {RealtimeStatus::Disabled, 0}},
      RealtimeRequest{"c", 0, {RealtimeStatus::NotAsked, 0}}};
  EXPECT_EQ(realtimeNotice(requests), "");
}

const KinematicModel& kr5() { return test::kr5().kinematics; }

TEST(CyclicLinkRealtime, TheCycleThreadRunsWhatRealtimeSays) {
  SimulatedLink link(kr5(), SimulatedLinkSettings{});  // real time: the "hg-sim" thread
  ASSERT_EQ(test::errorText(link.connect()), "");
  const std::optional<std::filesystem::path> task = findThread("hg-sim");
  ASSERT_TRUE(task.has_value());
  expectSchedulingMatches(link.realtime(), threadScheduling(*task), kCycleThreadPriority);
  link.disconnect();

  const NoRealtimeVariable off("1");
  ASSERT_EQ(test::errorText(link.connect()), "");  // a new thread, not asked for this time
  EXPECT_EQ(link.realtime().status, RealtimeStatus::Disabled);
  EXPECT_EQ(threadScheduling(findThread("hg-sim").value()).policy, SCHED_OTHER);
}

TEST(CyclicLinkRealtime, ALinkWithoutAThreadAsksForNothing) {
  SimulatedLinkSettings settings;
  settings.real_time = false;
  SimulatedLink link(kr5(), settings);
  ASSERT_EQ(test::errorText(link.connect()), "");
  EXPECT_EQ(link.realtime().status, RealtimeStatus::NotAsked);
  EXPECT_EQ(link.threadName(), nullptr);
}

/// The share of one core `thread` used over `wall_s` (from its CPU ticks).
double cpuShare(const std::filesystem::path& thread, double wall_s) {
  const long before = threadCpuTicks(thread);
  std::this_thread::sleep_for(std::chrono::duration<double>(wall_s));
  return static_cast<double>(threadCpuTicks(thread) - before) /
         (static_cast<double>(sysconf(_SC_CLK_TCK)) * wall_s);
}

TEST(CyclicLinkRealtime, CycleThreadsBlockBetweenCycles) {
  // A real-time thread that spun would hold a core (share ≈ 1); one that waits for its deadline
  // (SimulatedLink) or its packet (RsiLink, no controller: a 10 ms poll) uses a few percent.
  SimulatedLink simulated(kr5(), SimulatedLinkSettings{});
  RsiLinkSettings rsi_settings;
  rsi_settings.bind_address = "127.0.0.1";
  rsi_settings.port = 0;
  RsiLink rsi(kr5(), rsi_settings);
  ASSERT_EQ(test::errorText(simulated.connect()), "");
  ASSERT_EQ(test::errorText(rsi.connect()), "");
  const double bound = 0.25;
  EXPECT_LT(cpuShare(findThread("hg-sim").value(), 1.0), bound);
  EXPECT_LT(cpuShare(findThread("hg-rsi").value(), 1.0), bound);
}

}  // namespace
}  // namespace hg
