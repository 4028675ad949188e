// lib/common/framing: the bytes of a frame against the layout of docs/policy_format.md, worked by
// hand (FNV-1a 64 from its published test vectors), and every malformed frame refused by name.
#include <gtest/gtest.h>

#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "common/framing.hpp"

using namespace huauv;

namespace {

const FrameFormat kFile{{'H', 'U', 'A', 'U', 'V', 'T', 'S', 'T'}, 3, "test file", 0};
const FrameFormat kBlob{{'H', 'U', 'A', 'U', 'V', 'B', 'L', 'B'}, 1, "test blob", 2};

std::vector<std::uint8_t> frame_of(const FrameFormat& f, const std::string& payload,
                                   std::initializer_list<std::uint32_t> head = {}) {
  ByteWriter w;
  const std::size_t at = begin_frame(w, f, head);
  w.put_bytes(payload.data(), payload.size());
  end_frame(w, at);
  return w.take();
}

std::string error_of(const std::vector<std::uint8_t>& bytes, const FrameFormat& f, FrameEnd end) {
  ByteReader r(bytes);
  try {
    read_frame(r, f, end);
  } catch (const FormatError& e) {
    return e.what();
  }
  return "";
}

void put_le(std::vector<std::uint8_t>& v, std::uint64_t x, int bytes) {
  for (int i = 0; i < bytes; ++i) v.push_back(static_cast<std::uint8_t>(x >> (8 * i)));
}

}  // namespace

TEST(Framing, Fnv1aMatchesPublishedVectors) {
  // Fowler, Noll, Vo: FNV-1a 64 of "", "a" and "foobar".
  EXPECT_EQ(fnv1a64(nullptr, 0), 0xcbf29ce484222325ULL);
  EXPECT_EQ(fnv1a64(reinterpret_cast<const std::uint8_t*>("a"), 1), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(fnv1a64(reinterpret_cast<const std::uint8_t*>("foobar"), 6), 0x85944171f73967e8ULL);
}

TEST(Framing, BytesAreMagicVersionHeadLengthPayloadChecksum) {
  const auto got = frame_of(kBlob, "foobar", {7, 0x01020304});
  std::vector<std::uint8_t> want = {'H', 'U', 'A', 'U', 'V', 'B', 'L', 'B'};
  put_le(want, 1, 4);           // version
  put_le(want, 7, 4);           // head fields
  put_le(want, 0x01020304, 4);
  put_le(want, 6, 8);           // payload length
  for (char c : std::string("foobar")) want.push_back(static_cast<std::uint8_t>(c));
  put_le(want, 0x85944171f73967e8ULL, 8);
  EXPECT_EQ(got, want);

  ByteReader r(got);
  Frame f = read_frame(r, kBlob, FrameEnd::input);
  EXPECT_EQ(f.head[0], 7u);
  EXPECT_EQ(f.head[1], 0x01020304u);
  EXPECT_EQ(f.payload.remaining(), 6u);
  EXPECT_EQ(std::memcmp(f.payload.current(), "foobar", 6), 0);
  EXPECT_TRUE(r.at_end());
}

TEST(Framing, NestedFrameIsReadWhereItEnds) {
  ByteWriter w;
  const std::size_t outer = begin_frame(w, kFile);
  w.put<std::uint32_t>(42);
  const std::size_t inner = begin_frame(w, kBlob, {1, 2});
  w.put<std::uint64_t>(99);
  end_frame(w, inner);
  w.put<std::uint32_t>(43);  // after the inner frame, inside the outer payload
  end_frame(w, outer);
  ByteReader r(w.bytes());
  ByteReader p = read_frame(r, kFile, FrameEnd::input).payload;
  EXPECT_EQ(p.get<std::uint32_t>("a"), 42u);
  Frame in = read_frame(p, kBlob, FrameEnd::any);
  EXPECT_EQ(in.payload.get<std::uint64_t>("b"), 99u);
  EXPECT_EQ(p.get<std::uint32_t>("c"), 43u);
  EXPECT_TRUE(p.at_end());
}

TEST(Framing, MalformedFramesAreRefusedByName) {
  const auto good = frame_of(kFile, "payload");
  EXPECT_EQ(error_of(good, kFile, FrameEnd::input), "");

  auto cut = [&](std::size_t n) { return std::vector<std::uint8_t>(good.begin(), good.begin() + n); };
  EXPECT_EQ(error_of(cut(0), kFile, FrameEnd::input), "not a huauv test file, or one truncated in its header (0 bytes)");
  EXPECT_EQ(error_of(cut(5), kFile, FrameEnd::input), "not a huauv test file, or one truncated in its header (5 bytes)");
  EXPECT_EQ(error_of(cut(10), kFile, FrameEnd::input), "test file truncated in its header (10 of its 20 bytes)");
  EXPECT_EQ(error_of(cut(good.size() - 1), kFile, FrameEnd::input),
            "test file truncated (payload claims 7 bytes, 14 remain including the checksum)");

  auto magic = good;
  magic[7] = 'X';
  EXPECT_EQ(error_of(magic, kFile, FrameEnd::input), "not a huauv test file (bad magic)");
  auto version = good;
  version[8] = 4;
  EXPECT_EQ(error_of(version, kFile, FrameEnd::input), "test file format version 4, this huauv reads version 3");
  auto padded = good;
  padded.push_back(0);
  EXPECT_EQ(error_of(padded, kFile, FrameEnd::input),
            "test file padded (payload claims 7 bytes, 16 remain including the checksum)");
  EXPECT_EQ(error_of(padded, kFile, FrameEnd::any), "");  // a frame inside a payload may be followed by more
  for (std::size_t i = 20; i < good.size(); ++i) {  // payload and checksum
    auto flipped = good;
    flipped[i] ^= 0x10;
    EXPECT_EQ(error_of(flipped, kFile, FrameEnd::input), "test file checksum mismatch (corrupt file)") << i;
  }
  // A length near 2^64 must not wrap around the bounds check.
  for (std::uint64_t len : {std::numeric_limits<std::uint64_t>::max(), std::numeric_limits<std::uint64_t>::max() - 7}) {
    auto huge = good;
    std::memcpy(huge.data() + 12, &len, 8);
    EXPECT_NE(error_of(huge, kFile, FrameEnd::input).find("test file truncated (payload claims"), std::string::npos);
    EXPECT_NE(error_of(huge, kFile, FrameEnd::any).find("test file truncated (payload claims"), std::string::npos);
  }
}

TEST(Framing, HasMagicTellsFormatsApart) {
  const auto f = frame_of(kFile, "");
  EXPECT_TRUE(has_magic(f.data(), f.size(), kFile));
  EXPECT_FALSE(has_magic(f.data(), f.size(), kBlob));
  EXPECT_FALSE(has_magic(f.data(), 7, kFile));
}
