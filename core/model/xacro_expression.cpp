#include "core/model/xacro_expression.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <utility>
#include <vector>

namespace hg::xacro {
namespace {

// Nesting of one ${...} expression (parentheses, operators, calls): Python's own parser stops at
// 200 nested parentheses. Bounds the recursion of parsing, evaluating and freeing the tree.
constexpr int kMaxExpressionDepth = 200;

// ---------------------------------------------------------------------------------------------
// Values with Python's types, since xacro evaluates ${...} as Python.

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

}  // namespace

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

namespace {
bool isDigit(char c) { return c >= '0' && c <= '9'; }
bool isIdentifierStart(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
}
bool isIdentifierChar(char c) { return isIdentifierStart(c) || isDigit(c); }

}  // namespace

bool isIdentifier(std::string_view name) {
  if (name.empty() || !isIdentifierStart(name[0])) return false;
  return std::all_of(name.begin(), name.end(), isIdentifierChar);
}

std::string_view trim(std::string_view text) {
  while (!text.empty() && isSpace(text.front())) text.remove_prefix(1);
  while (!text.empty() && isSpace(text.back())) text.remove_suffix(1);
  return text;
}

namespace {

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

}  // namespace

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

namespace {

bool truthy(const Value& value) {
  if (const auto* b = std::get_if<bool>(&value)) return *b;
  if (const auto* i = std::get_if<long long>(&value)) return *i != 0;
  if (const auto* d = std::get_if<double>(&value)) return *d != 0.0;
  return !std::get<std::string>(value).empty();
}

}  // namespace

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

namespace {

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

}  // namespace

Value evaluate(const std::string& expr, NameLookup lookup, FunctionHook hook) {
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

}  // namespace hg::xacro
