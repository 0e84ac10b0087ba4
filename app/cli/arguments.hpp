#pragma once
/// A small command-line parser for handguide-cli: positionals, `--name value` options (repeatable)
/// and flags. Usage errors throw UsageError with one line naming the problem.

#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace hg::cli {

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Arguments {
 public:
  /// `options` take a value, `flags` do not. Throws UsageError on unknown or incomplete input.
  Arguments(const std::vector<std::string>& argv, const std::set<std::string>& options,
            const std::set<std::string>& flags);

  bool help() const { return m_help; }
  const std::vector<std::string>& positionals() const { return m_positionals; }
  /// The i-th positional, or UsageError naming `what`.
  const std::string& positional(std::size_t i, const std::string& what) const;
  bool has(const std::string& name) const { return m_values.count(name) > 0; }
  bool flag(const std::string& name) const { return m_flags.count(name) > 0; }
  std::optional<std::string> value(const std::string& name) const;
  std::vector<std::string> values(const std::string& name) const;
  /// The option parsed as a number; UsageError when it is not one.
  std::optional<double> number(const std::string& name) const;
  /// The option parsed as a comma-separated list of numbers (`expected` > 0 checks the count).
  std::optional<Eigen::VectorXd> numbers(const std::string& name, int expected = 0) const;
  /// The option as a required value.
  std::string require(const std::string& name) const;

 private:
  bool m_help = false;
  std::vector<std::string> m_positionals;
  std::map<std::string, std::vector<std::string>> m_values;
  std::set<std::string> m_flags;
};

/// Parses "1,2.5,-3" strictly; UsageError naming `what` on anything else.
Eigen::VectorXd parseNumberList(const std::string& text, const std::string& what);
/// The value of option `--name` as exactly `expected` numbers (> 0; 0: any count); UsageError
/// "--name needs N comma-separated values, got M" otherwise.
Eigen::VectorXd parseOptionNumbers(const std::string& text, const std::string& name, int expected);
/// Parses one number strictly.
double parseNumber(const std::string& text, const std::string& what);

}  // namespace hg::cli
