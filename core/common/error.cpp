#include "core/common/error.hpp"

#include <sstream>

namespace hg {
namespace {

std::string composeMessage(const std::string& file, int line, const std::string& element,
                           const std::string& problem) {
  std::ostringstream message;
  message << (file.empty() ? "<input>" : file);
  if (line > 0) message << ':' << line;
  if (!element.empty()) message << ": " << element;
  message << ": " << problem;
  return message.str();
}

}  // namespace

LoadError::LoadError(std::string file, int line, std::string element, const std::string& problem)
    : std::runtime_error(composeMessage(file, line, element, problem)),
      m_file(std::move(file)),
      m_line(line),
      m_element(std::move(element)) {}

}  // namespace hg
