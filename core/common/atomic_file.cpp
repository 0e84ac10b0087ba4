#include "core/common/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>

#include "core/common/error.hpp"

namespace hg {

void writeFileAtomically(const std::filesystem::path& file, const std::string& text, mode_t mode) {
  static std::atomic<unsigned> counter{0};
  const std::filesystem::path dir =
      file.parent_path().empty() ? std::filesystem::path(".") : file.parent_path();
  const std::filesystem::path temporary =
      dir / ("." + file.filename().string() + ".tmp-" + std::to_string(::getpid()) + "-" +
             std::to_string(counter.fetch_add(1)));
  const auto failure = [&](const std::string& what) {
    const std::string reason = what + ": " + std::strerror(errno);
    ::unlink(temporary.c_str());
    throw LoadError(file.string(), 0, "save", reason);
  };
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, mode);
  if (fd < 0)
    throw LoadError(file.string(), 0, "save",
                    "cannot create " + temporary.string() + ": " + std::strerror(errno));
  std::size_t written = 0;
  while (written < text.size()) {
    const ssize_t n = ::write(fd, text.data() + written, text.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      ::close(fd);
      failure("cannot write " + temporary.string());
    }
    written += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) {
    ::close(fd);
    failure("cannot sync " + temporary.string());
  }
  if (::close(fd) != 0) failure("cannot close " + temporary.string());
  if (::rename(temporary.c_str(), file.c_str()) != 0) failure("cannot rename into place");
  // Make the rename itself durable (best effort: some file systems refuse directory fsync).
  const int dir_fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir_fd >= 0) {
    ::fsync(dir_fd);
    ::close(dir_fd);
  }
}

}  // namespace hg
