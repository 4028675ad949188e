// Binary (de)serialisation for checkpoints and policy files (framed by common/framing.hpp):
// little-endian host PODs appended to a byte vector, and a bounds-checked reader that throws
// FormatError (never reads past the end, never allocates a size it has not checked against the
// bytes that remain).
#pragma once
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace huauv {

// A checkpoint (or other binary blob) that is truncated, corrupt or does not fit the config.
class FormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// FNV-1a 64-bit hash, used as the checkpoint checksum.
inline std::uint64_t fnv1a64(const std::uint8_t* p, std::size_t n) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (std::size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 0x100000001b3ULL;
  }
  return h;
}

class ByteWriter {
 public:
  void put_bytes(const void* p, std::size_t n) {
    if (n == 0) return;
    const std::size_t at = buf_.size();
    buf_.resize(at + n);  // (vector::insert trips a GCC 12 -Wstringop-overflow false positive)
    std::memcpy(buf_.data() + at, p, n);
  }
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    put_bytes(&v, sizeof(T));
  }
  // Count (u64) then the elements.
  template <class T>
  void put_array(const T* p, std::size_t n) {
    static_assert(std::is_trivially_copyable_v<T>);
    put<std::uint64_t>(n);
    put_bytes(p, n * sizeof(T));
  }
  template <class T>
  void put_vector(const std::vector<T>& v) {
    put_array(v.data(), v.size());
  }
  void put_string(const std::string& s) { put_array(s.data(), s.size()); }

  // Overwrite a POD previously written at `offset` (e.g. a length known only later).
  template <class T>
  void patch(std::size_t offset, const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    if (offset + sizeof(T) > buf_.size()) throw std::out_of_range("ByteWriter::patch past end");
    std::memcpy(buf_.data() + offset, &v, sizeof(T));
  }

  std::size_t size() const { return buf_.size(); }
  const std::uint8_t* data() const { return buf_.data(); }
  const std::vector<std::uint8_t>& bytes() const { return buf_; }
  std::vector<std::uint8_t> take() { return std::move(buf_); }

 private:
  std::vector<std::uint8_t> buf_;
};

class ByteReader {
 public:
  ByteReader(const std::uint8_t* p, std::size_t n) : p_(p), n_(n) {}
  explicit ByteReader(const std::vector<std::uint8_t>& v) : ByteReader(v.data(), v.size()) {}

  std::size_t position() const { return pos_; }
  std::size_t remaining() const { return n_ - pos_; }
  bool at_end() const { return pos_ == n_; }
  const std::uint8_t* current() const { return p_ + pos_; }

  void get_bytes(void* dst, std::size_t n, const char* what) {
    need(n, what);
    if (n) std::memcpy(dst, p_ + pos_, n);
    pos_ += n;
  }
  template <class T>
  T get(const char* what) {
    static_assert(std::is_trivially_copyable_v<T>);
    T v;
    get_bytes(&v, sizeof(T), what);
    return v;
  }
  void skip(std::size_t n, const char* what) {
    need(n, what);
    pos_ += n;
  }

  // Reads a count + elements written by put_array; the count must equal `expected`.
  template <class T>
  void get_array(T* dst, std::size_t expected, const char* what) {
    const auto n = get<std::uint64_t>(what);
    if (n != expected)
      throw FormatError(std::string("checkpoint ") + what + " has " + std::to_string(n) +
                        " elements but config wants " + std::to_string(expected));
    get_bytes(dst, expected * sizeof(T), what);
  }
  // Reads a count + elements; the count must be <= max_n and fit in the remaining bytes.
  template <class T>
  std::vector<T> get_vector(const char* what, std::size_t max_n) {
    const auto n = get<std::uint64_t>(what);
    if (n > max_n || n > remaining() / sizeof(T))
      throw FormatError(std::string("checkpoint ") + what + " claims " + std::to_string(n) +
                        " elements, more than " +
                        (n > max_n ? "allowed (" + std::to_string(max_n) + ")"
                                   : "the " + std::to_string(remaining()) + " bytes left"));
    std::vector<T> v(static_cast<std::size_t>(n));
    get_bytes(v.data(), v.size() * sizeof(T), what);
    return v;
  }
  std::string get_string(const char* what, std::size_t max_len = 4096) {
    const auto v = get_vector<char>(what, max_len);
    return std::string(v.begin(), v.end());
  }
  // Reads a string and requires it to equal `expected` (section tags).
  void expect_tag(const std::string& expected) {
    const std::string got = get_string(("tag '" + expected + "'").c_str(), 256);
    if (got != expected)
      throw FormatError("checkpoint section '" + got + "' found where '" + expected +
                        "' was expected (corrupt or incompatible checkpoint)");
  }
  // A reader over the next n bytes; this reader skips past them.
  ByteReader sub(std::size_t n, const char* what) {
    need(n, what);
    ByteReader r(p_ + pos_, n);
    pos_ += n;
    return r;
  }

 private:
  void need(std::size_t n, const char* what) const {
    if (n > n_ - pos_)
      throw FormatError(std::string("checkpoint truncated: reading ") + what + " needs " +
                        std::to_string(n) + " bytes at offset " + std::to_string(pos_) +
                        " but only " + std::to_string(n_ - pos_) + " remain");
  }
  const std::uint8_t* p_;
  std::size_t n_;
  std::size_t pos_ = 0;
};

}  // namespace huauv
