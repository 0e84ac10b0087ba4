#pragma once
/// The `${...}` expressions of xacro (core/model/xacro.hpp), evaluated as xacro does: as Python.
/// Values have Python's types (bool, int, float, str); the grammar, operators, builtins and math
/// functions are the subset robot descriptions use, with Python's results and error wording.
/// The expander supplies names (properties, macro parameters) and extra functions.

#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace hg::xacro {

using Value = std::variant<bool, long long, double, std::string>;

/// A problem inside one expression; the expander adds the file and line.
struct ExprError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The value of a name, or nullopt when the expander does not know it (a builtin constant such
/// as `pi` is tried next, then it is an error).
using NameLookup = std::function<std::optional<Value>(const std::string&)>;
/// A function the expander provides itself (`xacro.arg`, ...); nullopt leaves the call to the
/// builtins.
using FunctionHook =
    std::function<std::optional<Value>(const std::string&, const std::vector<Value>&)>;

/// Parses and evaluates one expression (the text inside `${}`). Throws ExprError.
Value evaluate(const std::string& expr, NameLookup lookup, FunctionHook hook = {});

/// Python's str() of a value.
std::string toText(const Value& value);
/// xacro's _eval_literal: a property's text becomes an int, float or bool when it reads as one.
Value literal(Value value);
/// xacro's get_boolean_value for if/unless; nullopt when the value is no boolean.
std::optional<bool> toCondition(const Value& value);

bool isSpace(char c);
bool isIdentifier(std::string_view name);
std::string_view trim(std::string_view text);
/// Index of the ')' closing the '(' at `open`, or npos.
size_t closingParen(const std::string& text, size_t open);

}  // namespace hg::xacro
