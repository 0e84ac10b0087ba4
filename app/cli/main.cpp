// handguide-cli: HandGuide's headless tool. JSON on stdout; one-line errors on stderr.
#include <algorithm>
#include <iostream>

#include "app/cli/arguments.hpp"
#include "app/cli/command.hpp"
#include "core/common/error.hpp"
#ifdef HG_WITH_ROS
#include "ros_bridge/ros_runtime.hpp"
#endif

namespace hg::cli {

namespace {

std::vector<Command>& registry() {
  static std::vector<Command> all;
  return all;
}

}  // namespace

CommandRegistrar::CommandRegistrar(std::vector<Command> list) {
  for (auto& command : list) registry().push_back(std::move(command));
}

std::vector<Command> commands() {
  std::vector<Command> sorted = registry();
  std::stable_sort(sorted.begin(), sorted.end(), [](const Command& a, const Command& b) {
    return a.order != b.order ? a.order < b.order : a.name < b.name;
  });
  return sorted;
}

namespace {

void printOverview(std::ostream& out) {
  out << "usage: handguide-cli COMMAND [args] (--help on any command; --version)\n\n"
         "commands:\n";
  for (const auto& command : commands()) {
    out << "  " << command.name;
    for (std::size_t i = command.name.size(); i < 22; ++i) out << ' ';
    out << command.summary << '\n';
  }
}

/// The command whose (possibly two-word) name starts argv; sets `consumed` to its word count.
const Command* findCommand(const std::vector<Command>& all, const std::vector<std::string>& argv,
                           std::size_t& consumed) {
  for (const auto& command : all) {
    const auto space = command.name.find(' ');
    if (space == std::string::npos) {
      if (!argv.empty() && argv[0] == command.name) {
        consumed = 1;
        return &command;
      }
    } else if (argv.size() >= 2 && argv[0] == command.name.substr(0, space) &&
               argv[1] == command.name.substr(space + 1)) {
      consumed = 2;
      return &command;
    }
  }
  return nullptr;
}

}  // namespace
}  // namespace hg::cli

int main(int argc, char** argv) {
  using namespace hg::cli;
#ifdef HG_WITH_ROS
  hg::ros_bridge::registerRosLink();  // `--robot ros` (core/session/link_factory.hpp)
#endif
  const std::vector<std::string> all(argv + 1, argv + argc);
  if (all.empty() || all[0] == "--help" || all[0] == "-h" || all[0] == "help") {
    printOverview(all.empty() ? std::cerr : std::cout);
    return all.empty() ? 2 : 0;
  }
  if (all[0] == "--version") {
    std::cout << "handguide-cli " << HG_VERSION << '\n';
    return 0;
  }
  std::size_t consumed = 0;
  const std::vector<Command> table = commands();
  const Command* command = findCommand(table, all, consumed);
  if (!command) {
    std::cerr << "handguide-cli: unknown command '" << all[0] << "' (try --help)\n";
    return 2;
  }
  const std::vector<std::string> rest(all.begin() + static_cast<long>(consumed), all.end());
  for (const auto& arg : rest)
    if (arg == "--help" || arg == "-h") {
      std::cout << command->usage;
      return 0;
    }
  try {
    return command->run(rest);
  } catch (const UsageError& e) {
    std::cerr << "handguide-cli " << command->name << ": " << e.what() << '\n';
    return 2;
  } catch (const hg::LoadError& e) {
    std::cerr << "handguide-cli " << command->name << ": " << e.what() << '\n';
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "handguide-cli " << command->name << ": " << e.what() << '\n';
    return 1;
  }
}
