#pragma once
/// Core's one error style for anything that can fail: a value or an Error (std::expected's
/// shape; GCC 12 ships std::expected only under C++23). An Error carries its kind, where it
/// happened (a file, a field, an input) and the message, so a caller can show one line,
/// "<where>: <message>", or act on the kind.
///
/// Exceptions stay at the loaders' outer edge (LoadError, core/common/error.hpp); the cyclic
/// paths keep their status enums.
///
///   Result<Trajectory> loaded = loadTrajectory(path);
///   if (!loaded) return log(loaded.error().text());
///   use(*loaded);

#include <cassert>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <variant>

namespace hg {

class LoadError;

enum class ErrorKind {
  InvalidArgument,  ///< a value or setting outside what is allowed (a field names it)
  Parse,            ///< malformed input (a file, a packet, a message)
  Io,               ///< a file or socket could not be read or written
  NotFound,         ///< a named thing does not exist (a file, a link, a pose)
  Refused,          ///< a safety rule or another input's control refuses the request now
  Unavailable,      ///< what is needed is not there yet (no robot link, no joints reported)
};

struct Error {
  ErrorKind kind = ErrorKind::InvalidArgument;
  std::string where;  ///< the file, field or input it concerns; may be empty
  std::string message;

  /// "<where>: <message>", or the message alone when `where` is empty or the message opens
  /// with it as its subject ("port = 0 must be in 1..65535" with where "port").
  std::string text() const {
    const bool named = message.size() > where.size() &&
                       message.compare(0, where.size(), where) == 0 && message[where.size()] == ' ';
    return where.empty() || named ? message : where + ": " + message;
  }
  bool operator==(const Error& o) const {  // spelled out: ros_bridge's transport is C++17
    return kind == o.kind && where == o.where && message == o.message;
  }

  /// A loader's exception as a value (kind Parse, where "file[:line]", the element in front).
  static Error fromLoadError(const LoadError& e);
};

/// A value of T or an Error. Result<void> (below) is success or an Error.
template <class T>
class [[nodiscard]] Result {
 public:
  Result(T value) : m_state(std::in_place_index<0>, std::move(value)) {}      // NOLINT: implicit
  Result(Error error) : m_state(std::in_place_index<1>, std::move(error)) {}  // NOLINT

  bool has_value() const { return m_state.index() == 0; }
  explicit operator bool() const { return has_value(); }

  T& value() & {
    assert(has_value());
    return std::get<0>(m_state);
  }
  const T& value() const& {
    assert(has_value());
    return std::get<0>(m_state);
  }
  T&& value() && {
    assert(has_value());
    return std::get<0>(std::move(m_state));
  }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }
  T&& operator*() && { return std::move(*this).value(); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  /// The value, or `fallback` on error.
  T value_or(T fallback) const& { return has_value() ? value() : std::move(fallback); }

  const Error& error() const {
    assert(!has_value());
    return std::get<1>(m_state);
  }

 private:
  std::variant<T, Error> m_state;
};

template <>
class [[nodiscard]] Result<void> {
 public:
  Result() = default;
  Result(Error error) : m_error(std::move(error)), m_failed(true) {}  // NOLINT: implicit

  bool has_value() const { return !m_failed; }
  explicit operator bool() const { return has_value(); }
  const Error& error() const {
    assert(m_failed);
    return m_error;
  }

 private:
  Error m_error;
  bool m_failed = false;
};

/// Success of a Result<void>: `return ok();`.
inline Result<void> ok() { return {}; }

/// An Error in one call: `return fail(ErrorKind::InvalidArgument, "speed", "must be > 0");`.
inline Error fail(ErrorKind kind, std::string where, std::string message) {
  return Error{kind, std::move(where), std::move(message)};
}

/// An InvalidArgument with no single field (prose that names what is wrong).
inline Error invalid(std::string message) {
  return Error{ErrorKind::InvalidArgument, {}, std::move(message)};
}

/// An InvalidArgument naming `field`, its message the parts as a stream prints them:
/// `invalid("speed", "speed ", percent, " % must be in (0, 100]")`.
template <class Part, class... Parts>
Error invalid(std::string field, const Part& first, const Parts&... rest) {
  std::ostringstream text;
  text << first;
  ((text << rest), ...);
  return Error{ErrorKind::InvalidArgument, std::move(field), text.str()};
}

/// "field = value rule" naming `field`: `invalidField("port", 0, " must be in 1..65535")`.
template <class T>
Error invalidField(const std::string& field, const T& value, std::string_view rule) {
  return invalid(field, field, " = ", value, rule);
}

}  // namespace hg
