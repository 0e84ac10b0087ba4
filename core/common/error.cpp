#include "core/common/error.hpp"

namespace hg {
namespace {

std::string composeMessage(const std::string& file, int line, const std::string& element,
                           const std::string& problem) {
  std::string message = file.empty() ? std::string("<input>") : file;
  if (line > 0) message += ":" + std::to_string(line);
  if (!element.empty()) message += ": " + element;
  message += ": " + problem;
  return message;
}

}  // namespace

LoadError::LoadError(std::string file, int line, std::string element, const std::string& problem)
    : std::runtime_error(composeMessage(file, line, element, problem)),
      m_file(std::move(file)),
      m_line(line),
      m_element(std::move(element)) {}

}  // namespace hg
