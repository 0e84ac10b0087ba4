#pragma once
/// The handguide-cli command table: every subcommand registers a name, a usage text and a runner.

#include <functional>
#include <string>
#include <vector>

namespace hg::cli {

struct Command {
  std::string name;     ///< e.g. "model info", "fk"
  std::string summary;  ///< one line for the overview
  std::string usage;    ///< full --help text
  std::function<int(const std::vector<std::string>& args)> run;  ///< returns the exit status
};

/// Every command, in the order the overview lists them.
const std::vector<Command>& commands();

// Each commands_*.cpp contributes its commands through one of these.
std::vector<Command> modelCommands();
std::vector<Command> guideCommands();

}  // namespace hg::cli
