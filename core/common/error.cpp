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

#include "core/common/result.hpp"

namespace hg {

Error Error::fromLoadError(const LoadError& e) {
  std::string where = e.file().empty() ? "<input>" : e.file();
  if (e.line() > 0) where += ':' + std::to_string(e.line());
  std::string message = e.what();
  if (message.rfind(where + ": ", 0) == 0) message.erase(0, where.size() + 2);
  return Error{ErrorKind::Parse, std::move(where), std::move(message)};
}

}  // namespace hg
