// Internal to lib/io: the few superblock fields that huauv's own checks of a file need before
// HDF5 reads it (the guarded driver's heap check, h5_header_check.cpp).
#pragma once
#include <cstddef>
#include <cstdint>

namespace huauv::io::detail {

// n bytes at `off` of the file `fd` of `eof` bytes as HDF5's reads give them: zeros past the end.
// False on a read error.
bool read_zero_filled(int fd, std::uint64_t eof, std::uint64_t off, unsigned char* buf, std::size_t n);

// Little-endian, as HDF5 stores it; HDF5 keeps the low 8 bytes of a longer field.
std::uint64_t decode_le(const unsigned char* p, unsigned n);

struct Superblock {
  bool found = false;
  unsigned version = 0;
  std::uint64_t base = 0;          // where it is (0, 512, 1024, ...): HDF5's addresses count from there
  unsigned addr_size = 0, length_size = 0;  // as stated; valid_size() says whether HDF5 takes them
  std::uint64_t root_header = 0;   // the root group's object header address (0 where not read)
};
inline bool valid_size(unsigned n) { return n == 2 || n == 4 || n == 8 || n == 16 || n == 32; }

// The superblock where HDF5 looks for one (offset 0, 512, 1024, ...).
Superblock find_superblock(int fd, std::uint64_t eof);

}  // namespace huauv::io::detail
