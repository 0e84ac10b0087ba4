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

}  // namespace hg::test
