#pragma once
// For fuzz targets whose parser takes a path (assimp, the scan readers, xacro includes): writes
// the input to one file per process, in /dev/shm when it exists (no disk traffic), and removes
// it at exit. The name's extension picks the reader.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

namespace hg::fuzz {

/// A per-process scratch file `hg_fuzz_<pid>_<stem><extension>`.
class InputFile {
 public:
  InputFile(const std::string& stem, const std::string& extension) {
    std::error_code ec;
    const std::filesystem::path dir = std::filesystem::is_directory("/dev/shm", ec)
                                          ? "/dev/shm"
                                          : std::filesystem::temp_directory_path();
    m_path = dir / ("hg_fuzz_" + std::to_string(::getpid()) + "_" + stem + extension);
  }
  ~InputFile() {
    std::error_code ec;
    std::filesystem::remove(m_path, ec);
  }
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;

  /// Replaces the file's content with `size` bytes and returns its path.
  const std::filesystem::path& write(const std::uint8_t* data, std::size_t size) {
    std::ofstream out(m_path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    return m_path;
  }

 private:
  std::filesystem::path m_path;
};

}  // namespace hg::fuzz
