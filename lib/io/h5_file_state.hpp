// Internal to lib/io: the state of one open file (FileState) and of one column of a Table
// (Table::ColState), shared by the table writer, the repair check and H5Output.
#pragma once
#include <cstdint>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "io/h5_handles.hpp"

namespace huauv::io {

namespace detail {

constexpr std::int64_t kMaxBlockRows = 4096;
constexpr std::int64_t kMaxBlockBytes = 64ll << 20;  // per table buffer
constexpr std::int64_t kMaxChunkBytes = 256ll << 10; // per column chunk (fits the 1 MiB chunk cache)
constexpr int kDeflateLevel = 4;

struct FileState {
  hid_t fid = -1;
  std::string path;        // the file HDF5 writes
  std::string final_path;  // rename target on commit (== path in append mode)
  bool create_mode = true;
  bool broken = false;     // a write failed: only abandon() is allowed
  std::map<std::string, std::unique_ptr<Table>> tables;

  bool open() const { return fid >= 0; }
  void check_usable(const char* op) const {
    if (!open()) throw IoError(std::string(op) + ": " + final_path + " is not open");
    if (broken)
      throw IoError(std::string(op) + ": an earlier write to " + path +
                    " failed; the file can only be abandoned");
  }
  void h5flush() {
    ErrGuard g;
    if (H5Fflush(fid, H5F_SCOPE_LOCAL) < 0) {
      broken = true;
      fail("cannot flush " + path);
    }
  }
  void release_tables() noexcept {
    for (auto& [k, t] : tables) t->release();
  }
  void close_file() {
    release_tables();
    hid_t f = std::exchange(fid, -1);
    if (f >= 0 && H5Fclose(f) < 0) fail("cannot close " + path);
  }
  // Creates the columns of a new (or empty) group, or opens, checks and repairs existing ones
  // (h5_table_writer.cpp, h5_repair.cpp).
  void open_table(Table& t, bool* created);

 private:
  void create_columns(Table& t, hid_t group, const std::string& where, std::int64_t block);
  void open_existing_columns(Table& t, hid_t group, const std::string& where, const std::set<std::string>& names,
                             const std::vector<std::string>& have, std::int64_t block);
};
}  // namespace detail

struct Table::ColState {
  hid_t ds = -1;
  hid_t mtype = -1;
  int esize = 8;
  int width = 1;
  std::int64_t row_bytes = 8;
  std::vector<unsigned char> buf;
  bool got = false;
};

}  // namespace huauv::io
