// The framing of huauv's binary files, one definition for the training checkpoint, the agent
// state inside it and the policy file:
//   magic (8 bytes) | u32 format version | u32 head fields | u64 payload length | payload |
//   u64 FNV-1a 64 of the payload
// The reader checks every field against the bytes there are before it trusts it, and throws
// FormatError naming the format ("policy file truncated in its header"); callers add the path.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <initializer_list>

#include "common/serialize.hpp"

namespace huauv {

struct FrameFormat {
  std::array<char, 8> magic;
  std::uint32_t version;
  const char* name;         // in messages: "checkpoint", "policy file"
  std::size_t head_fields;  // u32 fields between the version and the length (the agent's method)
};

// Writes magic, version and `head` (head_fields values); the payload follows, then end_frame
// with the offset returned here. Frames nest: a payload may hold another frame.
std::size_t begin_frame(ByteWriter& w, const FrameFormat& f, std::initializer_list<std::uint32_t> head = {});
void end_frame(ByteWriter& w, std::size_t begin);

// Whether the frame must end the bytes (a file) or may be followed by more (a frame that is
// part of a payload).
enum class FrameEnd { input, any };

struct Frame {
  std::array<std::uint32_t, 4> head{};  // the head fields, in order
  ByteReader payload;
};
// Reads a frame of format f from r: magic, version, head, length and checksum checked; r is
// left after the checksum.
Frame read_frame(ByteReader& r, const FrameFormat& f, FrameEnd end);

// Whether the n bytes at p begin with f's magic (telling one huauv file from another).
bool has_magic(const std::uint8_t* p, std::size_t n, const FrameFormat& f);

}  // namespace huauv
