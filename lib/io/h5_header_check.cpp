// Internal to lib/io: version-1 object headers checked whole before HDF5 1.10 decodes them.
//
// Version-1 headers (HDF5's 1.0 format: huauv's format-1 files) carry no checksum, and HDF5
// 1.10 decodes their messages by sizes read from inside them: an attribute copies (datatype
// size x dataspace points) bytes of value, a fill value and a compact layout copy their stated
// sizes, a continuation is allocated at its stated length, addresses are followed unchecked.
// fuzz_h5 found nine such crashes, one message kind at a time (docs/testing.md). So a version-1
// header is read here from the file, before HDF5 loads it, and must be one that huauv (or h5py)
// writes: every message of a type from the table below, each checked against its own length
// and the file (the format: HDF5 File Format Specification 2.0, IV.A), the addresses it names
// holding what they should. Anything else is refused: external files, compound, enum and array
// types, shared messages. Version-2 headers ("OHDR") are checksummed: only their chunk sizes
// are checked (HDF5 allocates a chunk before it verifies it).
#include "io/h5_header_check.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cstring>
#include <set>
#include <vector>

#include "io/h5_superblock.hpp"

namespace huauv::io::detail {

namespace {

using u64 = std::uint64_t;
u64 le(const unsigned char* p, unsigned n) { return decode_le(p, n); }
u64 pad8(u64 n) { return (n + 7) & ~u64{7}; }

// The file as the checks read it: its size and the superblock's sizes, read once a check.
struct View {
  int fd = -1;
  u64 eof = 0, base = 0;
  unsigned A = 8, L = 8;  // sizes of addresses and lengths
  bool ok = false;
  std::vector<unsigned char> read(u64 off, u64 n) const {  // file offset; zeros past the end
    std::vector<unsigned char> b(static_cast<size_t>(n), 0);
    if (!read_zero_filled(fd, eof, off, b.data(), b.size())) std::fill(b.begin(), b.end(), 0);
    return b;
  }
  std::vector<unsigned char> at(u64 addr, u64 n) const { return read(base + addr, n); }  // HDF5 address
  u64 room(u64 addr) const { return eof - std::min(eof, base + addr); }  // bytes from addr to the end
  bool undefined(const unsigned char* p) const {
    for (unsigned k = 0; k < A; ++k)
      if (p[k] != 0xFF) return false;
    return true;
  }
};

View view_of(int fd) {
  struct stat st {};
  View v;
  if (fd < 0 || ::fstat(fd, &st) != 0) return v;
  v.fd = fd;
  v.eof = static_cast<u64>(st.st_size);
  const Superblock s = find_superblock(fd, v.eof);
  v.base = s.base;
  v.A = s.addr_size;
  v.L = s.length_size;
  v.ok = s.found && valid_size(v.A) && valid_size(v.L);
  return v;
}

// The size of object `idx` of the global heap collection at `addr`; -1 where the collection
// holds no such object (HDF5 1.10 only asserts it, and reads a wild pointer in a release build),
// -2 where the object runs past the collection.
std::int64_t heap_object_size(const View& f, u64 addr, u64 idx) {
  const unsigned L = f.L;
  if (idx == 0 || addr > f.eof) return -1;
  const auto head = f.at(addr, 8 + L);
  if (std::memcmp(head.data(), "GCOL", 4) != 0 || head[4] != 1) return -1;
  const u64 size = le(head.data() + 8, L);
  if (size > f.room(addr)) return -1;
  const auto heap = f.at(addr, size);
  for (u64 p = 8 + L; p + 8 + L <= size;) {
    const u64 id = le(&heap[p], 2), obj = le(&heap[p + 8], L);
    if (id == 0) break;  // the free space: the last object
    if (id == idx) return obj > size - p - 8 - L ? -2 : static_cast<std::int64_t>(obj);
    if (obj > size) break;
    p += 8 + L + pad8(obj);
  }
  return -1;
}

// Why the datatype at `t`, `n` bytes long, is not one huauv reads, or "": numbers of 1, 2, 4 or
// 8 bytes using all their bits (HDF5 converts by the stated size, offset and precision: a
// string's base type of 1.1 GB made it take 3.3 GB), IEEE floats, strings and variable-length
// strings or sequences of those.
std::string datatype_problem(const unsigned char* t, u64 n, int depth = 0) {
  if (n < 8) return "datatype shorter than its header";
  const unsigned version = t[0] >> 4, cls = t[0] & 0x0F;
  if (version < 1 || version > 3) return "datatype version " + std::to_string(version);
  const u64 size = le(t + 4, 4);
  const auto width = [&] { return size == 1 || size == 2 || size == 4 || size == 8; };
  switch (cls) {
    case 0: {  // fixed point: bit offset, precision
      if (n < 12) return "datatype shorter than its properties";
      if (!width()) return "number datatype of " + std::to_string(size) + " bytes";
      if (le(t + 8, 2) != 0 || le(t + 10, 2) != 8 * size) return "datatype's bits outside its size";
      return "";
    }
    case 1: {  // floating point: IEEE single or double, as every writer huauv reads makes them
      if (n < 20) return "datatype shorter than its properties";
      if (size != 4 && size != 8) return "number datatype of " + std::to_string(size) + " bytes";
      const bool dbl = size == 8;
      const unsigned char want[8] = {0, 0, static_cast<unsigned char>(dbl ? 64 : 32), 0,
                                     static_cast<unsigned char>(dbl ? 52 : 23), static_cast<unsigned char>(dbl ? 11 : 8),
                                     0, static_cast<unsigned char>(dbl ? 52 : 23)};
      if (std::memcmp(t + 8, want, 8) != 0 || le(t + 16, 4) != (dbl ? 1023u : 127u) ||
          t[2] != 8 * size - 1 || ((t[1] >> 4) & 3) != 2)
        return "datatype's bits outside its size";
      return "";
    }
    case 3:  // fixed-length string
      return size >= 1 && size <= (u64{1} << 20) ? "" : "string datatype of " + std::to_string(size) + " bytes";
    case 9: {  // variable length: a heap ID (length, collection address, index) of a base type
      if (depth > 0) return "variable-length datatype inside another";
      if (n < 16) return "datatype shorter than its properties";
      const std::string why = datatype_problem(t + 8, n - 8, depth + 1);
      if (!why.empty()) return why;
      if ((t[1] & 0x0F) == 1 && ((t[8] & 0x0F) != 0 || le(t + 12, 4) != 1))
        return "variable-length string of a base type other than bytes";
      return "";
    }
    default:
      return "datatype class " + std::to_string(cls) + ", which huauv never writes";
  }
}

// Why the dataspace at `s`, `n` bytes long, is not a valid version 1 or 2 scalar, simple or null
// one, or "". Sets `points` to its number of points (saturating).
std::string dataspace_problem(const unsigned char* s, u64 n, unsigned L, u64& points) {
  if (n < 4) return "dataspace shorter than its header";
  const unsigned version = s[0], rank = s[1], flags = s[2];
  if (rank > 32) return "dataspace of rank " + std::to_string(rank);
  u64 dims_at = 0;
  points = 1;
  if (version == 1) {
    if (flags & ~1u) return "dataspace with a permutation";
    dims_at = 8;
  } else if (version == 2) {
    if (flags & ~1u || s[3] > 2) return "dataspace of an unknown type";
    if (s[3] == 2) points = 0;  // null
    dims_at = 4;
  } else {
    return "dataspace version " + std::to_string(version);
  }
  const u64 dims_len = u64{rank} * L * ((flags & 1) ? 2 : 1);
  if (dims_at + dims_len > n) return "dataspace's dimensions past its length";
  for (unsigned i = 0; i < rank && points > 0; ++i) {
    const u64 d = le(s + dims_at + u64{i} * L, L);
    points = d != 0 && points > ~u64{0} / d ? ~u64{0} : points * d;
  }
  return "";
}

// An attribute: its name, datatype and dataspace inside the message, its value too, and a
// variable-length value's elements (length, heap collection, object index) naming objects of
// their heap at least that long.
std::string attribute_problem(const unsigned char* b, u64 n, const View& f) {
  if (n < 8) return "attribute message shorter than its header";
  const unsigned version = b[0];
  if (version < 1 || version > 3) return "attribute version " + std::to_string(version);
  if (version >= 2 && (b[1] & 0x03)) return "attribute with a shared datatype or dataspace";
  const u64 name = le(b + 2, 2), dt = le(b + 4, 2), ds = le(b + 6, 2);
  const auto part = [&](u64 k) { return version == 1 ? pad8(k) : k; };
  const u64 dt_at = (version == 3 ? 9 : 8) + part(name);
  const u64 ds_at = dt_at + part(dt);
  const u64 data_at = ds_at + part(ds);
  if (data_at > n) return "attribute's name, datatype and dataspace past its message";
  if (name == 0 || b[dt_at - part(name) + name - 1] != 0) return "attribute name without its end";
  if (dt < 8) return "attribute datatype shorter than its header";
  const u64 elem = le(b + dt_at + 4, 4);
  const unsigned cls = b[dt_at] & 0x0F;
  // A damaged size of 6 for a heap ID (length, collection address, index) made H5A__read copy
  // 16 bytes out of 6.
  const u64 heap_id = 4 + f.A + 4;
  if (cls == 9 && elem != heap_id)
    return "attribute's variable-length datatype of " + std::to_string(elem) + " bytes, not " + std::to_string(heap_id);
  if (const std::string why = datatype_problem(b + dt_at, dt); !why.empty()) return "attribute's " + why;
  u64 points = 0;
  if (const std::string why = dataspace_problem(b + ds_at, ds, f.L, points); !why.empty()) return "attribute " + why;
  if ((elem != 0 && points > n / elem) || data_at + elem * points > n) return "attribute value past its message";
  if (cls == 9 && points <= 4096) {
    for (u64 i = 0; i < points; ++i) {
      const unsigned char* e = b + data_at + i * elem;
      const u64 len = le(e, 4);
      if (len == 0) continue;  // empty: HDF5 reads no heap object
      const std::int64_t have = heap_object_size(f, le(e + 4, f.A), le(e + 4 + f.A, 4));
      if (have == -1) return "attribute's variable-length value not in its global heap";
      if (have == -2) return "attribute's variable-length value past its global heap";
      if (static_cast<u64>(have) < len) return "attribute's variable-length value longer than its heap object";
    }
  }
  return "";
}

bool holds(const View& f, u64 addr, const char* sig) {
  return addr <= f.eof && f.room(addr) >= 16 && std::memcmp(f.at(addr, 4).data(), sig, 4) == 0;
}

// A link info message (new-style groups, which format 1 has too: creation order is tracked)
// names a fractal heap and one or two v2 B-trees of the group's dense links. Their headers are
// checksummed, but HDF5 1.10 first reads them from wherever the address points: a damaged
// address made it copy from a wild pointer (H5F__accum_read). HDF5 decodes the message
// whatever size it states, so `n` is the rest of its chunk.
std::string link_info_problem(const unsigned char* b, u64 n, const View& f) {
  if (n < 2 || b[0] != 0) return "link info version " + std::to_string(n < 2 ? 0 : b[0]);
  const unsigned flags = b[1];
  if (flags & ~3u) return "link info with unknown flags";
  u64 at = 2 + ((flags & 1) ? 8 : 0);
  const unsigned count = (flags & 2) ? 3 : 2;
  if (at + u64{count} * f.A > n) return "link info past its message";
  const char* sig[3] = {"FRHP", "BTHD", "BTHD"};
  for (unsigned i = 0; i < count; ++i, at += f.A)
    if (!f.undefined(b + at) && !holds(f, le(b + at, f.A), sig[i]))
      return "link info names no " + std::string(i == 0 ? "fractal heap" : "v2 B-tree") + " at its address";
  return "";
}

// A link in the header (a compact group): a hard link with its name inside the message.
std::string link_problem(const unsigned char* b, u64 n, const View& f) {
  if (n < 2 || b[0] != 1) return "link message version " + std::to_string(n < 2 ? 0 : b[0]);
  const unsigned flags = b[1];
  if (flags & ~0x1Fu) return "link with unknown flags";
  u64 p = 2;
  if (flags & 0x08) {
    if (p + 1 > n) return "link past its message";
    if (b[p] != 0) return "link of type " + std::to_string(b[p]) + " (huauv writes hard links only)";
    ++p;
  }
  p += (flags & 0x04) ? 8 : 0;  // creation order
  p += (flags & 0x10) ? 1 : 0;  // character set
  const unsigned w = 1u << (flags & 3);
  if (p + w > n) return "link past its message";
  const u64 len = le(b + p, w);
  p += w;
  if (len == 0 || len > n || p + len + f.A > n) return "link name past its message";
  if (le(b + p + len, f.A) >= f.eof) return "link to an object past the end of the file";
  return "";
}

std::string group_info_problem(const unsigned char* b, u64 n) {
  if (n < 2 || b[0] != 0) return "group info version";
  if (b[1] & ~3u) return "group info with unknown flags";
  return u64{2} + ((b[1] & 1) ? 4 : 0) + ((b[1] & 2) ? 4 : 0) <= n ? "" : "group info past its message";
}

// An old-style group: a v1 B-tree of symbol nodes and a local heap of names.
std::string symbol_table_problem(const unsigned char* b, u64 n, const View& f) {
  if (n < 2 * u64{f.A}) return "symbol table past its message";
  const u64 tree = le(b, f.A), heap = le(b + f.A, f.A);
  if (!holds(f, tree, "TREE") || f.at(tree + 4, 1)[0] != 0) return "symbol table names no group B-tree";
  if (!holds(f, heap, "HEAP")) return "symbol table names no local heap";
  const auto h = f.at(heap, 8 + 2 * f.L + f.A);
  const u64 size = le(&h[8], f.L), data = le(&h[8 + 2 * f.L], f.A);
  if (h[4] != 0 || data > f.eof || size > f.room(data)) return "local heap past the end of the file";
  return "";
}

std::string fill_problem(unsigned type, const unsigned char* b, u64 n) {
  if (type == 0x0004) {  // old fill value: size, value
    if (n < 4) return "fill value message shorter than its header";
    return 4 + le(b, 4) > n ? "fill value past its message" : "";
  }
  if (n < 2) return "fill value message shorter than its header";
  const unsigned version = b[0];
  u64 at = 0;
  if (version == 1 || version == 2) {
    if (n < 4) return "fill value message shorter than its header";
    if (b[3] == 0) return "";  // no value defined
    at = 4;
  } else if (version == 3) {
    if (!(b[1] & 0x20)) return "";  // no value stored
    at = 2;
  } else {
    return "fill value version " + std::to_string(version);
  }
  if (at + 4 > n) return "fill value size past its message";
  const u64 size = le(b + at, 4);
  if ((version == 1 || version == 2) && size >= 0x80000000u) return "";  // negative: undefined
  return at + 4 + size > n ? "fill value past its message" : "";
}

// A chunked dataset's v1 B-tree (node type 1): every node where it says, of its type, and every
// chunk inside the file (HDF5 allocates a chunk's stated size to read it).
std::string chunk_tree_problem(const View& f, u64 root, unsigned ndims, const std::vector<u64>& dim) {
  const u64 key = 8 + 8 * u64{ndims};
  std::vector<std::pair<u64, int>> todo{{root, -1}};
  std::set<u64> seen;
  while (!todo.empty()) {
    const auto [addr, level_want] = todo.back();
    todo.pop_back();
    if (!seen.insert(addr).second || seen.size() > 4096) return "chunk B-tree that loops";
    if (!holds(f, addr, "TREE")) return "chunk B-tree node missing";
    const auto h = f.at(addr, 8 + 2 * u64{f.A});
    const unsigned type = h[4], level = h[5], entries = static_cast<unsigned>(le(&h[6], 2));
    if (type != 1 || (level_want >= 0 && level != static_cast<unsigned>(level_want)) || level > 16 || entries > 4096)
      return "chunk B-tree node of the wrong kind";
    const u64 body = 8 + 2 * u64{f.A}, step = key + f.A;
    if (body + entries * step + key > f.room(addr)) return "chunk B-tree node past the end of the file";
    const auto node = f.at(addr + body, entries * step + key);
    for (unsigned i = 0; i < entries; ++i) {
      const unsigned char* k = node.data() + i * step;
      const u64 child = le(k + key, f.A);
      if (level > 0) {
        todo.push_back({child, static_cast<int>(level) - 1});
        continue;
      }
      const u64 bytes = le(k, 4);
      if (child > f.eof || bytes > f.room(child)) return "chunk past the end of the file";
      for (unsigned d = 0; d + 1 < ndims; ++d)
        if (le(k + 8 + 8 * u64{d}, 8) % dim[d] != 0) return "chunk at an offset off its grid";
    }
  }
  return "";
}

// Version 3 layouts (what HDF5 1.8 and later write): compact data inside the message,
// contiguous data inside the file, a chunk grid of at most 64 MiB a chunk and its B-tree.
std::string layout_problem(const unsigned char* b, u64 n, const View& f) {
  if (n < 2 || b[0] != 3) return "layout version " + std::to_string(n < 2 ? 0 : b[0]);
  switch (b[1]) {
    case 0:
      if (n < 4) return "compact layout shorter than its header";
      return 4 + le(b + 2, 2) > n ? "compact dataset's data past its message" : "";
    case 1: {
      if (2 + u64{f.A} + f.L > n) return "contiguous layout past its message";
      if (f.undefined(b + 2)) return "";
      const u64 addr = le(b + 2, f.A), size = le(b + 2 + f.A, f.L);
      return addr > f.eof || size > f.room(addr) ? "contiguous data past the end of the file" : "";
    }
    case 2: {
      if (n < 3) return "chunked layout past its message";
      const unsigned ndims = b[2];
      if (ndims < 2 || ndims > 33 || 3 + u64{f.A} + 4 * u64{ndims} > n) return "chunked layout past its message";
      std::vector<u64> dim(ndims);
      u64 bytes = 1;
      for (unsigned d = 0; d < ndims; ++d) {
        dim[d] = le(b + 3 + f.A + 4 * d, 4);
        if (dim[d] == 0) return "chunk of size 0";
        bytes = std::min<u64>(bytes * dim[d], u64{1} << 40);
      }
      if (bytes > (u64{1} << 26)) return "chunk of " + std::to_string(bytes) + " bytes";
      return f.undefined(b + 3) ? "" : chunk_tree_problem(f, le(b + 3, f.A), ndims, dim);
    }
    default:
      return "layout class " + std::to_string(b[1]);
  }
}

// Deflate, shuffle and Fletcher32, each with its values inside the message.
std::string filter_problem(const unsigned char* b, u64 n) {
  if (n < 2 || (b[0] != 1 && b[0] != 2)) return "filter pipeline version";
  const unsigned version = b[0], count = b[1];
  if (count > 32) return "filter pipeline of " + std::to_string(count) + " filters";
  u64 p = version == 1 ? 8 : 2;
  for (unsigned i = 0; i < count; ++i) {
    if (p + 2 > n) return "filter past its message";
    const unsigned id = static_cast<unsigned>(le(b + p, 2));
    if (id < 1 || id > 3) return "filter " + std::to_string(id) + ", which huauv never writes";
    const bool named = version == 1 || id >= 256;
    const u64 head = named ? 8 : 6;
    if (p + head > n) return "filter past its message";
    const u64 name = named ? le(b + p + 2, 2) : 0, values = le(b + p + head - 2, 2);
    if (values > 8) return "filter with " + std::to_string(values) + " values";
    p += head + (version == 1 ? pad8(name) : name) + 4 * values + (version == 1 && (values & 1) ? 4 : 0);
    if (p > n) return "filter past its message";
  }
  return "";
}

// Why a version-1 header's message is not one huauv reads, or "". `rest` is what the chunk
// holds from the message's body on (some messages HDF5 decodes whatever size they state).
std::string message_problem(unsigned type, unsigned flags, const unsigned char* m, u64 n, u64 rest, const View& f) {
  if (flags & ~0x05u) return "message flags " + std::to_string(flags) + " (shared or unknown)";
  switch (type) {
    case 0x0000: return "";                                   // NIL: free space
    case 0x0001: {                                            // dataspace
      u64 points = 0;
      return dataspace_problem(m, n, f.L, points);
    }
    case 0x0002: return link_info_problem(m, rest, f);
    case 0x0003: return datatype_problem(m, n);
    case 0x0004: case 0x0005: return fill_problem(type, m, n);
    case 0x0006: return link_problem(m, n, f);
    case 0x0008: return layout_problem(m, n, f);
    case 0x000A: return group_info_problem(m, n);
    case 0x000B: return filter_problem(m, n);
    case 0x000C: return attribute_problem(m, n, f);
    case 0x0010: return "";                                   // continuation: the walk follows it
    case 0x0011: return symbol_table_problem(m, n, f);
    case 0x0012: return n >= 8 && m[0] == 1 ? "" : "modification time past its message";
    default: return "message type " + std::to_string(type) + ", which huauv never writes";
  }
}

// The one walk of a header: every chunk inside the file (HDF5 allocates each at its stated size
// before reading it), and, in a version-1 header, every message checked.
std::string header_problem(const View& f, u64 header_addr) {
  if (!f.ok) return "";  // HDF5 cannot have opened it
  if (header_addr > f.eof) return "object header past the end of the file";
  const auto b = f.at(header_addr, 40);  // a version-2 prefix is at most 34 bytes
  struct Chunk {
    u64 addr, size;
  };
  std::vector<Chunk> todo;
  unsigned version = 0, msg_head = 8;
  if (b[0] == 1) {
    version = 1;
    todo.push_back({header_addr + 16, le(&b[8], 4)});
  } else if (std::memcmp(b.data(), "OHDR", 4) == 0 && b[4] == 2) {
    version = 2;
    const unsigned flags = b[5];
    msg_head = (flags & 0x04) ? 6 : 4;
    const std::size_t at = 6 + ((flags & 0x20) ? 16 : 0) + ((flags & 0x10) ? 4 : 0);
    const unsigned w = 1u << (flags & 3);
    todo.push_back({header_addr + at + w, le(&b[at], w)});
  } else {
    return "";  // HDF5 refuses it
  }
  std::set<u64> seen;
  for (int chunks = 0; !todo.empty(); ++chunks) {
    const Chunk c = todo.back();
    todo.pop_back();
    if (chunks >= 64 || !seen.insert(c.addr).second) return "object header continuations that loop";
    if (c.size > f.room(c.addr)) return "object header larger than the file";
    const auto chunk = f.at(c.addr, c.size);
    // Version 2: a continuation chunk starts with "OCHK" and its length counts its checksum;
    // chunk 0's size counts only its messages.
    const bool ochk = version == 2 && chunks > 0;
    u64 p = ochk ? 4 : 0;
    const u64 end = ochk ? (c.size >= 4 ? c.size - 4 : 0) : c.size;
    while (p + msg_head <= end) {
      const unsigned type = version == 1 ? static_cast<unsigned>(le(&chunk[p], 2)) : chunk[p];
      const u64 size = version == 1 ? le(&chunk[p + 2], 2) : le(&chunk[p + 1], 2);
      const unsigned flags = version == 1 ? chunk[p + 4] : chunk[p + 3];
      const u64 body = p + msg_head;
      if (body + size > end) {
        if (version == 1) return "message past its header chunk";
        break;  // HDF5 refuses it against the checksum
      }
      if (version == 1) {
        if (const std::string why = message_problem(type, flags, &chunk[body], size, end - body, f); !why.empty())
          return why;
      }
      // HDF5 decodes a continuation's address and length whatever size the message states.
      if (type == 0x10 && body + f.A + f.L <= end) {
        const u64 addr = le(&chunk[body], f.A), len = le(&chunk[body + f.A], f.L);
        if (addr > f.eof || len > f.room(addr)) return "object header continuation past the end of the file";
        todo.push_back({addr, len});
      }
      p = body + size;
    }
  }
  return "";
}

// Superblocks of versions 0 and 1 (format 1) carry no checksum either. HDF5 loads a driver
// information block at the size it states, and may use the root entry's cached B-tree and heap:
// huauv's files name no driver block, and a cache must name what the root's header does.
std::string superblock_problem(const View& f, unsigned version) {
  if (version > 1) return "";
  const u64 at = f.base + (version == 0 ? 24 : 28), A = f.A;
  const auto b = f.read(at, 8 * A + 8);  // the four addresses, the root entry to its scratch pad
  if (!f.undefined(&b[3 * A])) return "superblock names a driver information block";
  const unsigned char* entry = &b[4 * A];
  const u64 cache = le(entry + 2 * A, 4);
  if (cache > 1) return "root entry's cache of type " + std::to_string(cache);
  if (cache == 1 && (!holds(f, le(entry + 2 * A + 8, A), "TREE") || !holds(f, le(entry + 3 * A + 8, A), "HEAP")))
    return "root entry's cache names no symbol table";
  return "";
}

}  // namespace

std::string root_header_problem(int fd) {
  const View f = view_of(fd);
  if (!f.ok) return "";
  const Superblock s = find_superblock(fd, f.eof);
  if (const std::string why = superblock_problem(f, s.version); !why.empty()) return why;
  return header_problem(f, s.root_header);
}

bool check_object_header(hid_t loc, const char* name, const std::string& file, const std::string& obj) {
  Hid<H5Fclose> fid(H5Iget_file_id(loc));
  // A file open for writing has headers in HDF5's cache that the disk does not hold yet, and is
  // one huauv is writing: only files opened to read are checked.
  unsigned intent = 0;
  if (fid.ok() && H5Fget_intent(fid.get(), &intent) >= 0 && (intent & H5F_ACC_RDWR))
    return H5Oexists_by_name(loc, name, H5P_DEFAULT) > 0;
  // The root's header was walked before the file opened (root_header_problem, H5Reader): only
  // whether HDF5 loads it is asked here, at each lookup.
  if (std::strcmp(name, "/") == 0) {
    fid.reset();
    H5O_info_t info;
    return H5Oget_info_by_name2(loc, name, &info, H5O_INFO_BASIC, H5P_DEFAULT) >= 0;
  }
  void* handle = nullptr;
  if (!fid.ok() || H5Fget_vfd_handle(fid.get(), H5P_DEFAULT, &handle) < 0 || !handle) return false;
  const View f = view_of(*static_cast<int*>(handle));
  fid.reset();  // now, not after a failed call below: closing clears HDF5's error stack
  const auto refuse = [&](const std::string& why) {
    if (!why.empty()) throw IoError(file + ": " + norm_path(obj) + ": corrupt object header (" + why + ")");
  };
  // The link gives the header's address before HDF5 loads it (a damaged size asked it for 4 GiB).
  H5L_info_t link;
  u64 checked = ~u64{0};
  if (H5Lget_info(loc, name, &link, H5P_DEFAULT) >= 0 && link.type == H5L_TYPE_HARD) {
    refuse(header_problem(f, link.u.address));
    checked = link.u.address;
  }
  H5O_info_t info;
  if (H5Oget_info_by_name2(loc, name, &info, H5O_INFO_BASIC, H5P_DEFAULT) < 0) return false;
  if (info.addr != checked) refuse(header_problem(f, info.addr));
  return true;
}

}  // namespace huauv::io::detail
