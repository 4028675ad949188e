// Internal to lib/io: where the superblock is and what it states (the format: HDF5 File Format
// Specification 2.0, II.A).
#include "io/h5_superblock.hpp"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace huauv::io::detail {

bool read_zero_filled(int fd, std::uint64_t eof, std::uint64_t off, unsigned char* buf, std::size_t n) {
  if (n == 0) return true;  // an empty vector's buffer may be null (fuzz_h5: superblock_read_empty)
  std::memset(buf, 0, n);
  if (off >= eof) return true;
  auto want = static_cast<std::size_t>(std::min<std::uint64_t>(n, eof - off));
  while (want > 0) {
    const ssize_t got = ::pread(fd, buf, want, static_cast<off_t>(off));
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) return got == 0;
    want -= static_cast<std::size_t>(got);
    off += static_cast<std::uint64_t>(got);
    buf += got;
  }
  return true;
}

std::uint64_t decode_le(const unsigned char* p, unsigned n) {
  std::uint64_t v = 0;
  for (unsigned i = 0; i < n && i < 8; ++i) v |= static_cast<std::uint64_t>(p[i]) << (8 * i);
  return v;
}

Superblock find_superblock(int fd, std::uint64_t eof) {
  static const unsigned char sig[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
  for (std::uint64_t at = 0; at + 16 <= eof; at = at ? 2 * at : 512) {
    unsigned char b[8 + 64 + 4 * 8];
    if (!read_zero_filled(fd, eof, at, b, 16)) return {};
    if (std::memcmp(b, sig, sizeof sig) != 0) continue;
    Superblock s;
    s.found = true;
    s.base = at;
    s.version = b[8];
    s.addr_size = s.version <= 1 ? b[13] : b[9];  // versions 0-1, then 2-3
    s.length_size = s.version <= 1 ? b[14] : b[10];
    if (!valid_size(s.addr_size) || !read_zero_filled(fd, eof, at, b, sizeof b)) return s;
    // The root's object header address: in the root group's symbol table entry (versions 0 and
    // 1, after the base, free-space, end-of-file and driver addresses), or after the base,
    // extension and end-of-file addresses (versions 2 and 3).
    const unsigned A = s.addr_size;
    const std::size_t r = s.version == 0 ? 24 + 5 * A : s.version == 1 ? 28 + 5 * A : s.version <= 3 ? 12 + 3 * A : 0;
    if (r != 0 && r + A <= sizeof b) s.root_header = decode_le(b + r, A);
    return s;
  }
  return {};
}

}  // namespace huauv::io::detail
