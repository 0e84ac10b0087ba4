#include "app/cli/guidance_options.hpp"

#include <limits>

namespace hg::cli {

std::set<std::string> guidanceOptions() {
  return {"gain", "zones", "filter", "max-jump", "deadband", "min-cutoff", "beta"};
}

std::string guidanceOptionsHelp() {
  return "  --gain K             motion scaling factor (default 1)\n"
         "  --zones FACTOR       active-zone inflation when track lines carry no link (default "
         "1.2)\n"
         "  --filter one-euro    smooth hand positions (default: no filter)\n"
         "  --min-cutoff HZ      One Euro minimum cutoff (default 1)\n"
         "  --beta B             One Euro speed coefficient, Hz per m/s (default 10)\n"
         "  --max-jump M         ignore frames that jump more than M metres (default: off)\n"
         "  --deadband M         tremor deadband in metres (default: off)\n";
}

GuidanceSettings guidanceSettings(const Arguments& args) {
  GuidanceSettings settings;
  settings.push_pull.gain = args.number("gain").value_or(1.0);
  settings.zone_factor = args.number("zones").value_or(1.2);
  if (settings.zone_factor <= 0) throw UsageError("--zones must be positive");
  settings.filter.max_jump_m =
      args.number("max-jump").value_or(std::numeric_limits<double>::infinity());
  if (settings.filter.max_jump_m <= 0) throw UsageError("--max-jump must be positive");
  settings.filter.deadband_m = args.number("deadband").value_or(0.0);
  if (settings.filter.deadband_m < 0) throw UsageError("--deadband must not be negative");
  if (const auto filter = args.value("filter")) {
    if (*filter != "one-euro" && *filter != "none")
      throw UsageError("--filter must be one-euro or none, got '" + *filter + "'");
    settings.filter.one_euro = *filter == "one-euro";
  }
  settings.filter.min_cutoff_hz = args.number("min-cutoff").value_or(settings.filter.min_cutoff_hz);
  settings.filter.beta = args.number("beta").value_or(settings.filter.beta);
  return settings;
}

}  // namespace hg::cli
