#include "common/framing.hpp"

#include <cstring>
#include <string>

namespace huauv {

namespace {
constexpr std::size_t kMagicBytes = 8;

std::string sz(std::size_t n) { return std::to_string(n); }
}  // namespace

std::size_t begin_frame(ByteWriter& w, const FrameFormat& f, std::initializer_list<std::uint32_t> head) {
  if (head.size() != f.head_fields) throw std::invalid_argument(std::string(f.name) + ": wrong number of head fields");
  w.put_bytes(f.magic.data(), kMagicBytes);
  w.put<std::uint32_t>(f.version);
  for (std::uint32_t h : head) w.put<std::uint32_t>(h);
  const std::size_t len_at = w.size();
  w.put<std::uint64_t>(0);  // patched by end_frame
  return len_at;
}

void end_frame(ByteWriter& w, std::size_t begin) {
  const std::size_t payload_at = begin + sizeof(std::uint64_t);
  const std::uint64_t len = w.size() - payload_at;
  w.patch<std::uint64_t>(begin, len);
  w.put<std::uint64_t>(fnv1a64(w.data() + payload_at, len));
}

bool has_magic(const std::uint8_t* p, std::size_t n, const FrameFormat& f) {
  return n >= kMagicBytes && std::memcmp(p, f.magic.data(), kMagicBytes) == 0;
}

Frame read_frame(ByteReader& r, const FrameFormat& f, FrameEnd end) {
  const std::string name = f.name;
  const std::size_t head_bytes = kMagicBytes + sizeof(std::uint32_t) * (1 + f.head_fields) + sizeof(std::uint64_t);
  if (r.remaining() < kMagicBytes)
    throw FormatError("not a huauv " + name + ", or one truncated in its header (" + sz(r.remaining()) + " bytes)");
  if (!has_magic(r.current(), r.remaining(), f)) throw FormatError("not a huauv " + name + " (bad magic)");
  if (r.remaining() < head_bytes)
    throw FormatError(name + " truncated in its header (" + sz(r.remaining()) + " of its " + sz(head_bytes) + " bytes)");
  r.skip(kMagicBytes, "magic");
  const auto version = r.get<std::uint32_t>("format version");
  if (version != f.version)
    throw FormatError(name + " format version " + std::to_string(version) + ", this huauv reads version " +
                      std::to_string(f.version));
  Frame fr{{}, ByteReader(nullptr, 0)};
  for (std::size_t i = 0; i < f.head_fields; ++i) fr.head.at(i) = r.get<std::uint32_t>("head field");
  const auto len = r.get<std::uint64_t>("payload length");
  // remaining() >= 0 here; the checksum's 8 bytes follow the payload.
  const std::size_t room = r.remaining() >= sizeof(std::uint64_t) ? r.remaining() - sizeof(std::uint64_t) : 0;
  if (len > room || r.remaining() < sizeof(std::uint64_t))
    throw FormatError(name + " truncated (payload claims " + std::to_string(len) + " bytes, " + sz(r.remaining()) +
                      " remain including the checksum)");
  if (end == FrameEnd::input && len != room)
    throw FormatError(name + " padded (payload claims " + std::to_string(len) + " bytes, " + sz(r.remaining()) +
                      " remain including the checksum)");
  fr.payload = r.sub(static_cast<std::size_t>(len), "payload");
  const auto sum = r.get<std::uint64_t>("checksum");
  if (sum != fnv1a64(fr.payload.current(), fr.payload.remaining()))
    throw FormatError(name + " checksum mismatch (corrupt file)");
  return fr;
}

}  // namespace huauv
