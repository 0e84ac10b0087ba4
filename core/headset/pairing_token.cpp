#include "core/headset/pairing_token.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <random>

#include "core/common/error.hpp"

namespace hg::headset {
namespace fs = std::filesystem;

std::string newToken() {
  std::random_device device;  // /dev/urandom on Linux
  static constexpr char kHex[] = "0123456789abcdef";
  std::string token;
  for (int i = 0; i < 8; ++i) {
    const std::uint32_t word = device();
    for (int b = 0; b < 4; ++b) {
      const unsigned byte = (word >> (8 * b)) & 0xffu;
      token += kHex[byte >> 4];
      token += kHex[byte & 0xfu];
    }
  }
  return token;
}

std::string readOrCreateToken(const fs::path& file) {
  const std::string name = file.string();
  const int fd = ::open(name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd >= 0) {
    const std::string token = newToken();
    const std::string line = token + "\n";
    const bool ok = ::write(fd, line.data(), line.size()) == static_cast<ssize_t>(line.size()) &&
                    ::fsync(fd) == 0;
    ::close(fd);
    if (!ok) throw LoadError(name, 0, "token", "cannot write the new token");
    return token;
  }
  if (errno != EEXIST)
    throw LoadError(name, 0, "token", std::string("cannot create: ") + std::strerror(errno));
  struct stat info {};
  if (::stat(name.c_str(), &info) != 0)
    throw LoadError(name, 0, "token", std::string("cannot read: ") + std::strerror(errno));
  if ((info.st_mode & (S_IRWXG | S_IRWXO)) != 0)
    throw LoadError(name, 0, "token",
                    "is readable by other users; restrict it with chmod 600 before serving");
  std::ifstream in(file);
  std::string token;
  if (!in || !std::getline(in, token)) throw LoadError(name, 0, "token", "cannot read the token");
  const auto first = token.find_first_not_of(" \t\r");
  const auto last = token.find_last_not_of(" \t\r");
  token = first == std::string::npos ? "" : token.substr(first, last - first + 1);
  if (token.size() < 16)
    throw LoadError(name, 1, "token", "the token must hold at least 16 characters");
  return token;
}

bool tokensEqual(std::string_view presented, std::string_view expected) {
  unsigned char difference = presented.size() == expected.size() ? 0 : 1;
  for (std::size_t i = 0; i < presented.size(); ++i)
    difference |= static_cast<unsigned char>(presented[i]) ^
                  static_cast<unsigned char>(expected.empty() ? 0 : expected[i % expected.size()]);
  return difference == 0;
}

}  // namespace hg::headset
