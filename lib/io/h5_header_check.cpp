// Internal to lib/io: the bounds HDF5 1.10 does not check in a version-1 object header.
//
// Version-1 headers (HDF5's 1.0 format: huauv's format-1 files) carry no checksum, and
// HDF5 1.10 decodes some of their messages by sizes read from inside the message: an attribute
// copies (datatype size x dataspace points) bytes of value (H5O_attr_decode), a fill value and a
// compact layout copy their stated sizes. A damaged size reads past the message, and past the
// heap block that holds it: fuzz_h5 found the attribute's (tests/data/fuzz/h5/attr_value_past_header).
// It also follows a string attribute's global heap ID and a link info message's addresses
// without checking them (heap_read_wild, heap_object_null).
// Before an object is opened, its header is read here from the file and every such message is
// checked against the message's own length (the format: HDF5 File Format Specification 2.0,
// IV.A.1.a and IV.A.2). Version-2 headers ("OHDR") are checksummed and left to HDF5.
#include "io/h5_header_check.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cstring>
#include <set>
#include <vector>

namespace huauv::io::detail {

namespace {

struct FileBytes {
  int fd = -1;
  std::uint64_t eof = 0;
  // Bytes past the end read as zeros, as the guarded driver gives them to HDF5.
  std::vector<unsigned char> read(std::uint64_t off, std::uint64_t n) const {
    std::vector<unsigned char> b(static_cast<size_t>(n), 0);
    std::uint64_t got = 0;
    while (off + got < eof && got < n) {
      const ssize_t r = ::pread(fd, b.data() + got, static_cast<size_t>(std::min(n - got, eof - off - got)),
                                static_cast<off_t>(off + got));
      if (r <= 0) break;
      got += static_cast<std::uint64_t>(r);
    }
    return b;
  }
};

std::uint64_t le(const unsigned char* p, unsigned n) {
  std::uint64_t v = 0;  // little-endian; HDF5 keeps the low 8 bytes of a longer field
  for (unsigned i = 0; i < n && i < 8; ++i) v |= static_cast<std::uint64_t>(p[i]) << (8 * i);
  return v;
}
std::uint64_t pad8(std::uint64_t n) { return (n + 7) & ~std::uint64_t{7}; }

struct Sizes {
  std::uint64_t base = 0;  // where the superblock is: HDF5's addresses count from there
  unsigned addr = 8, length = 8;
  bool ok = false;
};

Sizes superblock(const FileBytes& f) {
  static const unsigned char sig[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
  for (std::uint64_t at = 0; at + 16 <= f.eof; at = at ? 2 * at : 512) {
    const auto b = f.read(at, 16);
    if (std::memcmp(b.data(), sig, sizeof sig) != 0) continue;
    Sizes s;
    s.base = at;
    s.addr = b[8] <= 1 ? b[13] : b[9];
    s.length = b[8] <= 1 ? b[14] : b[10];
    auto valid = [](unsigned n) { return n == 2 || n == 4 || n == 8 || n == 16 || n == 32; };
    s.ok = valid(s.addr) && valid(s.length);
    return s;
  }
  return {};
}

// The size of object `idx` of the global heap collection at `addr`; -1 where the collection
// holds no such object (HDF5 1.10 only asserts it, and reads a wild pointer in a release build),
// -2 where the object runs past the collection.
std::int64_t heap_object_size(const FileBytes& f, const Sizes& s, std::uint64_t addr, std::uint64_t idx) {
  const unsigned L = s.length;
  if (idx == 0 || addr > f.eof) return -1;
  const auto head = f.read(s.base + addr, 8 + L);
  if (std::memcmp(head.data(), "GCOL", 4) != 0 || head[4] != 1) return -1;
  const std::uint64_t size = le(head.data() + 8, L);
  if (size > f.eof - std::min(f.eof, s.base + addr)) return -1;
  const auto heap = f.read(s.base + addr, size);
  for (std::uint64_t p = 8 + L; p + 8 + L <= size;) {
    const std::uint64_t id = le(&heap[p], 2), obj = le(&heap[p + 8], L);
    if (id == 0) break;  // the free space: the last object
    if (id == idx) return obj > size - p - 8 - L ? -2 : static_cast<std::int64_t>(obj);
    if (obj > size) break;
    p += 8 + L + pad8(obj);
  }
  return -1;
}

// Why a number datatype (fixed or floating point) at `t`, `n` bytes long, is not one huauv
// writes (1, 2, 4 or 8 bytes, its bits inside them), or "": HDF5 1.10 converts by the stated
// size, bit offset and precision (a string's base type of 1.1 GB made it take 3.3 GB).
std::string number_type_problem(const unsigned char* t, std::uint64_t n) {
  const unsigned cls = t[0] & 0x0F;
  if (cls != 0 && cls != 1) return "";
  if (n < 12) return "datatype shorter than its properties";
  const std::uint64_t size = le(t + 4, 4), offset = le(t + 8, 2), precision = le(t + 10, 2);
  if (size != 1 && size != 2 && size != 4 && size != 8) return "number datatype of " + std::to_string(size) + " bytes";
  if (precision == 0 || offset + precision > 8 * size) return "datatype's bits outside its size";
  return "";
}

// Why a message would be decoded past its end, or "" where it fits. A variable-length value's
// elements (length, heap collection, object index) must name objects of their heap at least
// that long.
std::string attribute_overrun(const unsigned char* b, std::uint64_t n, const FileBytes& f, const Sizes& sz) {
  const unsigned length_size = sz.length;
  if (n < 8) return "attribute message shorter than its header";
  const unsigned version = b[0];
  if (version < 1 || version > 3) return "";  // HDF5 refuses the version itself
  if (version >= 2 && (b[1] & 0x03)) return "";  // shared datatype or dataspace: not inline
  const std::uint64_t name = le(b + 2, 2), dt = le(b + 4, 2), ds = le(b + 6, 2);
  const auto part = [&](std::uint64_t k) { return version == 1 ? pad8(k) : k; };
  const std::uint64_t dt_at = (version == 3 ? 9 : 8) + part(name);
  const std::uint64_t ds_at = dt_at + part(dt);
  const std::uint64_t data_at = ds_at + part(ds);
  if (data_at > n) return "attribute's name, datatype and dataspace past its message";
  if (dt < 8) return "attribute datatype shorter than its header";
  const std::uint64_t elem = le(b + dt_at + 4, 4);
  if (ds < 4) return "attribute dataspace shorter than its header";
  const unsigned char* s = b + ds_at;
  const unsigned ds_version = s[0], rank = s[1], flags = s[2];
  if (rank > 32) return "";  // HDF5 refuses it
  std::uint64_t points = 1;
  std::uint64_t dims_at = 0;
  if (ds_version == 1) {
    dims_at = 8;
  } else if (ds_version == 2) {
    dims_at = 4;
    if (s[3] == 2) points = 0;  // null dataspace
  } else {
    return "";  // HDF5 refuses the version
  }
  const std::uint64_t dims_len = std::uint64_t{rank} * length_size * ((flags & 1) ? 2 : 1);
  if (dims_at + dims_len > ds) return "attribute dataspace's dimensions past its length";
  for (unsigned i = 0; i < rank && points > 0; ++i) {
    const std::uint64_t d = le(s + dims_at + std::uint64_t{i} * length_size, length_size);
    if (d != 0 && points > n / d) return "attribute value past its message";
    points *= d;
  }
  if (elem != 0 && points > n / elem) return "attribute value past its message";
  if (data_at + elem * points > n) return "attribute value past its message";
  // Sizes the conversions rely on: a variable-length element is a heap ID (its length, the
  // collection's address, the object's index; a damaged size of 6 made H5A__read copy 16 bytes
  // out of 6), and huauv's numbers are 1, 2, 4 or 8 bytes wide.
  const unsigned cls = b[dt_at] & 0x0F;
  if (cls == 9 && elem != 4 + sz.addr + 4)
    return "attribute's variable-length datatype of " + std::to_string(elem) + " bytes, not " +
           std::to_string(8 + sz.addr);
  if ((cls == 0 && elem != 1 && elem != 2 && elem != 4 && elem != 8) || (cls == 1 && elem != 4 && elem != 8))
    return "attribute's numeric datatype of " + std::to_string(elem) + " bytes";
  // The number itself, or a variable-length value's base type (after its 8-byte header).
  if (const std::string why = cls == 9 && dt >= 16 ? number_type_problem(b + dt_at + 8, dt - 8)
                                                   : number_type_problem(b + dt_at, dt);
      !why.empty())
    return "attribute's " + why;
  if (cls == 9 && points <= 4096) {  // variable-length: heap IDs
    for (std::uint64_t i = 0; i < points; ++i) {
      const unsigned char* e = b + data_at + i * elem;
      const std::uint64_t len = le(e, 4);
      if (len == 0) continue;  // empty: HDF5 reads no heap object
      const std::int64_t have = heap_object_size(f, sz, le(e + 4, sz.addr), le(e + 4 + sz.addr, 4));
      if (have == -1) return "attribute's variable-length value not in its global heap";
      if (have == -2) return "attribute's variable-length value past its global heap";
      if (static_cast<std::uint64_t>(have) < len)
        return "attribute's variable-length value longer than its heap object";
    }
  }
  return "";
}

// A link info message (new-style groups, which format 1 has too: creation order is tracked)
// names a fractal heap and one or two v2 B-trees of the group's dense links. Their headers are
// checksummed, but HDF5 1.10 first reads them from wherever the address points: a damaged
// address made its metadata accumulator copy from a wild pointer (H5F__accum_read, from
// H5G__obj_get_linfo). Each address must be undefined or hold its structure's signature.
std::string link_info_problem(const unsigned char* b, std::uint64_t n, const FileBytes& f, const Sizes& sz) {
  if (n < 2 || b[0] != 0) return "";  // HDF5 refuses other versions
  const unsigned flags = b[1];
  std::uint64_t at = 2 + ((flags & 1) ? 8 : 0);
  const unsigned count = (flags & 2) ? 3 : 2;
  if (at + std::uint64_t{count} * sz.addr > n) return "link info past its message";
  const char* sig[3] = {"FRHP", "BTHD", "BTHD"};
  for (unsigned i = 0; i < count; ++i, at += sz.addr) {
    bool undefined = true;
    for (unsigned k = 0; k < sz.addr; ++k) undefined = undefined && b[at + k] == 0xFF;
    if (undefined) continue;
    const std::uint64_t addr = le(b + at, sz.addr);
    if (addr > f.eof || f.eof - addr < 16 || std::memcmp(f.read(sz.base + addr, 4).data(), sig[i], 4) != 0)
      return "link info names no " + std::string(i == 0 ? "fractal heap" : "v2 B-tree") + " at its address";
  }
  return "";
}

std::string fill_overrun(unsigned type, const unsigned char* b, std::uint64_t n) {
  if (type == 0x0004) {  // old fill value: size, value
    if (n < 4) return "fill value message shorter than its header";
    return 4 + le(b, 4) > n ? "fill value past its message" : "";
  }
  if (n < 2) return "fill value message shorter than its header";
  const unsigned version = b[0];
  std::uint64_t at = 0;
  if (version == 1 || version == 2) {
    if (n < 4) return "fill value message shorter than its header";
    if (b[3] == 0) return "";  // no value defined
    at = 4;
  } else if (version == 3) {
    if (!(b[1] & 0x20)) return "";  // no value stored
    at = 2;
  } else {
    return "";
  }
  if (at + 4 > n) return "fill value size past its message";
  const std::uint64_t size = le(b + at, 4);
  if ((version == 1 || version == 2) && size >= 0x80000000u) return "";  // negative: undefined
  return at + 4 + size > n ? "fill value past its message" : "";
}

std::string layout_overrun(const unsigned char* b, std::uint64_t n) {
  if (n < 2 || b[0] != 3 || b[1] != 0) return "";  // only version 3's compact layout copies data
  if (n < 4) return "compact layout shorter than its header";
  return 4 + le(b + 2, 2) > n ? "compact dataset's data past its message" : "";
}

}  // namespace

std::string header_size_problem(int fd, std::uint64_t header_addr) {
  struct stat st {};
  if (fd < 0 || ::fstat(fd, &st) != 0) return "";
  FileBytes f{fd, static_cast<std::uint64_t>(st.st_size)};
  const Sizes s = superblock(f);
  if (!s.ok) return "";
  const auto room = [&](std::uint64_t addr) { return f.eof - std::min(f.eof, s.base + addr); };
  if (header_addr > f.eof) return "object header past the end of the file";
  const auto b = f.read(s.base + header_addr, 40);  // a version-2 prefix is at most 34 bytes
  // Each chunk: where its messages start and end, and the width of a message's header.
  struct Chunk {
    std::uint64_t addr, size;
  };
  std::vector<Chunk> todo;
  unsigned version = 0, msg_head = 8;
  bool order = false;
  if (b[0] == 1) {
    version = 1;
    todo.push_back({header_addr + 16, le(&b[8], 4)});
  } else if (std::memcmp(b.data(), "OHDR", 4) == 0 && b[4] == 2) {
    version = 2;
    const unsigned flags = b[5];
    order = flags & 0x04;
    msg_head = order ? 6 : 4;
    const std::size_t at = 6 + ((flags & 0x20) ? 16 : 0) + ((flags & 0x10) ? 4 : 0);
    const unsigned w = 1u << (flags & 3);
    todo.push_back({header_addr + at + w, le(&b[at], w)});
  } else {
    return "";
  }
  // HDF5 allocates each chunk at its stated size before reading it: the first chunk and every
  // continuation must lie inside the file.
  for (int chunks = 0; !todo.empty() && chunks < 64; ++chunks) {
    const Chunk c = todo.back();
    todo.pop_back();
    if (c.size > room(c.addr)) return "object header larger than the file";
    const auto chunk = f.read(s.base + c.addr, c.size);
    // Version 2: a continuation chunk starts with "OCHK" and its length counts its checksum;
    // chunk 0's size counts only its messages.
    const bool ochk = version == 2 && chunks > 0;
    std::uint64_t p = ochk ? 4 : 0;
    const std::uint64_t end = ochk ? (c.size >= 4 ? c.size - 4 : 0) : c.size;
    while (p + msg_head <= end) {
      const unsigned type = version == 1 ? static_cast<unsigned>(le(&chunk[p], 2)) : chunk[p];
      const std::uint64_t size = version == 1 ? le(&chunk[p + 2], 2) : le(&chunk[p + 1], 2);
      const std::uint64_t body = p + msg_head;
      if (body + size > end) break;  // HDF5 refuses it
      // HDF5 decodes a continuation's address and length whatever size the message states.
      if (type == 0x10 && body + s.addr + s.length <= end) {
        const std::uint64_t addr = le(&chunk[body], s.addr), len = le(&chunk[body + s.addr], s.length);
        if (addr > f.eof || len > room(addr)) return "object header continuation past the end of the file";
        todo.push_back({addr, len});
      }
      p = body + size;
    }
  }
  return "";
}

std::string root_header_problem(int fd) {
  struct stat st {};
  if (fd < 0 || ::fstat(fd, &st) != 0) return "";
  FileBytes f{fd, static_cast<std::uint64_t>(st.st_size)};
  const Sizes s = superblock(f);
  if (!s.ok) return "";
  const auto b = f.read(s.base, 8 + 64 + 4 * 8);
  const unsigned version = b[8];
  // The root's object header address: in the root group's symbol table entry (versions 0 and
  // 1, after the base, free-space, end-of-file and driver addresses), or after the base,
  // extension and end-of-file addresses (versions 2 and 3).
  const std::size_t at = version == 0 ? 24 + 4 * s.addr + s.addr
                       : version == 1 ? 28 + 4 * s.addr + s.addr
                       : version <= 3 ? 12 + 3 * s.addr
                                      : 0;
  if (at == 0 || at + s.addr > b.size()) return "";
  return header_size_problem(fd, le(&b[at], s.addr));
}

std::string header_overrun(int fd, std::uint64_t header_addr) {
  struct stat st {};
  if (fd < 0 || ::fstat(fd, &st) != 0) return "";
  FileBytes f{fd, static_cast<std::uint64_t>(st.st_size)};
  const Sizes s = superblock(f);
  if (!s.ok) return "";  // HDF5 cannot have opened it
  const auto prefix = f.read(s.base + header_addr, 16);
  if (prefix[0] != 1) return "";  // "OHDR" (version 2, checksummed) or a version HDF5 refuses
  struct Chunk {
    std::uint64_t addr, size;
  };
  std::vector<Chunk> todo{{header_addr + 16, le(prefix.data() + 8, 4)}};
  // HDF5 has loaded every chunk already (H5Oget_info, below), refusing chunks past the end of
  // the file and misaligned messages; these bounds only keep the walk itself finite.
  std::set<std::uint64_t> seen;
  std::uint64_t read = 0;
  while (!todo.empty()) {
    const Chunk c = todo.back();
    todo.pop_back();
    read += c.size;
    if (!seen.insert(c.addr).second || c.size > f.eof || read > f.eof) return "";
    const auto chunk = f.read(s.base + c.addr, c.size);
    for (std::uint64_t p = 0; p + 8 <= chunk.size();) {
      const unsigned type = static_cast<unsigned>(le(&chunk[p], 2));
      const std::uint64_t size = le(&chunk[p + 2], 2);
      const unsigned flags = chunk[p + 4];
      const std::uint64_t body = p + 8;
      if (body + size > chunk.size()) return "";  // HDF5 refuses a message past its chunk
      const unsigned char* m = chunk.data() + body;
      std::string why;
      if (flags & 0x02) {
        // shared: the message holds a reference, not the value
      } else if (type == 0x000C) {
        why = attribute_overrun(m, size, f, s);
      } else if (type == 0x0002) {  // decoded by HDF5 whatever size the message states
        why = link_info_problem(m, chunk.size() - body, f, s);
      } else if (type == 0x0004 || type == 0x0005) {
        why = fill_overrun(type, m, size);
      } else if (type == 0x0008) {
        why = layout_overrun(m, size);
      } else if (type == 0x0010 && body + s.addr + s.length <= chunk.size()) {  // as above
        todo.push_back({le(m, s.addr), le(m + s.addr, s.length)});
      }
      if (!why.empty()) return why;
      p = body + size;
    }
  }
  return "";
}

bool check_object_header(hid_t loc, const char* name, const std::string& file, const std::string& obj) {
  Hid<H5Fclose> fid(H5Iget_file_id(loc));
  // A file open for writing has headers in HDF5's cache that the disk does not hold yet, and is
  // one huauv is writing: only files opened to read are checked.
  unsigned intent = 0;
  if (fid.ok() && H5Fget_intent(fid.get(), &intent) >= 0 && (intent & H5F_ACC_RDWR))
    return H5Oexists_by_name(loc, name, H5P_DEFAULT) > 0;
  void* handle = nullptr;
  if (!fid.ok() || H5Fget_vfd_handle(fid.get(), H5P_DEFAULT, &handle) < 0 || !handle) return false;
  const int fd = *static_cast<int*>(handle);
  fid.reset();  // now, not after a failed call below: closing clears HDF5's error stack
  // HDF5 allocates a header's first chunk at the size the header states before it reads it (a
  // damaged size asked for 4 GiB): the link gives the address, so the size is checked first.
  H5L_info_t link;
  if (std::strcmp(name, "/") != 0 && H5Lget_info(loc, name, &link, H5P_DEFAULT) >= 0 && link.type == H5L_TYPE_HARD)
    if (const std::string why = header_size_problem(fd, link.u.address); !why.empty())
      throw IoError(file + ": " + norm_path(obj) + ": corrupt object header (" + why + ")");
  H5O_info_t info;
  if (H5Oget_info_by_name2(loc, name, &info, H5O_INFO_BASIC, H5P_DEFAULT) < 0) return false;
  const std::string why = header_overrun(fd, info.addr);
  if (!why.empty()) throw IoError(file + ": " + norm_path(obj) + ": corrupt object header (" + why + ")");
  return true;
}

}  // namespace huauv::io::detail
