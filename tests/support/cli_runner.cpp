#include "tests/support/cli_runner.hpp"

#include <sys/wait.h>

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

}  // namespace hg::test
