#pragma once
/// The one exception type that HandGuide's loaders and configuration steps throw.
/// Cyclic (real-time) paths never throw; they return status enums instead.

#include <stdexcept>
#include <string>

namespace hg {

/// A load or configuration failure. what() reads "<file>[:<line>]: <element>: <problem>".
class LoadError : public std::runtime_error {
 public:
  LoadError(std::string file, int line, std::string element, const std::string& problem);

  const std::string& file() const { return m_file; }
  int line() const { return m_line; }  ///< 0 when unknown
  const std::string& element() const { return m_element; }

 private:
  std::string m_file;
  int m_line;
  std::string m_element;
};

}  // namespace hg
