#pragma once
/// Saving that loses nothing: every file HandGuide writes (trajectories, recordings, cells,
/// settings, keys) goes through here. The text is written to a temporary file beside the target,
/// synced, and renamed over it, so a crash or a failed save leaves the old file intact.

#include <sys/types.h>

#include <filesystem>
#include <string>

namespace hg {

/// Replaces `file` with `text` atomically (write, fsync, rename, fsync of the directory).
/// `mode` is the new file's permission bits (0600 for secrets). Throws LoadError (element
/// "save") naming the file and the failed step; the old file is then untouched.
void writeFileAtomically(const std::filesystem::path& file, const std::string& text,
                         mode_t mode = 0644);

}  // namespace hg
