#include "io/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <vector>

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

namespace {

// Writes a temporary file through `produce`, which calls the given sink with consecutive byte
// ranges and returns "" or its own failure; then publishes it onto `dest`. Returns "" or the
// reason for failure, with the temporary removed.
template <class Produce>
std::string write_then_publish(const std::string& tmp, const std::string& dest, Produce&& produce) {
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return "cannot create " + tmp + ": " + errno_text(errno);
  std::string err;
  auto sink = [&](const char* p, std::size_t n) {
    while (n > 0 && err.empty()) {
      const ssize_t w = ::write(fd, p, n);
      if (w < 0 && errno == EINTR) continue;
      if (w <= 0) {
        err = "write to " + tmp + " failed: " + errno_text(w < 0 ? errno : EIO);
        break;
      }
      p += w;
      n -= static_cast<std::size_t>(w);
    }
    return err.empty();
  };
  std::string perr = produce(sink);
  if (err.empty()) err = perr;
  // close() can be the first to report a failed write (e.g. on NFS).
  if (::close(fd) != 0 && err.empty()) err = "close of " + tmp + " failed: " + errno_text(errno);
  if (err.empty()) err = publish(tmp, dest);
  if (!err.empty()) remove_quietly(tmp);
  return err;
}

}  // namespace

void write_file_atomic(const std::string& path, std::string_view bytes, const std::string& tmp_suffix) {
  const std::string err = write_then_publish(path + tmp_suffix, path, [&](auto& sink) {
    sink(bytes.data(), bytes.size());
    return std::string();
  });
  if (!err.empty()) throw IoError("cannot write " + path + ": " + err);
}

void copy_file_atomic(const std::string& src, const std::string& dest, const std::string& tmp_suffix) {
  // A plain read/write loop: std::filesystem::copy_file reports ENOSPC as EIO on some systems.
  const int in = ::open(src.c_str(), O_RDONLY | O_CLOEXEC);
  if (in < 0) throw IoError("cannot copy " + src + " to " + dest + ": cannot open " + src + ": " + errno_text(errno));
  const std::string err = write_then_publish(dest + tmp_suffix, dest, [&](auto& sink) {
    std::vector<char> buf(1 << 20);
    while (true) {
      const ssize_t n = ::read(in, buf.data(), buf.size());
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) return "read of " + src + " failed: " + errno_text(errno);
      if (n == 0 || !sink(buf.data(), static_cast<std::size_t>(n))) return std::string();
    }
  });
  ::close(in);
  if (!err.empty()) throw IoError("cannot copy " + src + " to " + dest + ": " + err);
}

}  // namespace huauv::io
