// Internal to lib/io: the state of one open file (FileState) and of one column of a Table
// (Table::ColState), shared by the table writer, the repair check and H5Output.
#pragma once
#include <cstdint>
#include <cstring>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "io/h5_guarded_driver.hpp"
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
  bool committed = false;  // create mode: the .partial was renamed (or deleted), nothing to clean up
  IoGuard guard;           // write failures recorded by the file driver
  hid_t driver = -1;       // its registration, released after the file is closed

  FileState() = default;
  FileState(const FileState&) = delete;
  FileState& operator=(const FileState&) = delete;
  ~FileState() { release_guarded_driver(std::exchange(driver, -1)); }
  std::map<std::string, std::unique_ptr<Table>> tables;

  bool open() const { return fid >= 0; }
  void check_usable(const char* op) const {
    if (!open()) throw IoError(std::string(op) + ": " + final_path + " is not open");
    if (broken)
      throw IoError(std::string(op) + ": an earlier write to " + path +
                    " failed; the file can only be abandoned");
  }
  // After every HDF5 call that may write: a write the driver could not do (ENOSPC, EIO) makes
  // the file broken and throws IoError naming the file and the system's reason.
  void check_io() {
    if (guard.error == 0) return;
    broken = true;
    throw IoError("cannot write " + path + ": " + std::strerror(guard.error));
  }
  void h5flush() {
    ErrGuard g;
    if (H5Fflush(fid, H5F_SCOPE_LOCAL) < 0) {
      broken = true;
      fail("cannot flush " + path);
    }
    check_io();
  }
  void release_tables() noexcept {
    for (auto& [k, t] : tables) t->release();
  }
  // Flushes and closes. On a failure (now or earlier: `broken`) the file is closed without
  // writing anything more (close_discarding()) and IoError is thrown; no HDF5 handle is ever
  // left open (HDF5 1.10 crashes at exit on a file whose H5Fclose failed).
  void close_file();
  // Closes without writing anything more (the driver drops HDF5's remaining writes). The file
  // on disk keeps the state of its last completed write. For a .partial about to be deleted,
  // and for a file whose writes fail (ENOSPC, EIO).
  void close_discarding() noexcept;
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
