// Shared by the tests of lib/io's HDF5 layer (tests/test_io_h5_*.cpp): the fixture (a temporary
// directory per test, every HDF5 object closed at the end), the test table's columns and values,
// and helpers for errors, h5py and killed children.
#pragma once
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <hdf5.h>

#include "io/h5_output.hpp"

namespace h5test {

namespace fs = std::filesystem;
using namespace huauv::io;

class H5Test : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("huauv_io_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    // Every file, group, dataset and attribute opened by the module is closed. (Datatypes are
    // not counted: the HDF5 C++ library, when linked, holds its predefined types open.)
    EXPECT_EQ(H5Fget_obj_count(H5F_OBJ_ALL,
                               H5F_OBJ_FILE | H5F_OBJ_DATASET | H5F_OBJ_GROUP | H5F_OBJ_ATTR),
              0);
    if (!HasFailure()) fs::remove_all(dir_);
  }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

inline std::string slurp(const std::string& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

inline bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Deterministic "nasty" doubles: random bit patterns (incl. NaN payloads, subnormals, inf).
inline double nasty(std::uint64_t i) {
  std::uint64_t x = i * 0x9E3779B97F4A7C15ull;
  x ^= x >> 29;
  x *= 0xBF58476D1CE4E5B9ull;
  x ^= x >> 32;
  double d;
  std::memcpy(&d, &x, sizeof d);
  switch (i % 7) {
    case 0: return -0.0;
    case 1: return std::numeric_limits<double>::denorm_min() * static_cast<double>(i);
    case 2: return std::numeric_limits<double>::infinity();
    default: return d;
  }
}

// Value of row r, column c, element k for the 1-D and 2-D test columns.
inline double f64v(std::int64_t r, int k) { return nasty(static_cast<std::uint64_t>(r) * 16 + k); }
inline float f32v(std::int64_t r, int k) { return static_cast<float>(std::sin(0.001 * r + k) * 1e5); }
inline std::int32_t i32v(std::int64_t r, int k) {
  return static_cast<std::int32_t>((r * 2654435761ll + k) % 2147483647ll) - (r % 2 ? 1000000000 : 0);
}
inline std::int64_t i64v(std::int64_t r, int k) {
  if (r == 0) return k ? std::numeric_limits<std::int64_t>::max() : std::numeric_limits<std::int64_t>::min();
  return static_cast<std::int64_t>(static_cast<std::uint64_t>(r) * 0x9E3779B97F4A7C15ull + k);
}
inline std::uint8_t u8v(std::int64_t r, int k) { return static_cast<std::uint8_t>((r * 7 + k * 13) & 0xff); }

inline const std::vector<Column> kAllCols = {
    {"t", DType::f64, 1, "s", "time"},
    {"f", DType::f32, 1},
    {"i", DType::i32, 1},
    {"l", DType::i64, 1},
    {"b", DType::u8, 1},
    {"pos", DType::f64, 3, "m", "position x, y, z"},
    {"q", DType::f32, 4},
    {"ij", DType::i32, 2},
    {"lj", DType::i64, 2},
    {"bits", DType::u8, 5},
};

inline void put_row(Table& t, std::int64_t r) {
  t.put(0, f64v(r, 0));
  t.put(1, f32v(r, 0));
  t.put(2, i32v(r, 0));
  t.put(3, i64v(r, 0));
  t.put(4, u8v(r, 0));
  double p[3] = {f64v(r, 1), f64v(r, 2), f64v(r, 3)};
  t.put(5, p, 3);
  std::array<float, 4> q{f32v(r, 1), f32v(r, 2), f32v(r, 3), f32v(r, 4)};
  t.put(6, q);
  std::vector<std::int32_t> ij{i32v(r, 1), i32v(r, 2)};
  t.put(7, ij);
  std::int64_t lj[2] = {i64v(r, 1), i64v(r, 2)};
  t.put(8, lj, 2);
  std::uint8_t bits[5];
  for (int k = 0; k < 5; ++k) bits[k] = u8v(r, k + 1);
  t.put(9, bits, 5);
  t.end_row();
}

// Checks rows [from, to) of table g in file against put_row(r + offset).
inline void check_rows(const H5Reader& rd, const std::string& g, std::int64_t from, std::int64_t to,
                std::int64_t offset = 0) {
  auto t = rd.read_f64(g + "/t");
  auto f = rd.read_f64(g + "/f");
  auto i = rd.read_i64(g + "/i");
  auto l = rd.read_i64(g + "/l");
  auto b = rd.read_i64(g + "/b");
  auto pos = rd.read_f64_2d(g + "/pos");
  auto q = rd.read_f64_2d(g + "/q");
  auto ij = rd.read_i64_2d(g + "/ij");
  auto lj = rd.read_i64_2d(g + "/lj");
  auto bits = rd.read_i64_2d(g + "/bits");
  ASSERT_GE(static_cast<std::int64_t>(t.size()), to);
  ASSERT_EQ(pos.width, 3);
  ASSERT_EQ(q.width, 4);
  ASSERT_EQ(ij.width, 2);
  ASSERT_EQ(lj.width, 2);
  ASSERT_EQ(bits.width, 5);
  int bad = 0;
  for (std::int64_t r = from; r < to && bad < 5; ++r) {
    std::int64_t v = r + offset;
    bool ok = same_bits(t[r], f64v(v, 0)) && same_bits(f[r], static_cast<double>(f32v(v, 0))) &&
              i[r] == i32v(v, 0) && l[r] == i64v(v, 0) && b[r] == u8v(v, 0);
    for (int k = 0; k < 3; ++k) ok = ok && same_bits(pos(r, k), f64v(v, k + 1));
    for (int k = 0; k < 4; ++k) ok = ok && same_bits(q(r, k), static_cast<double>(f32v(v, k + 1)));
    for (int k = 0; k < 2; ++k) ok = ok && ij(r, k) == i32v(v, k + 1) && lj(r, k) == i64v(v, k + 1);
    for (int k = 0; k < 5; ++k) ok = ok && bits(r, k) == u8v(v, k + 1);
    if (!ok) {
      ADD_FAILURE() << g << " row " << r << " differs (expected values of row " << v << ")";
      ++bad;
    }
  }
}

inline bool have_h5py() {
  static const bool ok = std::system("/usr/bin/python3 -c 'import h5py' >/dev/null 2>&1") == 0;
  return ok;
}

template <class F>
inline std::string error_of(F&& f) {
  try {
    f();
  } catch (const IoError& e) {
    return e.what();
  }
  return "<no IoError>";
}

// Kills this process now: no destructors, no atexit handlers, no HDF5 close.
[[noreturn]] inline void die() {
  ::kill(::getpid(), SIGKILL);
  ::_exit(4);
}

// Runs `child` in a forked process; `child` must end by calling die() (while its H5Output is
// still alive).
template <class F>
inline void run_killed_child(F&& child) {
  pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    try {
      child();
    } catch (...) {
      ::_exit(3);
    }
    ::_exit(5);  // child returned without die()
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status)) << "child exited with " << WEXITSTATUS(status);
  ASSERT_EQ(WTERMSIG(status), SIGKILL);
}

}  // namespace h5test
