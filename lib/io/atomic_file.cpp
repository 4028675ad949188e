#include "io/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "io/h5_output.hpp"  // IoError

namespace fs = std::filesystem;

namespace huauv::io {

namespace {

std::string errno_text(int e) { return std::strerror(e); }

// Removes a temporary after a failure; its own errors do not hide the first one.
void remove_quietly(const std::string& p) {
  std::error_code ignore;
  fs::remove(p, ignore);
}

// fsync, rename, fsync of the directory. Returns "" or the reason for failure.
std::string publish(const std::string& tmp, const std::string& dest) {
  if (!fsync_path(tmp, false)) return "fsync of " + tmp + " failed: " + errno_text(errno);
  std::error_code ec;
  fs::rename(tmp, dest, ec);
  if (ec) return "cannot rename " + tmp + " to " + dest + ": " + ec.message();
  fsync_parent_dir(dest);
  return "";
}

}  // namespace

bool fsync_path(const std::string& p, bool dir) {
  const int fd = ::open(p.c_str(), dir ? (O_RDONLY | O_DIRECTORY) : O_RDONLY);
  if (fd < 0) return false;
  const int rc = ::fsync(fd);
  const int e = errno;
  ::close(fd);
  errno = e;
  return rc == 0;
}

void fsync_parent_dir(const std::string& file) {
  const fs::path dir = fs::path(file).parent_path();
  fsync_path(dir.empty() ? "." : dir.string(), true);
}

void write_file_atomic(const std::string& path, std::string_view bytes, const std::string& tmp_suffix) {
  const std::string tmp = path + tmp_suffix;
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw IoError("cannot write " + path + ": cannot create " + tmp + ": " + errno_text(errno));
  std::string err;
  std::size_t off = 0;
  while (off < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + off, bytes.size() - off);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      err = "write to " + tmp + " failed: " + errno_text(n < 0 ? errno : EIO);
      break;
    }
    off += static_cast<std::size_t>(n);
  }
  // close() can be the first to report a failed write (e.g. on NFS).
  if (::close(fd) != 0 && err.empty()) err = "close of " + tmp + " failed: " + errno_text(errno);
  if (err.empty()) err = publish(tmp, path);
  if (!err.empty()) {
    remove_quietly(tmp);
    throw IoError("cannot write " + path + ": " + err);
  }
}

void copy_file_atomic(const std::string& src, const std::string& dest, const std::string& tmp_suffix) {
  const std::string tmp = dest + tmp_suffix;
  std::error_code ec;
  fs::copy_file(src, tmp, fs::copy_options::overwrite_existing, ec);
  std::string err = ec ? ec.message() : publish(tmp, dest);
  if (!err.empty()) {
    remove_quietly(tmp);
    throw IoError("cannot copy " + src + " to " + dest + ": " + err);
  }
}

}  // namespace huauv::io
