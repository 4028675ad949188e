// Replacing a file atomically: write (or copy) to a temporary beside it, fsync, rename onto the
// destination, fsync the directory. A failure at any point (ENOSPC, EIO, permissions) removes
// the temporary and leaves the destination exactly as it was; a kill leaves at most the
// temporary, never a half-written destination. The one place this is done for checkpoints,
// training logs' snapshots, kept checkpoints, config copies and report files.
#pragma once
#include <string>
#include <string_view>

namespace huauv::io {

// Writes `bytes` to `path` via `path + tmp_suffix`. Throws IoError "cannot write <path>: <reason>".
void write_file_atomic(const std::string& path, std::string_view bytes, const std::string& tmp_suffix = ".tmp");

// Copies `src` to `dest` via `dest + tmp_suffix`. Throws IoError "cannot copy <src> to <dest>: <reason>".
void copy_file_atomic(const std::string& src, const std::string& dest, const std::string& tmp_suffix = ".tmp");

// fsync of a file or (dir = true) a directory; returns false (errno set) on failure. A path
// that cannot be opened counts as a failure.
bool fsync_path(const std::string& p, bool dir);

// fsync of the directory holding `file` ("." when it has none); errors are ignored, since some
// filesystems refuse fsync on directories and the rename itself has already happened.
void fsync_parent_dir(const std::string& file);

}  // namespace huauv::io
