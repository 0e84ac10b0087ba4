#pragma once
/// The handguide-cli command table. Each commands_*.cpp registers its commands with a static
/// CommandRegistrar, so adding a command touches no central list.

#include <functional>
#include <string>
#include <vector>

namespace hg::cli {

struct Command {
  std::string name;                                              ///< e.g. "model info", "fk"
  std::string summary;                                           ///< one line for the overview
  std::string usage;                                             ///< full --help text
  std::function<int(const std::vector<std::string>& args)> run;  ///< returns the exit status
  int order = 100;  ///< position in the overview (lower first)
};

/// Every registered command, sorted by order then name.
std::vector<Command> commands();

/// Registers commands at static-initialisation time: `static CommandRegistrar r({...});`
struct CommandRegistrar {
  explicit CommandRegistrar(std::vector<Command> list);
};

}  // namespace hg::cli
