#include "core/model/xacro.hpp"

#include <tinyxml2.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <variant>
#include <vector>

#include "core/common/error.hpp"

namespace hg {
namespace fs = std::filesystem;
namespace {

using tinyxml2::XMLAttribute;
using tinyxml2::XMLElement;
using tinyxml2::XMLNode;

constexpr int kMaxDepth = 100;      // nesting of macro calls, includes and block insertions
constexpr size_t kShownFrames = 4;  // macro call frames quoted in an error message
// Nesting of one ${...} expression (parentheses, operators, calls): Python's own parser stops at
// 200 nested parentheses. Bounds the recursion of parsing, evaluating and freeing the tree.
constexpr int kMaxExpressionDepth = 200;

// ---------------------------------------------------------------------------------------------
// Values with Python's types, since xacro evaluates ${...} as Python.

using Value = std::variant<bool, long long, double, std::string>;

/// A problem inside one expression; the expander adds the file and line.
struct ExprError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::string typeName(const Value& value) {
  switch (value.index()) {
    case 0:
      return "bool";
    case 1:
      return "int";
    case 2:
      return "float";
    default:
      return "str";
  }
}

/// Python's repr() of a float: shortest round-trip digits, exponent below 1e-4 and from 1e16.
std::string formatFloat(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buffer[64];
  const auto result =
      std::to_chars(buffer, buffer + sizeof(buffer), x, std::chars_format::scientific);
  std::string text(buffer, result.ptr);
  const bool negative = text[0] == '-';
  if (negative) text.erase(0, 1);
  const auto e = text.find('e');
  const int exponent = std::stoi(text.substr(e + 1));
  std::string digits;
  for (char c : text.substr(0, e))
    if (c != '.') digits += c;
  const int point = exponent + 1;  // digits are 0.d1d2... × 10^point
  std::string out;
  if (point <= -4 || point > 16) {
    out = digits.substr(0, 1);
    if (digits.size() > 1) out += "." + digits.substr(1);
    out += exponent < 0 ? "e-" : "e+";
    const int magnitude = std::abs(exponent);
    if (magnitude < 10) out += '0';
    out += std::to_string(magnitude);
  } else if (point <= 0) {
    out = "0." + std::string(static_cast<size_t>(-point), '0') + digits;
  } else if (point >= static_cast<int>(digits.size())) {
    out = digits + std::string(static_cast<size_t>(point) - digits.size(), '0') + ".0";
  } else {
    out = digits.substr(0, static_cast<size_t>(point)) + "." + digits.substr(point);
  }
  return negative ? "-" + out : out;
}

/// Python's str() of a value.
std::string toText(const Value& value) {
  if (const auto* b = std::get_if<bool>(&value)) return *b ? "True" : "False";
  if (const auto* i = std::get_if<long long>(&value)) return std::to_string(*i);
  if (const auto* d = std::get_if<double>(&value)) return formatFloat(*d);
  return std::get<std::string>(value);
}

bool isSpace(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
}
bool isDigit(char c) { return c >= '0' && c <= '9'; }
bool isIdentifierStart(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
}
bool isIdentifierChar(char c) { return isIdentifierStart(c) || isDigit(c); }

bool isIdentifier(std::string_view name) {
  if (name.empty() || !isIdentifierStart(name[0])) return false;
  return std::all_of(name.begin(), name.end(), isIdentifierChar);
}

std::string_view trim(std::string_view text) {
  while (!text.empty() && isSpace(text.front())) text.remove_prefix(1);
  while (!text.empty() && isSpace(text.back())) text.remove_suffix(1);
  return text;
}

/// Python's int(text) for decimal text; nullopt when it is no integer or does not fit.
std::optional<long long> parseInt(std::string_view text) {
  text = trim(text);
  std::string number;
  if (!text.empty() && (text[0] == '+' || text[0] == '-')) {
    if (text[0] == '-') number = "-";
    text.remove_prefix(1);
  }
  if (text.empty() || !std::all_of(text.begin(), text.end(), isDigit)) return std::nullopt;
  number += text;
  long long value = 0;
  const auto result = std::from_chars(number.data(), number.data() + number.size(), value);
  if (result.ec != std::errc() || result.ptr != number.data() + number.size()) return std::nullopt;
  return value;
}

/// Python's float(text), locale-independent; nullopt when it is no number.
std::optional<double> parseFloat(std::string_view text) {
  text = trim(text);
  bool negative = false;
  if (!text.empty() && (text[0] == '+' || text[0] == '-')) {
    negative = text[0] == '-';
    text.remove_prefix(1);
  }
  std::string lower;
  for (char c : text) lower += static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
  const double sign = negative ? -1.0 : 1.0;
  if (lower == "inf" || lower == "infinity") return sign * std::numeric_limits<double>::infinity();
  if (lower == "nan") return std::numeric_limits<double>::quiet_NaN();
  // digits [. digits] [e [+-] digits], at least one mantissa digit.
  size_t i = 0, mantissa_digits = 0, integer_digits = 0;
  while (i < lower.size() && isDigit(lower[i])) ++i, ++mantissa_digits, ++integer_digits;
  if (i < lower.size() && lower[i] == '.') {
    ++i;
    while (i < lower.size() && isDigit(lower[i])) ++i, ++mantissa_digits;
  }
  if (mantissa_digits == 0) return std::nullopt;
  long exponent = 0;
  if (i < lower.size() && lower[i] == 'e') {
    ++i;
    const bool exponent_negative = i < lower.size() && lower[i] == '-';
    if (i < lower.size() && (lower[i] == '+' || lower[i] == '-')) ++i;
    if (i == lower.size() || !isDigit(lower[i])) return std::nullopt;
    while (i < lower.size() && isDigit(lower[i]))
      exponent = std::min(exponent * 10 + (lower[i++] - '0'), 100000L);
    if (exponent_negative) exponent = -exponent;
  }
  if (i != lower.size()) return std::nullopt;
  double value = 0.0;
  const auto result = std::from_chars(lower.data(), lower.data() + lower.size(), value);
  if (result.ec == std::errc::result_out_of_range) {
    // Overflow gives inf and underflow zero, as in Python.
    value = static_cast<long>(integer_digits) + exponent > 0
                ? std::numeric_limits<double>::infinity()
                : 0.0;
  } else if (result.ec != std::errc()) {
    return std::nullopt;
  }
  return sign * value;
}

/// xacro's _eval_literal: a property's text becomes an int, float or bool when it reads as one.
Value literal(Value value) {
  const auto* text = std::get_if<std::string>(&value);
  if (!text) return value;
  if (text->size() >= 2 && text->front() == '\'' && text->back() == '\'')
    return text->substr(1, text->size() - 2);
  if (text->find('_') != std::string::npos) return value;
  if (auto integer = parseInt(*text)) return *integer;
  if (auto real = parseFloat(*text)) return *real;
  if (*text == "true" || *text == "True") return true;
  if (*text == "false" || *text == "False") return false;
  return value;
}

bool truthy(const Value& value) {
  if (const auto* b = std::get_if<bool>(&value)) return *b;
  if (const auto* i = std::get_if<long long>(&value)) return *i != 0;
  if (const auto* d = std::get_if<double>(&value)) return *d != 0.0;
  return !std::get<std::string>(value).empty();
}

/// xacro's get_boolean_value for if/unless; nullopt when the value is no boolean.
std::optional<bool> toCondition(const Value& value) {
  if (const auto* text = std::get_if<std::string>(&value)) {
    if (*text == "true" || *text == "True") return true;
    if (*text == "false" || *text == "False") return false;
    if (auto integer = parseInt(*text)) return *integer != 0;
    return std::nullopt;
  }
  return truthy(value);
}

struct Number {
  bool integral = true;
  long long i = 0;
  double f = 0.0;
  double real() const { return integral ? static_cast<double>(i) : f; }
};

std::optional<Number> toNumber(const Value& value) {
  if (const auto* b = std::get_if<bool>(&value)) return Number{true, *b ? 1 : 0, 0.0};
  if (const auto* i = std::get_if<long long>(&value)) return Number{true, *i, 0.0};
  if (const auto* d = std::get_if<double>(&value)) return Number{false, 0, *d};
  return std::nullopt;
}

// ---------------------------------------------------------------------------------------------
// Expressions: a tokenizer, a recursive-descent parser into a small tree, and an evaluator.

enum class TokenKind { Number, String, Name, Symbol, End };

struct Token {
  TokenKind kind = TokenKind::End;
  std::string text;
  Value value;
};

std::vector<Token> tokenize(const std::string& expr) {
  std::vector<Token> tokens;
  const size_t n = expr.size();
  size_t i = 0;
  while (i < n) {
    const char c = expr[i];
    if (isSpace(c)) {
      ++i;
    } else if (isDigit(c) || (c == '.' && i + 1 < n && isDigit(expr[i + 1]))) {
      const size_t start = i;
      bool is_float = false;
      while (i < n && isDigit(expr[i])) ++i;
      if (i < n && expr[i] == '.') {
        is_float = true;
        ++i;
        while (i < n && isDigit(expr[i])) ++i;
      }
      if (i < n && (expr[i] == 'e' || expr[i] == 'E')) {
        size_t j = i + 1;
        if (j < n && (expr[j] == '+' || expr[j] == '-')) ++j;
        if (j < n && isDigit(expr[j])) {
          is_float = true;
          i = j;
          while (i < n && isDigit(expr[i])) ++i;
        }
      }
      if (i < n && isIdentifierChar(expr[i]))
        throw ExprError("invalid number '" + expr.substr(start, i - start + 1) + "'");
      const std::string text = expr.substr(start, i - start);
      Value value;
      if (auto integer = is_float ? std::nullopt : parseInt(text))
        value = *integer;
      else
        value = parseFloat(text).value_or(0.0);
      tokens.push_back({TokenKind::Number, text, value});
    } else if (c == '\'' || c == '"') {
      std::string text;
      size_t j = i + 1;
      for (; j < n && expr[j] != c; ++j) {
        if (expr[j] == '\\' && j + 1 < n) {
          const char escaped = expr[++j];
          text += escaped == 'n' ? '\n' : escaped == 't' ? '\t' : escaped;
        } else {
          text += expr[j];
        }
      }
      if (j >= n) throw ExprError("unterminated string");
      tokens.push_back({TokenKind::String, expr.substr(i, j + 1 - i), text});
      i = j + 1;
    } else if (isIdentifierStart(c)) {
      const size_t start = i;
      while (i < n && isIdentifierChar(expr[i])) ++i;
      while (i + 1 < n && expr[i] == '.' && isIdentifierStart(expr[i + 1])) {
        ++i;
        while (i < n && isIdentifierChar(expr[i])) ++i;
      }
      tokens.push_back({TokenKind::Name, expr.substr(start, i - start), {}});
    } else {
      static const char* const two_char[] = {"**", "//", "==", "!=", "<=", ">="};
      std::string symbol;
      for (const char* op : two_char)
        if (expr.compare(i, 2, op) == 0) symbol = op;
      if (symbol.empty() && std::string_view("+-*/%()<>,").find(c) != std::string_view::npos)
        symbol = std::string(1, c);
      if (symbol.empty()) throw ExprError(std::string("unsupported character '") + c + "'");
      tokens.push_back({TokenKind::Symbol, symbol, {}});
      i += symbol.size();
    }
  }
  tokens.push_back({TokenKind::End, "", {}});
  return tokens;
}

struct Expr;
using ExprPtr = std::unique_ptr<Expr>;

struct Expr {
  enum class Kind { Constant, Name, Unary, Binary, And, Or, Not, Compare, Conditional, Call };
  Kind kind = Kind::Constant;
  Value value;                   ///< Constant
  std::string name;              ///< Name, Call, or the operator of Unary and Binary
  std::vector<std::string> ops;  ///< Compare: the operators between args
  std::vector<ExprPtr> args;
  int depth = 1;  ///< levels of the tree below and including this node
};

[[noreturn]] void tooDeep() {
  throw ExprError("nested deeper than " + std::to_string(kMaxExpressionDepth) + " levels");
}

ExprPtr makeExpr(Expr::Kind kind, std::string name, std::vector<ExprPtr> args) {
  auto expr = std::make_unique<Expr>();
  expr->kind = kind;
  expr->name = std::move(name);
  for (const ExprPtr& arg : args) expr->depth = std::max(expr->depth, arg->depth + 1);
  if (expr->depth > kMaxExpressionDepth) tooDeep();
  expr->args = std::move(args);
  return expr;
}

template <typename... Args>
std::vector<ExprPtr> exprList(Args&&... args) {
  std::vector<ExprPtr> list;
  (list.push_back(std::forward<Args>(args)), ...);
  return list;
}

/// Python expression grammar, restricted to what robot descriptions use.
class Parser {
 public:
  explicit Parser(std::vector<Token> tokens) : m_tokens(std::move(tokens)) {}

  ExprPtr parse() {
    ExprPtr expr = conditional();
    if (peek().kind != TokenKind::End) unexpected();
    return expr;
  }

 private:
  const Token& peek() const { return m_tokens[m_pos]; }
  bool isSymbol(std::string_view s) const {
    return peek().kind == TokenKind::Symbol && peek().text == s;
  }
  bool isKeyword(std::string_view s) const {
    return peek().kind == TokenKind::Name && peek().text == s;
  }
  [[noreturn]] void unexpected() const {
    if (peek().kind == TokenKind::End) throw ExprError("unexpected end of expression");
    throw ExprError("unexpected '" + peek().text + "'");
  }

  /// Counts the parser's recursion (parentheses, unary operators, `not`, nested conditionals).
  struct Nesting {
    explicit Nesting(int& depth) : m_depth(depth) {
      if (++m_depth > kMaxExpressionDepth) tooDeep();
    }
    ~Nesting() { --m_depth; }
    int& m_depth;
  };

  ExprPtr conditional() {
    const Nesting nesting(m_depth);
    ExprPtr then_value = orTest();
    if (!isKeyword("if")) return then_value;
    ++m_pos;
    ExprPtr condition = orTest();
    if (!isKeyword("else")) throw ExprError("expected 'else' in conditional expression");
    ++m_pos;
    ExprPtr else_value = conditional();
    return makeExpr(Expr::Kind::Conditional, "",
                    exprList(std::move(condition), std::move(then_value), std::move(else_value)));
  }

  ExprPtr orTest() {
    ExprPtr first = andTest();
    if (!isKeyword("or")) return first;
    auto expr = makeExpr(Expr::Kind::Or, "", exprList(std::move(first)));
    while (isKeyword("or")) {
      ++m_pos;
      expr->args.push_back(andTest());
    }
    return expr;
  }

  ExprPtr andTest() {
    ExprPtr first = notTest();
    if (!isKeyword("and")) return first;
    auto expr = makeExpr(Expr::Kind::And, "", exprList(std::move(first)));
    while (isKeyword("and")) {
      ++m_pos;
      expr->args.push_back(notTest());
    }
    return expr;
  }

  ExprPtr notTest() {
    if (!isKeyword("not")) return comparison();
    const Nesting nesting(m_depth);
    ++m_pos;
    return makeExpr(Expr::Kind::Not, "", exprList(notTest()));
  }

  bool isComparison() const {
    return isSymbol("==") || isSymbol("!=") || isSymbol("<") || isSymbol("<=") || isSymbol(">") ||
           isSymbol(">=");
  }

  ExprPtr comparison() {
    ExprPtr first = arith();
    if (isKeyword("in") || isKeyword("is"))
      throw ExprError("operator '" + peek().text + "' is not supported");
    if (!isComparison()) return first;
    auto expr = makeExpr(Expr::Kind::Compare, "", exprList(std::move(first)));
    while (isComparison()) {
      expr->ops.push_back(peek().text);
      ++m_pos;
      expr->args.push_back(arith());
    }
    return expr;
  }

  ExprPtr arith() {
    ExprPtr left = term();
    while (isSymbol("+") || isSymbol("-")) {
      std::string op = peek().text;
      ++m_pos;
      left = makeExpr(Expr::Kind::Binary, op, exprList(std::move(left), term()));
    }
    return left;
  }

  ExprPtr term() {
    ExprPtr left = factor();
    while (isSymbol("*") || isSymbol("/") || isSymbol("//") || isSymbol("%")) {
      std::string op = peek().text;
      ++m_pos;
      left = makeExpr(Expr::Kind::Binary, op, exprList(std::move(left), factor()));
    }
    return left;
  }

  ExprPtr factor() {
    if (isSymbol("-") || isSymbol("+")) {
      const Nesting nesting(m_depth);
      std::string op = peek().text;
      ++m_pos;
      return makeExpr(Expr::Kind::Unary, op, exprList(factor()));
    }
    return power();
  }

  ExprPtr power() {
    ExprPtr base = atom();
    if (!isSymbol("**")) return base;
    const Nesting nesting(m_depth);
    ++m_pos;
    return makeExpr(Expr::Kind::Binary, "**", exprList(std::move(base), factor()));
  }

  ExprPtr atom() {
    const Token& token = peek();
    if (token.kind == TokenKind::Number) {
      auto expr = makeExpr(Expr::Kind::Constant, "", {});
      expr->value = token.value;
      ++m_pos;
      return expr;
    }
    if (token.kind == TokenKind::String) {
      std::string text;
      while (peek().kind == TokenKind::String)
        text += std::get<std::string>(m_tokens[m_pos++].value);
      auto expr = makeExpr(Expr::Kind::Constant, "", {});
      expr->value = text;
      return expr;
    }
    if (token.kind == TokenKind::Name) {
      static const std::set<std::string> keywords = {"and", "or",   "not",    "if",    "else",
                                                     "in",  "is",   "lambda", "for",   "None",
                                                     "def", "from", "import", "yield", "await"};
      if (token.text == "True" || token.text == "False") {
        auto expr = makeExpr(Expr::Kind::Constant, "", {});
        expr->value = token.text == "True";
        ++m_pos;
        return expr;
      }
      if (keywords.count(token.text)) {
        if (token.text == "None" || token.text == "lambda")
          throw ExprError("'" + token.text + "' is not supported");
        unexpected();
      }
      std::string name = token.text;
      ++m_pos;
      if (!isSymbol("(")) return makeExpr(Expr::Kind::Name, name, {});
      ++m_pos;
      auto call = makeExpr(Expr::Kind::Call, name, {});
      if (!isSymbol(")")) {
        call->args.push_back(conditional());
        while (isSymbol(",")) {
          ++m_pos;
          call->args.push_back(conditional());
        }
      }
      if (!isSymbol(")")) unexpected();
      ++m_pos;
      return call;
    }
    if (isSymbol("(")) {
      ++m_pos;
      ExprPtr inner = conditional();
      if (isSymbol(",")) throw ExprError("tuples are not supported");
      if (!isSymbol(")")) unexpected();
      ++m_pos;
      return inner;
    }
    unexpected();
  }

  std::vector<Token> m_tokens;
  size_t m_pos = 0;
  int m_depth = 0;
};

long long checkedInt(bool overflow, long long value) {
  if (overflow) throw ExprError("integer overflow");
  return value;
}

long long multiply(long long a, long long b) {
  long long r = 0;
  const bool overflow = __builtin_mul_overflow(a, b, &r);
  return checkedInt(overflow, r);
}

/// Python's float floor division and modulo (Objects/floatobject.c float_divmod).
std::pair<double, double> floatDivmod(double x, double y) {
  double mod = std::fmod(x, y);
  double div = (x - mod) / y;
  if (mod != 0.0) {
    if ((y < 0) != (mod < 0)) {
      mod += y;
      div -= 1.0;
    }
  } else {
    mod = std::copysign(0.0, y);
  }
  double floordiv = 0.0;
  if (div != 0.0) {
    floordiv = std::floor(div);
    if (div - floordiv > 0.5) floordiv += 1.0;
  } else {
    floordiv = std::copysign(0.0, x / y);
  }
  return {floordiv, mod};
}

Value intBinary(const std::string& op, long long a, long long b) {
  long long r = 0;
  if (op == "+") {
    const bool overflow = __builtin_add_overflow(a, b, &r);
    return checkedInt(overflow, r);
  }
  if (op == "-") {
    const bool overflow = __builtin_sub_overflow(a, b, &r);
    return checkedInt(overflow, r);
  }
  if (op == "*") return multiply(a, b);
  if (op == "/") {
    if (b == 0) throw ExprError("division by zero");
    return static_cast<double>(a) / static_cast<double>(b);
  }
  if (op == "//" || op == "%") {
    if (b == 0) throw ExprError("division by zero");
    if (a == std::numeric_limits<long long>::min() && b == -1) throw ExprError("integer overflow");
    long long quotient = a / b, remainder = a % b;
    if (remainder != 0 && ((remainder < 0) != (b < 0))) {
      quotient -= 1;
      remainder += b;
    }
    return op == "//" ? quotient : remainder;
  }
  // "**"
  if (b < 0) {
    if (a == 0) throw ExprError("0.0 cannot be raised to a negative power");
    return std::pow(static_cast<double>(a), static_cast<double>(b));
  }
  long long result = 1, base = a;
  for (long long e = b; e > 0; e >>= 1) {
    if (e & 1) result = multiply(result, base);
    if (e > 1) base = multiply(base, base);
  }
  return result;
}

Value floatBinary(const std::string& op, double a, double b) {
  if (op == "+") return a + b;
  if (op == "-") return a - b;
  if (op == "*") return a * b;
  if (op == "/") {
    if (b == 0.0) throw ExprError("division by zero");
    return a / b;
  }
  if (op == "//" || op == "%") {
    if (b == 0.0) throw ExprError("division by zero");
    const auto [quotient, remainder] = floatDivmod(a, b);
    return op == "//" ? quotient : remainder;
  }
  // "**"
  if (a == 0.0 && b < 0.0) throw ExprError("0.0 cannot be raised to a negative power");
  if (a < 0.0 && std::isfinite(b) && b != std::floor(b))
    throw ExprError("negative number cannot be raised to a fractional power");
  const double result = std::pow(a, b);
  if (std::isinf(result) && std::isfinite(a) && std::isfinite(b))
    throw ExprError("numerical result out of range");
  return result;
}

Value binary(const std::string& op, const Value& a, const Value& b) {
  const auto* sa = std::get_if<std::string>(&a);
  const auto* sb = std::get_if<std::string>(&b);
  if (op == "+" && sa && sb) return *sa + *sb;
  const auto x = toNumber(a);
  const auto y = toNumber(b);
  if (op == "*" && (sa != nullptr) != (sb != nullptr)) {
    const auto& count = sa ? y : x;
    if (count && count->integral) {
      std::string text;
      for (long long k = 0; k < std::min(count->i, 100000LL); ++k) text += sa ? *sa : *sb;
      return text;
    }
  }
  if (!x || !y)
    throw ExprError("unsupported operand types for " + op + ": '" + typeName(a) + "' and '" +
                    typeName(b) + "'");
  if (x->integral && y->integral) return intBinary(op, x->i, y->i);
  return floatBinary(op, x->real(), y->real());
}

Value unary(const std::string& op, const Value& a) {
  const auto x = toNumber(a);
  if (!x) throw ExprError("bad operand type for unary " + op + ": '" + typeName(a) + "'");
  if (op == "+") return x->integral ? Value(x->i) : Value(x->f);
  if (!x->integral) return -x->f;
  if (x->i == std::numeric_limits<long long>::min()) throw ExprError("integer overflow");
  return -x->i;
}

bool compare(const std::string& op, const Value& a, const Value& b) {
  const auto x = toNumber(a);
  const auto y = toNumber(b);
  const auto* sa = std::get_if<std::string>(&a);
  const auto* sb = std::get_if<std::string>(&b);
  int order = 0;
  if (x && y) {
    if (x->integral && y->integral) {
      order = x->i < y->i ? -1 : x->i > y->i ? 1 : 0;
    } else {
      const double p = x->real(), q = y->real();
      if (std::isnan(p) || std::isnan(q)) return op == "!=";
      order = p < q ? -1 : p > q ? 1 : 0;
    }
  } else if (sa && sb) {
    const int c = sa->compare(*sb);
    order = c < 0 ? -1 : c > 0 ? 1 : 0;
  } else {
    if (op == "==") return false;
    if (op == "!=") return true;
    throw ExprError("'" + op + "' not supported between '" + typeName(a) + "' and '" + typeName(b) +
                    "'");
  }
  if (op == "==") return order == 0;
  if (op == "!=") return order != 0;
  if (op == "<") return order < 0;
  if (op == "<=") return order <= 0;
  if (op == ">") return order > 0;
  return order >= 0;
}

std::optional<Value> builtinConstant(const std::string& name) {
  const double pi = 3.141592653589793;
  if (name == "pi") return pi;
  if (name == "e") return 2.718281828459045;
  if (name == "tau") return 2.0 * pi;
  if (name == "inf") return std::numeric_limits<double>::infinity();
  if (name == "nan") return std::numeric_limits<double>::quiet_NaN();
  if (name == "true") return true;
  if (name == "false") return false;
  return std::nullopt;
}

/// A float result of a math function, raising Python's errors for NaN or overflow.
Value mathResult(double result, const std::vector<Value>& args) {
  bool finite_args = true, nan_args = false;
  for (const auto& arg : args) {
    const double x = toNumber(arg)->real();
    finite_args = finite_args && std::isfinite(x);
    nan_args = nan_args || std::isnan(x);
  }
  if (std::isnan(result) && !nan_args) throw ExprError("math domain error");
  if (std::isinf(result) && finite_args) throw ExprError("math range error");
  return result;
}

Value integralResult(double x) {
  if (!std::isfinite(x)) throw ExprError("cannot convert " + formatFloat(x) + " to integer");
  if (x < -9.2e18 || x > 9.2e18) throw ExprError("integer overflow");
  return static_cast<long long>(x);
}

/// Python builtins and math functions (math.floor/ceil return int, as in Python 3).
Value callFunction(const std::string& qualified, const std::vector<Value>& args) {
  const std::string name = qualified.rfind("math.", 0) == 0 ? qualified.substr(5) : qualified;
  auto arity = [&](size_t low, size_t high) {
    if (args.size() >= low && args.size() <= high) return;
    const std::string count =
        low == high ? std::to_string(low) : std::to_string(low) + " to " + std::to_string(high);
    throw ExprError(name + "() takes " + count + " argument" + (high == 1 ? "" : "s") + ", got " +
                    std::to_string(args.size()));
  };
  auto real = [&](size_t k) {
    const auto x = toNumber(args[k]);
    if (!x) throw ExprError(name + "() needs a number, not '" + typeName(args[k]) + "'");
    return x->real();
  };
  static const std::map<std::string, double (*)(double)> unary_math = {
      {"sin", [](double x) { return std::sin(x); }},
      {"cos", [](double x) { return std::cos(x); }},
      {"tan", [](double x) { return std::tan(x); }},
      {"asin", [](double x) { return std::asin(x); }},
      {"acos", [](double x) { return std::acos(x); }},
      {"atan", [](double x) { return std::atan(x); }},
      {"sinh", [](double x) { return std::sinh(x); }},
      {"cosh", [](double x) { return std::cosh(x); }},
      {"tanh", [](double x) { return std::tanh(x); }},
      {"sqrt", [](double x) { return std::sqrt(x); }},
      {"exp", [](double x) { return std::exp(x); }},
      {"fabs", [](double x) { return std::fabs(x); }},
      // Python's math.radians/degrees multiply by a rounded constant; match them bit for bit.
      {"radians", [](double x) { return x * (3.141592653589793 / 180.0); }},
      {"degrees", [](double x) { return x * (180.0 / 3.141592653589793); }},
  };
  if (const auto it = unary_math.find(name); it != unary_math.end()) {
    arity(1, 1);
    return mathResult(it->second(real(0)), args);
  }
  if (name == "log" || name == "log10" || name == "log2") {
    arity(1, name == "log" ? 2 : 1);
    if (real(0) <= 0.0 || (args.size() == 2 && real(1) <= 0.0))
      throw ExprError("math domain error");
    if (name == "log10") return std::log10(real(0));
    if (name == "log2") return std::log2(real(0));
    if (args.size() == 1) return std::log(real(0));
    if (real(1) == 1.0) throw ExprError("division by zero");
    return std::log(real(0)) / std::log(real(1));
  }
  if (name == "atan2" || name == "hypot" || name == "fmod" || name == "copysign") {
    arity(2, 2);
    const double x = real(0), y = real(1);
    if (name == "atan2") return std::atan2(x, y);
    if (name == "hypot") return mathResult(std::hypot(x, y), args);
    if (name == "copysign") return std::copysign(x, y);
    return mathResult(std::fmod(x, y), args);
  }
  if (name == "pow") {
    arity(2, 2);
    const double x = real(0), y = real(1);
    if ((x == 0.0 && y < 0.0) || (x < 0.0 && std::isfinite(y) && y != std::floor(y)))
      throw ExprError("math domain error");
    return mathResult(std::pow(x, y), args);
  }
  if (name == "floor" || name == "ceil" || name == "trunc") {
    arity(1, 1);
    const auto x = toNumber(args[0]);
    if (!x) throw ExprError(name + "() needs a number, not '" + typeName(args[0]) + "'");
    if (x->integral) return x->i;
    return integralResult(name == "floor"  ? std::floor(x->f)
                          : name == "ceil" ? std::ceil(x->f)
                                           : std::trunc(x->f));
  }
  if (name == "abs") {
    arity(1, 1);
    const auto x = toNumber(args[0]);
    if (!x) throw ExprError("abs() needs a number, not '" + typeName(args[0]) + "'");
    if (!x->integral) return std::fabs(x->f);
    return unary(x->i < 0 ? "-" : "+", x->i);
  }
  if (name == "round") {
    arity(1, 2);
    const auto x = toNumber(args[0]);
    if (!x) throw ExprError("round() needs a number, not '" + typeName(args[0]) + "'");
    if (args.size() == 1) return x->integral ? Value(x->i) : integralResult(std::nearbyint(x->f));
    const auto digits = toNumber(args[1]);
    if (!digits || !digits->integral) throw ExprError("round() needs an integer number of digits");
    if (x->integral && digits->i >= 0) return x->i;
    const double scale = std::pow(10.0, static_cast<double>(digits->i));
    return std::nearbyint(x->real() * scale) / scale;
  }
  if (name == "min" || name == "max") {
    if (args.size() < 2) throw ExprError(name + "() needs at least 2 arguments");
    Value best = args[0];
    for (size_t k = 1; k < args.size(); ++k)
      if (compare(name == "min" ? "<" : ">", args[k], best)) best = args[k];
    return best;
  }
  if (name == "int") {
    arity(1, 1);
    if (const auto* text = std::get_if<std::string>(&args[0])) {
      if (auto integer = parseInt(*text)) return *integer;
      throw ExprError("invalid literal for int(): '" + *text + "'");
    }
    const auto x = toNumber(args[0]);
    return x->integral ? Value(x->i) : integralResult(std::trunc(x->f));
  }
  if (name == "float") {
    arity(1, 1);
    if (const auto* text = std::get_if<std::string>(&args[0])) {
      if (auto real_value = parseFloat(*text)) return *real_value;
      throw ExprError("could not convert string to float: '" + *text + "'");
    }
    return toNumber(args[0])->real();
  }
  if (name == "str") {
    arity(1, 1);
    return toText(args[0]);
  }
  if (name == "bool") {
    arity(1, 1);
    return truthy(args[0]);
  }
  if (name == "len") {
    arity(1, 1);
    const auto* text = std::get_if<std::string>(&args[0]);
    if (!text) throw ExprError("len() needs a string, not '" + typeName(args[0]) + "'");
    return static_cast<long long>(text->size());
  }
  if (name == "isnan" || name == "isinf" || name == "isfinite") {
    arity(1, 1);
    const double x = real(0);
    return name == "isnan" ? std::isnan(x) : name == "isinf" ? std::isinf(x) : std::isfinite(x);
  }
  throw ExprError("unsupported function '" + qualified + "'");
}

using NameLookup = std::function<std::optional<Value>(const std::string&)>;
using FunctionHook =
    std::function<std::optional<Value>(const std::string&, const std::vector<Value>&)>;

class Evaluator {
 public:
  Evaluator(NameLookup lookup, FunctionHook hook)
      : m_lookup(std::move(lookup)), m_hook(std::move(hook)) {}

  Value eval(const Expr& expr) {
    switch (expr.kind) {
      case Expr::Kind::Constant:
        return expr.value;
      case Expr::Kind::Name:
        return name(expr.name);
      case Expr::Kind::Unary:
        return unary(expr.name, eval(*expr.args[0]));
      case Expr::Kind::Binary:
        return binary(expr.name, eval(*expr.args[0]), eval(*expr.args[1]));
      case Expr::Kind::And:
      case Expr::Kind::Or: {
        Value value;
        for (const auto& arg : expr.args) {
          value = eval(*arg);
          if (truthy(value) == (expr.kind == Expr::Kind::Or)) return value;
        }
        return value;
      }
      case Expr::Kind::Not:
        return !truthy(eval(*expr.args[0]));
      case Expr::Kind::Compare: {
        Value left = eval(*expr.args[0]);
        for (size_t k = 0; k < expr.ops.size(); ++k) {
          Value right = eval(*expr.args[k + 1]);
          if (!compare(expr.ops[k], left, right)) return false;
          left = std::move(right);
        }
        return true;
      }
      case Expr::Kind::Conditional:
        return truthy(eval(*expr.args[0])) ? eval(*expr.args[1]) : eval(*expr.args[2]);
      case Expr::Kind::Call: {
        std::vector<Value> args;
        for (const auto& arg : expr.args) args.push_back(eval(*arg));
        if (m_hook)
          if (auto result = m_hook(expr.name, args)) return *result;
        return callFunction(expr.name, args);
      }
    }
    throw ExprError("internal error: unknown expression");
  }

 private:
  Value name(const std::string& name) {
    if (auto value = m_lookup(name)) return *value;
    if (auto constant = builtinConstant(name)) return *constant;
    if (name.rfind("math.", 0) == 0)
      if (auto constant = builtinConstant(name.substr(5))) return *constant;
    throw ExprError("undefined property '" + name + "'");
  }

  NameLookup m_lookup;
  FunctionHook m_hook;
};

Value evaluate(const std::string& expr, NameLookup lookup, FunctionHook hook = {}) {
  Parser parser(tokenize(expr));
  const ExprPtr tree = parser.parse();
  Evaluator evaluator(std::move(lookup), std::move(hook));
  return evaluator.eval(*tree);
}

/// Index of the ')' closing the '(' at `open`, or npos.
size_t closingParen(const std::string& text, size_t open) {
  int level = 0;
  for (size_t i = open; i < text.size(); ++i) {
    if (text[i] == '(') ++level;
    if (text[i] == ')' && --level == 0) return i;
  }
  return std::string::npos;
}

// ---------------------------------------------------------------------------------------------
// The document side: files, scopes, macros, blocks.

bool isXacroUri(std::string_view uri) {
  return uri.find("ros.org/wiki/xacro") != std::string_view::npos ||
         uri.find("wiki.ros.org/xacro") != std::string_view::npos;
}

/// Whether `prefix` names the xacro namespace where `node` stands ("xacro" always does).
bool isXacroPrefix(const XMLNode& node, const std::string& prefix) {
  if (prefix == "xacro") return true;
  const std::string attribute = "xmlns:" + prefix;
  for (const XMLNode* n = &node; n; n = n->Parent())
    if (const XMLElement* element = n->ToElement())
      if (const char* uri = element->Attribute(attribute.c_str())) return isXacroUri(uri);
  return false;
}

/// The xacro prefix of a qualified name, if it has one.
std::optional<std::string> xacroPrefix(const XMLElement& element, std::string_view qualified) {
  const auto colon = qualified.find(':');
  if (colon == std::string_view::npos) return std::nullopt;
  std::string prefix(qualified.substr(0, colon));
  if (prefix == "xmlns" || !isXacroPrefix(element, prefix)) return std::nullopt;
  return prefix;
}

/// One parsed input file, kept alive while its macros may still be called.
struct SourceFile {
  fs::path path;
  tinyxml2::XMLDocument doc{true, tinyxml2::PRESERVE_WHITESPACE};
};

struct Scope;

struct Property {
  std::string name;
  std::string text;            ///< the unevaluated value
  std::optional<Value> value;  ///< once evaluated (properties are evaluated lazily)
  const SourceFile* file = nullptr;
  int line = 0;
  Scope* owner = nullptr;  ///< the scope the value is evaluated in
};

/// What insert_block inserts: expanded output (file null) or unexpanded source.
struct Block {
  const XMLElement* element = nullptr;
  const SourceFile* file = nullptr;
};

struct MacroParam {
  std::string name;
  int stars = 0;         ///< 1: *block, 2: **block
  bool forward = false;  ///< ^ : take the value from the outer scope when it has one
  bool has_default = false;
  std::string default_text;
};

struct Macro {
  std::string name;
  std::vector<MacroParam> params;
  const XMLElement* element = nullptr;
  const SourceFile* file = nullptr;
  Scope* scope = nullptr;  ///< where it was defined
};

/// Names visible at one point. Macro bodies see their parameters, then their caller's names
/// (xacro's dynamic scoping), then the names where the macro was defined.
struct Scope {
  Scope* parent = nullptr;
  Scope* lexical = nullptr;
  std::map<std::string, Property> properties;
  std::map<std::string, Block> blocks;
  std::map<std::string, std::shared_ptr<const Macro>> macros;
  std::map<std::string, std::unique_ptr<Scope>> namespaces;  ///< include ns="..."
};

/// The first scope along the dynamic chain, then along the definition scopes of the running
/// macros, for which `pick` finds something. Each scope is visited once.
template <typename Pick>
auto searchScopes(Scope* scope, const Pick& pick) -> decltype(pick(scope)) {
  for (Scope* s = scope; s; s = s->parent)
    if (auto found = pick(s)) return found;
  std::vector<Scope*> seen;
  for (Scope* s = scope; s; s = s->parent) seen.push_back(s);
  for (size_t k = 0; k < seen.size(); ++k) {
    for (Scope* s = seen[k]->lexical; s; s = s->parent) {
      if (std::find(seen.begin(), seen.end(), s) != seen.end()) continue;
      seen.push_back(s);
      if (auto found = pick(s)) return found;
    }
  }
  return {};
}

/// The scope a dotted name "a.b.c" points into (namespaces a and b), and the last part "c".
Scope* namespaceOf(Scope& scope, const std::string& dotted, std::string& last) {
  std::vector<std::string> parts;
  std::stringstream stream(dotted);
  for (std::string part; std::getline(stream, part, '.');) parts.push_back(part);
  if (parts.size() < 2) return nullptr;
  last = parts.back();
  Scope* ns = searchScopes(&scope, [&](Scope* s) -> Scope* {
    const auto it = s->namespaces.find(parts[0]);
    return it == s->namespaces.end() ? nullptr : it->second.get();
  });
  for (size_t k = 1; ns && k + 1 < parts.size(); ++k) {
    const auto it = ns->namespaces.find(parts[k]);
    ns = it == ns->namespaces.end() ? nullptr : it->second.get();
  }
  return ns;
}

/// xacro's macro params syntax: "a b:=1 c:=^ d:=^|2 e:='x y' *origin **content".
std::vector<MacroParam> parseParams(const std::string& text) {
  std::vector<MacroParam> params;
  std::set<std::string> seen;
  size_t i = 0;
  const size_t n = text.size();
  auto skipSpace = [&] {
    while (i < n && isSpace(text[i])) ++i;
  };
  while (true) {
    skipSpace();
    if (i >= n) break;
    const size_t start = i;
    while (i < n && !isSpace(text[i]) && text[i] != ':' && text[i] != '=') ++i;
    std::string name = text.substr(start, i - start);
    MacroParam param;
    while (param.stars < 2 && !name.empty() && name[0] == '*') {
      ++param.stars;
      name.erase(0, 1);
    }
    if (!isIdentifier(name))
      throw ExprError("invalid parameter name '" + text.substr(start, i - start) + "'");
    param.name = name;
    const size_t after_name = i;
    skipSpace();
    if (text.compare(i, 2, ":=") == 0 || (i < n && text[i] == '=')) {
      i += text[i] == ':' ? 2 : 1;
      skipSpace();
      if (i < n && text[i] == '^') {
        param.forward = true;
        ++i;
        if (i < n && text[i] == '|') ++i;
      }
      const size_t value_start = i;
      while (i < n && !isSpace(text[i])) {
        if (text[i] == '\'' || text[i] == '"') {
          const auto close = text.find(text[i], i + 1);
          if (close == std::string::npos)
            throw ExprError("unterminated quote in the default of '" + name + "'");
          i = close + 1;
        } else {
          ++i;
        }
      }
      param.default_text = text.substr(value_start, i - value_start);
      param.has_default = !param.default_text.empty();
    } else {
      i = after_name;
    }
    if (param.stars > 0 && (param.has_default || param.forward))
      throw ExprError("block parameter '" + std::string(param.stars, '*') + name +
                      "' cannot have a default");
    if (!seen.insert(name).second) throw ExprError("duplicate parameter '" + name + "'");
    params.push_back(std::move(param));
  }
  return params;
}

std::string describeXmlError(const tinyxml2::XMLDocument& doc) {
  switch (doc.ErrorID()) {
    case tinyxml2::XML_ERROR_EMPTY_DOCUMENT:
      return "empty document";
    case tinyxml2::XML_ERROR_MISMATCHED_ELEMENT: {
      // ErrorStr() ends in "XMLElement name=<name>", the element left unclosed.
      const std::string detail = doc.ErrorStr();
      const auto name = detail.rfind("name=");
      if (name == std::string::npos) return "mismatched closing tag";
      return "<" + detail.substr(name + 5) + "> has a mismatched closing tag";
    }
    case tinyxml2::XML_ERROR_PARSING_ELEMENT:
      return "malformed element";
    case tinyxml2::XML_ERROR_PARSING_ATTRIBUTE:
      return "malformed attribute";
    case tinyxml2::XML_ERROR_PARSING_TEXT:
      return "malformed text";
    case tinyxml2::XML_ERROR_PARSING_COMMENT:
      return "malformed comment";
    case tinyxml2::XML_ERROR_PARSING_CDATA:
      return "malformed CDATA section";
    case tinyxml2::XML_ERROR_PARSING_DECLARATION:
      return "malformed declaration";
    default:
      return doc.ErrorName();
  }
}

class Expander {
 public:
  Expander(const PackageResolver& resolver, const XacroSettings& settings)
      : m_resolver(resolver), m_args(settings.args) {}

  std::string run(const fs::path& file);

 private:
  /// Where a piece of text stands, for error messages.
  struct Where {
    const SourceFile* file = nullptr;
    int line = 0;
    std::string element;
    std::string attribute;
  };
  struct Frame {
    std::string macro;
    const SourceFile* file = nullptr;
    int line = 0;
  };
  /// Counts nesting of macro calls, includes and block insertions; pops on scope exit.
  class Nesting {
   public:
    Nesting(Expander& expander, const Where& where, const std::string& what)
        : m_expander(expander) {
      if (++m_expander.m_depth > kMaxDepth)
        m_expander.fail(where, what + " nested deeper than " + std::to_string(kMaxDepth) +
                                   " levels (endless recursion?)");
    }
    ~Nesting() { --m_expander.m_depth; }
    Nesting(const Nesting&) = delete;
    Nesting& operator=(const Nesting&) = delete;

   private:
    Expander& m_expander;
  };

  [[noreturn]] void fail(const std::string& file, int line, const std::string& element,
                         std::string problem) const;
  [[noreturn]] void fail(const Where& where, const std::string& problem) const;
  Where at(const XMLElement& element, const SourceFile& file,
           const std::string& attribute = "") const;
  std::string required(const XMLElement& element, const SourceFile& file, const char* name) const;

  const SourceFile& load(const fs::path& path);
  void expandChildren(const XMLNode& parent, const SourceFile& file, Scope& scope, XMLNode& out);
  void expandElement(const XMLElement& element, const SourceFile& file, Scope& scope, XMLNode& out);
  void expandXacro(const XMLElement& element, const std::string& prefix, const std::string& local,
                   const SourceFile& file, Scope& scope, XMLNode& out);
  void copyAttributes(const XMLElement& element, const SourceFile& file, Scope& scope,
                      XMLElement& copy, const std::string& skip);
  void defineProperty(const XMLElement& element, const SourceFile& file, Scope& scope);
  void defineMacro(const XMLElement& element, const SourceFile& file, Scope& scope);
  void callMacro(const XMLElement& element, const std::string& name, const SourceFile& file,
                 Scope& scope, XMLNode& out, const std::string& skip);
  void include(const XMLElement& element, const SourceFile& file, Scope& scope, XMLNode& out);
  void insertBlock(const XMLElement& element, const SourceFile& file, Scope& scope, XMLNode& out);

  Value evalText(const std::string& text, const Where& where, Scope& scope);
  std::string evalString(const std::string& text, const Where& where, Scope& scope) {
    return toText(evalText(text, where, scope));
  }
  Value evalExpression(const std::string& expr, const Where& where, Scope& scope);
  std::string substitute(const std::string& inner, const Where& where, Scope& scope);
  std::optional<Value> lookupProperty(const std::string& name, Scope& scope);
  const Value& resolve(Property& property);
  const Macro* findMacro(const std::string& name, Scope& scope);
  std::string findPackage(const std::string& package, const Where& where) const;

  const PackageResolver& m_resolver;
  std::map<std::string, std::string> m_args;
  std::map<std::string, std::unique_ptr<SourceFile>> m_files;
  tinyxml2::XMLDocument m_out;
  std::vector<Frame> m_frames;           ///< macro calls being expanded, outermost first
  std::vector<std::string> m_resolving;  ///< properties being evaluated (cycle detection)
  int m_depth = 0;
};

void Expander::fail(const std::string& file, int line, const std::string& element,
                    std::string problem) const {
  for (size_t k = 0; k < std::min(m_frames.size(), kShownFrames); ++k) {
    const Frame& frame = m_frames[m_frames.size() - 1 - k];
    problem += k == 0 ? " (in macro '" : ", in macro '";
    problem +=
        frame.macro + "' called at " + frame.file->path.string() + ":" + std::to_string(frame.line);
  }
  if (m_frames.size() > kShownFrames) problem += ", ...";
  if (!m_frames.empty()) problem += ")";
  throw LoadError(file, line, element, problem);
}

void Expander::fail(const Where& where, const std::string& problem) const {
  fail(where.file ? where.file->path.string() : std::string(), where.line, where.element,
       where.attribute.empty() ? problem : "attribute '" + where.attribute + "': " + problem);
}

Expander::Where Expander::at(const XMLElement& element, const SourceFile& file,
                             const std::string& attribute) const {
  return Where{&file, element.GetLineNum(), element.Name(), attribute};
}

std::string Expander::required(const XMLElement& element, const SourceFile& file,
                               const char* name) const {
  const char* value = element.Attribute(name);
  if (!value) fail(at(element, file), std::string("missing attribute '") + name + "'");
  return value;
}

const SourceFile& Expander::load(const fs::path& path) {
  auto& slot = m_files[path.string()];
  if (slot) return *slot;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw LoadError(path.string(), 0, "", "cannot read file");
  std::stringstream text;
  text << in.rdbuf();
  const std::string xml = text.str();
  auto source = std::make_unique<SourceFile>();
  source->path = path;
  if (source->doc.Parse(xml.data(), xml.size()) != tinyxml2::XML_SUCCESS) {
    const std::string problem = "XML syntax error: " + describeXmlError(source->doc);
    const int line = source->doc.ErrorLineNum();
    m_files.erase(path.string());
    fail(path.string(), line, "", problem);
  }
  slot = std::move(source);
  return *slot;
}

std::string Expander::run(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) throw LoadError(file.string(), 0, "", "cannot open file");
  const SourceFile& top = load(file);
  Scope global;
  m_out.InsertEndChild(m_out.NewDeclaration());
  expandChildren(top.doc, top, global, m_out);
  int roots = 0;
  for (const XMLElement* e = m_out.FirstChildElement(); e; e = e->NextSiblingElement()) ++roots;
  if (roots != 1) {
    const XMLElement* root = top.doc.RootElement();
    fail(top.path.string(), root ? root->GetLineNum() : 0, root ? root->Name() : "",
         "the expanded document has " + std::to_string(roots) +
             " top-level elements; it needs exactly one");
  }
  tinyxml2::XMLPrinter printer;
  m_out.Print(&printer);
  return printer.CStr();
}

void Expander::expandChildren(const XMLNode& parent, const SourceFile& file, Scope& scope,
                              XMLNode& out) {
  const XMLElement* parent_element = parent.ToElement();
  const std::string parent_name = parent_element ? parent_element->Name() : "";
  for (const XMLNode* child = parent.FirstChild(); child; child = child->NextSibling()) {
    if (const XMLElement* element = child->ToElement()) {
      expandElement(*element, file, scope, out);
    } else if (const tinyxml2::XMLText* text = child->ToText()) {
      if (text->CData()) {
        tinyxml2::XMLText* copy = m_out.NewText(text->Value());
        copy->SetCData(true);
        out.InsertEndChild(copy);
        continue;
      }
      const Where where{&file, text->GetLineNum(), parent_name, ""};
      const std::string value = evalString(text->Value(), where, scope);
      if (!value.empty()) out.InsertEndChild(m_out.NewText(value.c_str()));
    } else if (const tinyxml2::XMLComment* comment = child->ToComment()) {
      out.InsertEndChild(m_out.NewComment(comment->Value()));
    }
  }
}

void Expander::expandElement(const XMLElement& element, const SourceFile& file, Scope& scope,
                             XMLNode& out) {
  const std::string_view qualified = element.Name();
  if (auto prefix = xacroPrefix(element, qualified)) {
    expandXacro(element, *prefix, std::string(qualified.substr(prefix->size() + 1)), file, scope,
                out);
    return;
  }
  XMLElement* copy = m_out.NewElement(element.Name());
  out.InsertEndChild(copy);
  copyAttributes(element, file, scope, *copy, "");
  expandChildren(element, file, scope, *copy);
}

void Expander::copyAttributes(const XMLElement& element, const SourceFile& file, Scope& scope,
                              XMLElement& copy, const std::string& skip) {
  for (const XMLAttribute* a = element.FirstAttribute(); a; a = a->Next()) {
    const std::string name = a->Name();
    if (name == skip) continue;
    if (name.rfind("xmlns:", 0) == 0 && isXacroUri(a->Value())) continue;
    const Where where{&file, a->GetLineNum(), element.Name(), name};
    if (xacroPrefix(element, name)) fail(where, "unsupported xacro attribute");
    copy.SetAttribute(name.c_str(), evalString(a->Value(), where, scope).c_str());
  }
}

void Expander::expandXacro(const XMLElement& element, const std::string& prefix,
                           const std::string& local, const SourceFile& file, Scope& scope,
                           XMLNode& out) {
  if (local == "property") {
    defineProperty(element, file, scope);
  } else if (local == "macro") {
    defineMacro(element, file, scope);
  } else if (local == "include") {
    include(element, file, scope, out);
  } else if (local == "if" || local == "unless") {
    const std::string text = required(element, file, "value");
    const Where where = at(element, file, "value");
    const Value value = evalText(text, where, scope);
    const auto condition = toCondition(value);
    if (!condition)
      fail(where, "'" + text + "' evaluated to '" + toText(value) + "', which is not a boolean");
    if (*condition == (local == "if")) expandChildren(element, file, scope, out);
  } else if (local == "arg") {
    const std::string name = required(element, file, "name");
    if (const char* default_value = element.Attribute("default")) {
      const std::string value = evalString(default_value, at(element, file, "default"), scope);
      m_args.emplace(name, value);  // a value from the settings wins
    }
  } else if (local == "insert_block") {
    insertBlock(element, file, scope, out);
  } else if (local == "element") {
    const std::string name_attribute = prefix + ":name";
    const std::string name = evalString(required(element, file, name_attribute.c_str()),
                                        at(element, file, name_attribute), scope);
    if (name.empty()) fail(at(element, file, name_attribute), "empty element name");
    XMLElement* copy = m_out.NewElement(name.c_str());
    out.InsertEndChild(copy);
    copyAttributes(element, file, scope, *copy, name_attribute);
    expandChildren(element, file, scope, *copy);
  } else if (local == "attribute") {
    XMLElement* parent = out.ToElement();
    if (!parent) fail(at(element, file), "needs a parent element");
    const std::string name =
        evalString(required(element, file, "name"), at(element, file, "name"), scope);
    const std::string value =
        evalString(required(element, file, "value"), at(element, file, "value"), scope);
    if (name.empty()) fail(at(element, file, "name"), "empty attribute name");
    parent->SetAttribute(name.c_str(), value.c_str());
  } else if (local == "call") {
    const std::string name =
        evalString(required(element, file, "macro"), at(element, file, "macro"), scope);
    callMacro(element, name, file, scope, out, "macro");
  } else {
    callMacro(element, local, file, scope, out, "");
  }
}

void Expander::defineProperty(const XMLElement& element, const SourceFile& file, Scope& scope) {
  const std::string name = required(element, file, "name");
  if (!isIdentifier(name)) fail(at(element, file, "name"), "invalid property name '" + name + "'");
  Scope* target = &scope;
  const std::string scope_name = element.Attribute("scope") ? element.Attribute("scope") : "";
  if (scope_name == "parent") {
    if (scope.parent) target = scope.parent;
  } else if (scope_name == "global") {
    while (target->parent) target = target->parent;
  } else if (!scope_name.empty() && scope_name != "local") {
    fail(at(element, file, "scope"), "unknown scope '" + scope_name + "'");
  }
  if (element.BoolAttribute("remove", false)) {
    target->properties.erase(name);
    target->blocks.erase("**" + name);
    return;
  }
  const char* value = element.Attribute("value");
  const char* default_value = element.Attribute("default");
  if (!value && !default_value) {
    target->blocks["**" + name] = Block{&element, &file};
    return;
  }
  if (!value && lookupProperty(name, scope)) return;  // default= only when still undefined
  Property property{name,  value ? value : default_value, std::nullopt,
                    &file, element.GetLineNum(),          target};
  const bool lazy = target == &scope && !element.Attribute("lazy_eval", "false");
  if (!lazy)
    property.value =
        literal(evalText(property.text, at(element, file, value ? "value" : "default"), scope));
  target->properties.insert_or_assign(name, std::move(property));
}

void Expander::defineMacro(const XMLElement& element, const SourceFile& file, Scope& scope) {
  const std::string name = required(element, file, "name");
  if (!isIdentifier(name)) fail(at(element, file, "name"), "invalid macro name '" + name + "'");
  auto macro = std::make_shared<Macro>();
  macro->name = name;
  try {
    macro->params = parseParams(element.Attribute("params") ? element.Attribute("params") : "");
  } catch (const ExprError& error) {
    fail(at(element, file, "params"), error.what());
  }
  macro->element = &element;
  macro->file = &file;
  macro->scope = &scope;
  scope.macros[name] = std::move(macro);
}

const Macro* Expander::findMacro(const std::string& name, Scope& scope) {
  if (name.find('.') == std::string::npos)
    return searchScopes(&scope, [&](Scope* s) -> const Macro* {
      const auto it = s->macros.find(name);
      return it == s->macros.end() ? nullptr : it->second.get();
    });
  std::string last;
  Scope* ns = namespaceOf(scope, name, last);
  if (!ns) return nullptr;
  const auto it = ns->macros.find(last);
  return it == ns->macros.end() ? nullptr : it->second.get();
}

void Expander::callMacro(const XMLElement& element, const std::string& name, const SourceFile& file,
                         Scope& scope, XMLNode& out, const std::string& skip) {
  const Where where = at(element, file);
  const Macro* macro = findMacro(name, scope);
  if (!macro) fail(where, "unknown macro '" + name + "'");
  const Nesting nesting(*this, where, "macro '" + name + "'");

  Scope call;
  call.parent = &scope;
  call.lexical = macro->scope;
  std::set<std::string> given;
  for (const XMLAttribute* a = element.FirstAttribute(); a; a = a->Next()) {
    const std::string param = a->Name();
    if (param == skip || param.rfind("xmlns:", 0) == 0) continue;
    const Where attribute_where{&file, a->GetLineNum(), element.Name(), param};
    const bool known = std::any_of(macro->params.begin(), macro->params.end(),
                                   [&](const auto& p) { return p.stars == 0 && p.name == param; });
    if (!known) fail(attribute_where, "macro '" + name + "' has no parameter '" + param + "'");
    const Value value = literal(evalText(a->Value(), attribute_where, scope));
    call.properties.insert_or_assign(param,
                                     Property{param, "", value, &file, a->GetLineNum(), &call});
    given.insert(param);
  }

  // Block arguments are the call's child elements, expanded in the caller's scope.
  XMLElement* blocks = m_out.NewElement("xacro-blocks");  // never linked; freed with m_out
  expandChildren(element, file, scope, *blocks);
  const XMLElement* next = blocks->FirstChildElement();
  for (const MacroParam& param : macro->params) {
    if (param.stars == 0) continue;
    const std::string key = std::string(static_cast<size_t>(param.stars), '*') + param.name;
    if (!next) fail(where, "macro '" + name + "' needs a block for parameter '" + key + "'");
    call.blocks[key] = Block{next, nullptr};
    next = next->NextSiblingElement();
  }
  if (next)
    fail(where, "macro '" + name + "' got an unused block <" + std::string(next->Name()) + ">");

  std::vector<std::string> missing;
  for (const MacroParam& param : macro->params) {
    if (param.stars != 0 || given.count(param.name)) continue;
    std::optional<Value> value;
    if (param.forward) value = lookupProperty(param.name, scope);
    if (!value && param.has_default)
      value =
          literal(evalText(param.default_text, at(*macro->element, *macro->file, "params"), scope));
    if (!value && param.forward)
      fail(where, "macro '" + name + "' forwards parameter '" + param.name +
                      "' (^) from the outer scope, but no property '" + param.name +
                      "' is defined there");
    if (!value) {
      missing.push_back("'" + param.name + "'");
      continue;
    }
    call.properties.insert_or_assign(
        param.name, Property{param.name, "", *value, &file, element.GetLineNum(), &call});
  }
  if (!missing.empty()) {
    std::string list;
    for (const auto& m : missing) list += (list.empty() ? "" : ", ") + m;
    fail(where,
         "macro '" + name + "' is missing parameter" + (missing.size() > 1 ? "s " : " ") + list);
  }

  m_frames.push_back({name, &file, element.GetLineNum()});
  expandChildren(*macro->element, *macro->file, call, out);
  m_frames.pop_back();
}

void Expander::include(const XMLElement& element, const SourceFile& file, Scope& scope,
                       XMLNode& out) {
  const Where where = at(element, file, "filename");
  const std::string filename = evalString(required(element, file, "filename"), where, scope);
  fs::path path = filename;
  if (path.is_relative()) path = file.path.parent_path() / path;
  path = path.lexically_normal();
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) fail(where, "included file not found: " + path.string());
  const Nesting nesting(*this, at(element, file), "include of " + path.string());
  const SourceFile& included = load(path);
  Scope* target = &scope;
  if (const char* ns_text = element.Attribute("ns")) {
    const std::string ns = evalString(ns_text, at(element, file, "ns"), scope);
    if (!isIdentifier(ns)) fail(at(element, file, "ns"), "invalid namespace '" + ns + "'");
    auto& slot = scope.namespaces[ns];
    if (!slot) {
      slot = std::make_unique<Scope>();
      slot->parent = &scope;
    }
    target = slot.get();
  }
  // The included file's root element (normally <robot>) is dropped; its children splice in.
  if (const XMLElement* root = included.doc.RootElement())
    expandChildren(*root, included, *target, out);
}

void Expander::insertBlock(const XMLElement& element, const SourceFile& file, Scope& scope,
                           XMLNode& out) {
  const std::string name =
      evalString(required(element, file, "name"), at(element, file, "name"), scope);
  auto find = [&](const std::string& key) {
    return searchScopes(&scope, [&](Scope* s) -> const Block* {
      const auto it = s->blocks.find(key);
      return it == s->blocks.end() ? nullptr : &it->second;
    });
  };
  const Block* block = find("**" + name);
  const bool content_only = block != nullptr;
  if (!block) block = find("*" + name);
  if (!block) fail(at(element, file, "name"), "undefined block '" + name + "'");
  if (block->file) {
    // A property block: expanded here, in the scope of the insertion.
    const Nesting nesting(*this, at(element, file), "block '" + name + "'");
    expandChildren(*block->element, *block->file, scope, out);
    return;
  }
  if (!content_only) {
    out.InsertEndChild(block->element->DeepClone(&m_out));
    return;
  }
  for (const XMLNode* child = block->element->FirstChild(); child; child = child->NextSibling())
    out.InsertEndChild(child->DeepClone(&m_out));
}

Value Expander::evalText(const std::string& text, const Where& where, Scope& scope) {
  std::vector<Value> parts;
  std::string pending;  // literal text not yet in parts
  auto flush = [&] {
    if (!pending.empty()) parts.emplace_back(std::move(pending));
    pending.clear();
  };
  const size_t n = text.size();
  size_t i = 0;
  while (i < n) {
    const size_t dollar = text.find('$', i);
    if (dollar == std::string::npos) {
      pending += text.substr(i);
      break;
    }
    pending += text.substr(i, dollar - i);
    size_t j = dollar;
    while (j < n && text[j] == '$') ++j;
    const bool brace = j < n && (text[j] == '{' || text[j] == '(');
    if (brace && j - dollar >= 2) {
      pending += text.substr(dollar + 1, j - dollar);  // "$${" is a literal "${"
      i = j + 1;
    } else if (brace && text[j] == '{') {
      const size_t close = text.find('}', j);
      if (close == std::string::npos) fail(where, "unterminated '${' in '" + text + "'");
      flush();
      parts.push_back(evalExpression(text.substr(j + 1, close - j - 1), where, scope));
      i = close + 1;
    } else if (brace) {
      const size_t close = closingParen(text, j);
      if (close == std::string::npos) fail(where, "unterminated '$(' in '" + text + "'");
      flush();
      parts.emplace_back(substitute(text.substr(j + 1, close - j - 1), where, scope));
      i = close + 1;
    } else {
      pending += text.substr(dollar, j - dollar);
      i = j;
    }
  }
  flush();
  if (parts.empty()) return std::string();
  if (parts.size() == 1) return parts.front();  // a lone ${...} keeps its type
  std::string joined;
  for (const auto& part : parts) joined += toText(part);
  return joined;
}

Value Expander::evalExpression(const std::string& expr, const Where& where, Scope& scope) {
  // $(...) inside ${...} is replaced textually first, as xacro does.
  std::string source;
  for (size_t i = 0; i < expr.size();) {
    if (expr.compare(i, 2, "$(") == 0) {
      const size_t close = closingParen(expr, i + 1);
      if (close == std::string::npos) fail(where, "unterminated '$(' in '${" + expr + "}'");
      source += substitute(expr.substr(i + 2, close - i - 2), where, scope);
      i = close + 1;
    } else {
      source += expr[i++];
    }
  }
  try {
    return evaluate(source, [&](const std::string& name) { return lookupProperty(name, scope); });
  } catch (const ExprError& error) {
    fail(where, "in '${" + expr + "}': " + error.what());
  }
}

std::string Expander::findPackage(const std::string& package, const Where& where) const {
  if (auto dir = m_resolver.findPackage(package)) {
    fs::path normal = dir->lexically_normal();
    if (!normal.has_filename() && normal.has_parent_path()) normal = normal.parent_path();
    return normal.string();
  }
  std::string searched;
  for (const auto& root : m_resolver.searchRoots()) searched += " " + root.string();
  if (searched.empty()) searched = " (nothing; give a package path or set ROS_PACKAGE_PATH)";
  fail(where, "package '" + package + "' not found; searched:" + searched);
}

std::string Expander::substitute(const std::string& inner, const Where& where, Scope& scope) {
  const Nesting nesting(*this, where, "$(...) substitutions");
  const std::string command_text = evalString(inner, where, scope);
  const std::string trimmed(trim(command_text));
  const size_t space = std::min(trimmed.find_first_of(" \t\r\n"), trimmed.size());
  const std::string command = trimmed.substr(0, space);
  const std::string rest(trim(std::string_view(trimmed).substr(space)));
  const std::string quoted = "$(" + command_text + ")";
  auto single = [&](const char* what) {
    if (rest.empty() || std::any_of(rest.begin(), rest.end(), isSpace))
      fail(where, quoted + ": needs one " + what);
  };
  if (command == "find") {
    single("package name");
    return findPackage(rest, where);
  }
  if (command == "arg") {
    single("argument name");
    const auto it = m_args.find(rest);
    if (it == m_args.end())
      fail(where, quoted + ": undefined argument '" + rest + "' (declare it with xacro:arg)");
    return it->second;
  }
  if (command == "env" || command == "optenv") {
    if (rest.empty()) fail(where, quoted + ": needs a variable name");
    const size_t name_end = std::min(rest.find_first_of(" \t\r\n"), rest.size());
    const std::string name = rest.substr(0, name_end);
    if (const char* value = std::getenv(name.c_str())) return value;
    if (command == "optenv") return std::string(trim(std::string_view(rest).substr(name_end)));
    if (name_end != rest.size()) fail(where, quoted + ": needs one variable name");
    fail(where, quoted + ": environment variable '" + name + "' is not set");
  }
  if (command == "dirname") {
    std::error_code ec;
    return fs::absolute(where.file->path, ec).lexically_normal().parent_path().string();
  }
  if (command == "cwd") {
    std::error_code ec;
    return fs::current_path(ec).string();
  }
  if (command == "eval") {
    // roslaunch's $(eval): names are the args (as strings); arg() and find() are functions.
    auto lookup = [&](const std::string& name) -> std::optional<Value> {
      const auto it = m_args.find(name);
      if (it == m_args.end()) return std::nullopt;
      return Value(it->second);
    };
    auto hook = [&](const std::string& name,
                    const std::vector<Value>& args) -> std::optional<Value> {
      if (name != "arg" && name != "find") return std::nullopt;
      if (args.size() != 1 || !std::holds_alternative<std::string>(args[0]))
        throw ExprError(name + "() takes one string");
      const std::string& key = std::get<std::string>(args[0]);
      if (name == "find") return Value(findPackage(key, where));
      const auto it = m_args.find(key);
      if (it == m_args.end()) throw ExprError("undefined argument '" + key + "'");
      return Value(it->second);
    };
    try {
      return toText(evaluate(rest, lookup, hook));
    } catch (const ExprError& error) {
      fail(where, "in '" + quoted + "': " + error.what());
    }
  }
  fail(where, "unsupported substitution '" + quoted + "'");
}

std::optional<Value> Expander::lookupProperty(const std::string& name, Scope& scope) {
  Property* property = nullptr;
  if (name.find('.') == std::string::npos) {
    property = searchScopes(&scope, [&](Scope* s) -> Property* {
      const auto it = s->properties.find(name);
      return it == s->properties.end() ? nullptr : &it->second;
    });
  } else {
    std::string last;
    if (Scope* ns = namespaceOf(scope, name, last)) {
      const auto it = ns->properties.find(last);
      if (it != ns->properties.end()) property = &it->second;
    }
  }
  if (!property) return std::nullopt;
  return resolve(*property);
}

const Value& Expander::resolve(Property& property) {
  if (property.value) return *property.value;
  const Where where{property.file, property.line, "xacro:property", "value"};
  const auto cycle = std::find(m_resolving.begin(), m_resolving.end(), property.name);
  if (cycle != m_resolving.end()) {
    std::string chain;
    for (auto it = cycle; it != m_resolving.end(); ++it) chain += *it + " -> ";
    fail(where, "circular property definition: " + chain + property.name);
  }
  m_resolving.push_back(property.name);
  Value value = literal(evalText(property.text, where, *property.owner));
  m_resolving.pop_back();
  property.value = std::move(value);
  return *property.value;
}

}  // namespace

std::string expandXacro(const std::filesystem::path& file, const PackageResolver& resolver,
                        const XacroSettings& settings) {
  Expander expander(resolver, settings);
  return expander.run(file);
}

}  // namespace hg
