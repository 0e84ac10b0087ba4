// handguide-cli rsi-doctor: waits for a KUKA controller and says what is wrong with the RSI
// connection; a thin wrapper over core/link/rsi_doctor.hpp.
#include <iostream>

#include "app/cli/command.hpp"
#include "app/cli/json_output.hpp"
#include "app/cli/link_options.hpp"
#include "app/cli/robot_loading.hpp"
#include "core/link/rsi_doctor.hpp"

namespace hg::cli {
namespace {

nlohmann::json axesJson(const rsi::Axes& axes) {
  nlohmann::json out = nlohmann::json::array();
  for (const double value : axes) out.push_back(finiteOrNull(value));
  return out;
}

template <class T>
nlohmann::json optionalJson(const std::optional<T>& value) {
  return value ? nlohmann::json(*value) : nlohmann::json(nullptr);
}

nlohmann::json reportJson(const RsiDoctorReport& r) {
  const RsiDoctorObservation& o = r.observed;
  nlohmann::json senders = nlohmann::json::array();
  for (const auto& [address, packets] : o.senders)
    senders.push_back({{"address", address}, {"packets", packets}});
  nlohmann::json addresses = nlohmann::json::array();
  for (const LocalAddress& a : r.local_addresses)
    addresses.push_back({{"interface", a.interface_name}, {"address", a.address}});
  const bool timed = !o.intervals_s.empty();
  return {
      {"verdict", r.verdict},
      {"ok", r.ok},
      {"problems", r.problems},
      {"details", r.details},
      {"listen", r.listen},
      {"seconds", o.duration_s},
      {"packets", o.packets},
      {"answers", o.answers},
      {"senders", senders},
      {"local_addresses", addresses},
      {"config_address_is_local", optionalJson(r.config_address_is_local)},
      {"malformed", o.malformed},
      {"first_malformed", o.malformed == 0 ? nlohmann::json(nullptr)
                                           : nlohmann::json({{"packet", o.first_malformed},
                                                             {"status", o.malformed_status},
                                                             {"byte", o.malformed_byte},
                                                             {"element", o.malformed_element}})},
      {"without_aipos", o.without_aipos},
      {"elements", o.elements},
      {"unlisted_elements", r.unlisted_elements},
      {"missing_elements", r.missing_elements},
      {"delay", o.has_delay ? nlohmann::json({{"first", o.first_delay},
                                              {"last", o.last_delay},
                                              {"rises", o.delay_rises}})
                            : nlohmann::json(nullptr)},
      {"cycle_ms", timed ? nlohmann::json({{"mean", r.cycle_mean_ms},
                                           {"min", r.cycle_min_ms},
                                           {"max", r.cycle_max_ms},
                                           {"jitter", r.cycle_jitter_ms}})
                         : nlohmann::json(nullptr)},
      {"answer_max_us", r.answer_max_us},
      {"axes_deg", o.has_axes ? axesJson(o.axes_deg) : nlohmann::json(nullptr)},
      {"within_limits", optionalJson(r.within_limits)},
      {"limit_margin_deg", o.has_axes ? axesJson(r.limit_margin_deg) : nlohmann::json(nullptr)}};
}

int rsiDoctor(const std::vector<std::string>& argv) {
  auto options = robotOptions();
  options.insert({"listen", "seconds", "config", "model", "sen-type"});
  const Arguments args(argv, options, {});
  if (args.has("model") && !args.positionals().empty())
    throw UsageError("give MODEL or --model, not both");
  std::vector<std::string> robot_argv = argv;
  if (const auto model = args.value("model")) robot_argv.insert(robot_argv.begin(), *model);
  auto robot_options = robotOptions();
  robot_options.insert({"listen", "seconds", "config", "model", "sen-type"});
  const LoadedRobot robot =
      loadRobot(Arguments(robot_argv, robot_options, {}), /*load_meshes=*/false);

  RsiDoctorSettings settings;
  const std::string listen = args.require("listen");
  const HostPort at =
      hostPort(listen.find(':') == std::string::npos ? ":" + listen : listen, "listen");
  if (at.port == 0) throw UsageError("--listen needs a port other than 0");
  settings.bind_address = at.host;
  settings.port = at.port;
  settings.duration_s = args.number("seconds").value_or(5.0);
  if (const auto type = args.value("sen-type")) settings.sen_type = *type;
  if (const auto file = args.value("config")) {
    settings.config = loadRsiEthernetConfig(*file);
    if (args.has("sen-type")) throw UsageError("--sen-type comes from --config's SENTYPE");
  }
  if (const Result<void> problem = validateRsiDoctorSettings(settings); !problem)
    throw UsageError(problem.error().text());

  const Result<RsiDoctorReport> ran = runRsiDoctor(settings, robot.kinematics);
  if (!ran) throw std::runtime_error(ran.error().text());
  const RsiDoctorReport& report = *ran;
  std::cerr << "rsi-doctor: " << report.verdict << '\n';
  for (const std::string& line : report.details) std::cerr << "  " << line << '\n';
  printJson(reportJson(report));
  return report.ok ? 0 : 3;
}

const CommandRegistrar registrar(
    {{"rsi-doctor", "wait for a KUKA controller and say what is wrong with the RSI connection",
      "usage: handguide-cli rsi-doctor [MODEL] --listen [ADDR:]PORT [--seconds S] "
      "[--config ETHERNET_XML]\n\n"
      "Listens for the controller's RSI packets for S seconds (default 5), answers each with a\n"
      "zero correction and the echoed IPOC (nothing else is ever sent: in RSI_ON(#ABSOLUTE) the\n"
      "robot holds its start pose), then says in one line on stderr, and as JSON on stdout\n"
      "(\"verdict\", \"problems\", \"details\" and the measurements), what is wrong: nothing\n"
      "arrives, packets that are not RSI XML, more than one sender, no <AIPos>, elements other\n"
      "than the configuration lists, rejected answers (the Type), late answers, axes outside\n"
      "MODEL's limits; or all good, with the cycle time, jitter, axes and limit margins.\n"
      "Exit status 0 when all is good, 3 when it found a problem.\n\n"
      "Options:\n"
      "  --listen [ADDR:]PORT  where to listen (ADDR default 0.0.0.0)\n"
      "  --seconds S           how long to listen (default 5)\n"
      "  --config FILE         the controller's ETHERNET configuration (kuka-package writes\n"
      "                        it): its IP_NUMBER, PORT, SENTYPE and elements are checked\n"
      "  --model FILE          the robot model (or MODEL; default the bundled KR 5)\n"
      "  --sen-type T          the answers' Type without --config (default ImFree)\n" +
          robotOptionsHelp(),
      rsiDoctor, 63}});

}  // namespace
}  // namespace hg::cli
