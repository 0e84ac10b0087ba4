#pragma once
/// The pairing token a headset presents in `hello` (`--token-file FILE`): read from FILE, or FILE
/// is created (mode 0600) with a new random token. Compared in constant time.

#include <filesystem>
#include <string>
#include <string_view>

namespace hg::headset {

/// Reads the token (first line, whitespace trimmed) or creates the file with 32 random bytes as
/// 64 hex digits. Throws LoadError naming the file when it cannot be read or written, is
/// empty, or is readable by others (group/other permission bits set).
std::string readOrCreateToken(const std::filesystem::path& file);

/// A new token: 32 bytes from the system's random device, as hex.
std::string newToken();

/// Constant-time equality (the time depends on the lengths only).
bool tokensEqual(std::string_view presented, std::string_view expected);

}  // namespace hg::headset
