#include "tests/support/cli_runner.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "tests/support/test_paths.hpp"

namespace hg::test {
namespace {

std::string quote(const std::string& arg) {
  std::string out = "'";
  for (char c : arg) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

}  // namespace

std::vector<std::string> CliResult::lines() const {
  std::vector<std::string> out;
  std::istringstream stream(this->out);
  for (std::string line; std::getline(stream, line);)
    if (!line.empty()) out.push_back(line);
  return out;
}

CliResult runCli(const std::vector<std::string>& args) {
  static std::atomic<int> counter{0};
  const auto err_file = writeTemp("cli/stderr_" + std::to_string(++counter), "");
  std::string command = quote(HG_CLI_PATH);
  for (const auto& arg : args) command += " " + quote(arg);
  command += " 2>" + quote(err_file.string());
  CliResult result;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) return result;
  char buffer[65536];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) result.out.append(buffer, n);
  const int status = ::pclose(pipe);
  result.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.err = readText(err_file);
  return result;
}

CliProcess::CliProcess(const std::vector<std::string>& args) : CliProcess(HG_CLI_PATH, args) {}

CliProcess::CliProcess(const std::string& program, const std::vector<std::string>& args) {
  static std::atomic<int> counter{0};
  const int n = ++counter;
  m_out_file =
      writeTemp("cli/bg_stdout_" + std::to_string(::getpid()) + "_" + std::to_string(n), "");
  m_err_file =
      writeTemp("cli/bg_stderr_" + std::to_string(::getpid()) + "_" + std::to_string(n), "");
  std::vector<std::string> argv_strings = {program};
  argv_strings.insert(argv_strings.end(), args.begin(), args.end());
  m_pid = ::fork();
  if (m_pid == 0) {
    const int out = ::open(m_out_file.c_str(), O_WRONLY | O_TRUNC);
    const int err = ::open(m_err_file.c_str(), O_WRONLY | O_TRUNC);
    const int in = ::open("/dev/null", O_RDONLY);
    ::dup2(out, 1);
    ::dup2(err, 2);
    ::dup2(in, 0);
    std::vector<char*> argv;
    for (auto& a : argv_strings) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
}

CliProcess::~CliProcess() {
  if (!m_waited && m_pid > 0) {
    ::kill(m_pid, SIGKILL);
    ::waitpid(m_pid, nullptr, 0);
  }
}

void CliProcess::kill(int signal) {
  if (!m_waited && m_pid > 0) ::kill(m_pid, signal);
}

CliResult CliProcess::wait(double timeout_s) {
  if (m_waited) return m_result;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  int status = 0;
  while (::waitpid(m_pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > deadline) {
      ::kill(m_pid, SIGKILL);
      ::waitpid(m_pid, &status, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  m_waited = true;
  m_result.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  m_result.out = readText(m_out_file);
  m_result.err = readText(m_err_file);
  return m_result;
}

std::string CliProcess::outputSoFar() const { return readText(m_out_file); }

int freeTcpPort() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  address.sin_port = 0;
  ::bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof address);
  socklen_t length = sizeof address;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length);
  ::close(fd);
  return ntohs(address.sin_port);
}

bool waitForTcpPort(int port, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < deadline) {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    address.sin_port = htons(static_cast<std::uint16_t>(port));
    const bool ok = ::connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) == 0;
    ::close(fd);
    if (ok) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

}  // namespace hg::test
