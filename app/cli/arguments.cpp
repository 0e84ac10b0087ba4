#include "app/cli/arguments.hpp"

#include <charconv>
#include <cmath>

namespace hg::cli {

Arguments::Arguments(const std::vector<std::string>& argv, const std::set<std::string>& options,
                     const std::set<std::string>& flags) {
  for (std::size_t i = 0; i < argv.size(); ++i) {
    const std::string& arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      m_help = true;
    } else if (arg.rfind("--", 0) == 0) {
      std::string name = arg.substr(2), inline_value;
      const auto eq = name.find('=');
      const bool has_inline = eq != std::string::npos;
      if (has_inline) {
        inline_value = name.substr(eq + 1);
        name = name.substr(0, eq);
      }
      if (flags.count(name)) {
        m_flags.insert(name);
      } else if (options.count(name)) {
        if (!has_inline && i + 1 >= argv.size())
          throw UsageError("option --" + name + " needs a value");
        m_values[name].push_back(has_inline ? inline_value : argv[++i]);
      } else {
        throw UsageError("unknown option '" + arg + "'");
      }
    } else {
      m_positionals.push_back(arg);
    }
  }
}

const std::string& Arguments::positional(std::size_t i, const std::string& what) const {
  if (i >= m_positionals.size()) throw UsageError("missing " + what);
  return m_positionals[i];
}

std::optional<std::string> Arguments::value(const std::string& name) const {
  const auto it = m_values.find(name);
  if (it == m_values.end()) return std::nullopt;
  return it->second.back();
}

std::vector<std::string> Arguments::values(const std::string& name) const {
  const auto it = m_values.find(name);
  return it == m_values.end() ? std::vector<std::string>{} : it->second;
}

std::optional<double> Arguments::number(const std::string& name) const {
  const auto text = value(name);
  if (!text) return std::nullopt;
  return parseNumber(*text, "--" + name);
}

std::optional<Eigen::VectorXd> Arguments::numbers(const std::string& name, int expected) const {
  const auto text = value(name);
  if (!text) return std::nullopt;
  return parseOptionNumbers(*text, name, expected);
}

Eigen::VectorXd parseOptionNumbers(const std::string& text, const std::string& name, int expected) {
  Eigen::VectorXd list = parseNumberList(text, "--" + name);
  if (expected > 0 && list.size() != expected)
    throw UsageError("--" + name + " needs " + std::to_string(expected) +
                     " comma-separated values, got " + std::to_string(list.size()));
  return list;
}

std::string Arguments::require(const std::string& name) const {
  const auto text = value(name);
  if (!text) throw UsageError("missing required option --" + name);
  return *text;
}

double parseNumber(const std::string& text, const std::string& what) {
  double value = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end || !std::isfinite(value))
    throw UsageError(what + ": '" + text + "' is not a finite number");
  return value;
}

Eigen::VectorXd parseNumberList(const std::string& text, const std::string& what) {
  std::vector<double> values;
  std::size_t start = 0;
  while (true) {
    const auto comma = text.find(',', start);
    values.push_back(parseNumber(text.substr(start, comma - start), what));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return Eigen::Map<Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
}

}  // namespace hg::cli
