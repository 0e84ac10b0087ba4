#pragma once
/// Runs handguide-cli as a user would and captures what it prints.

#include <string>
#include <vector>

namespace hg::test {

struct CliResult {
  int status = -1;  ///< exit status
  std::string out;  ///< stdout
  std::string err;  ///< stderr
  /// stdout split into lines.
  std::vector<std::string> lines() const;
};

/// Runs `handguide-cli ARGS...` (arguments are shell-quoted).
CliResult runCli(const std::vector<std::string>& args);

/// handguide-cli running in the background (servers, simulated headsets): stdout and stderr go
/// to files; kill() sends a signal, wait() collects the result.
class CliProcess {
 public:
  explicit CliProcess(const std::vector<std::string>& args);
  /// Any other program (`program` is its path), run the same way.
  CliProcess(const std::string& program, const std::vector<std::string>& args);
  ~CliProcess();
  CliProcess(const CliProcess&) = delete;
  CliProcess& operator=(const CliProcess&) = delete;

  void kill(int signal);
  /// Waits for the exit (at most `timeout_s`, then SIGKILL) and returns what it printed.
  CliResult wait(double timeout_s = 120.0);
  /// What it has printed on stdout so far.
  std::string outputSoFar() const;

 private:
  int m_pid = -1;
  std::string m_out_file, m_err_file;
  bool m_waited = false;
  CliResult m_result;
};

/// A TCP port on 127.0.0.1 that was free a moment ago.
int freeTcpPort();
/// Waits until something accepts TCP connections on 127.0.0.1:port; false after `timeout_s`.
bool waitForTcpPort(int port, double timeout_s = 30.0);

}  // namespace hg::test
