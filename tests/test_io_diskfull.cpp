// lib/io on a full disk (a real tmpfs; needs root, skipped otherwise): a failed write throws
// IoError with the system's reason, every HDF5 handle is closed afterwards (HDF5 1.10 alone
// cannot close such a file and crashes at exit), a .partial is deleted, and a file appended in
// place keeps the rows of its last completed flush.
#include <gtest/gtest.h>
#include <sys/mount.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include <hdf5.h>

#include "io/atomic_file.hpp"
#include "io/h5_schema.hpp"

namespace fs = std::filesystem;
using namespace huauv::io;

namespace {

struct Row {
  std::int64_t i = 0;
  std::array<double, 16> x{};
};
template <class V>
void fields(V& v, const Row& r) {
  v("i", r.i, "", "row");
  v("x", r.x, "", "payload");
}

class FullDisk : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("huauv_io_full_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    if (::geteuid() != 0) GTEST_SKIP() << "needs a tmpfs mount (run as root): not running as root";
    if (::mount("tmpfs", dir_.c_str(), "tmpfs", 0, "size=256k") != 0)
      GTEST_SKIP() << "needs a tmpfs mount (run as root): " << std::strerror(errno);
    mounted_ = true;
  }
  void TearDown() override {
    EXPECT_EQ(H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_FILE | H5F_OBJ_DATASET | H5F_OBJ_GROUP | H5F_OBJ_ATTR), 0);
    if (mounted_) ::umount2(dir_.c_str(), MNT_DETACH);
    fs::remove_all(dir_);
  }
  // Appends rows with distinct values until a write fails; returns the rows appended.
  static std::int64_t write_until_full(TableOf<Row>& t, std::string& error) {
    Row r;
    try {
      for (r.i = 0; r.i < 10'000'000; ++r.i) {
        r.x.fill(0.001 * static_cast<double>(r.i));  // compresses poorly enough to fill the disk
        r.x[r.i % 16] = static_cast<double>(r.i) * 1.2345678901;
        t.append(r);
      }
    } catch (const IoError& e) {
      error = e.what();
    }
    return r.i;
  }
  fs::path dir_;
  bool mounted_ = false;
};

}  // namespace

TEST_F(FullDisk, CreateThrowsClosesAndRemovesThePartial) {
  const std::string path = (dir_ / "out.h5").string();
  std::string error;
  {
    H5Output out = H5Output::create(path);
    TableOf<Row> t(out, "/t");
    write_until_full(t, error);
    EXPECT_THROW(out.commit(true), IoError);  // broken: only abandon() is left, and it is safe
  }
  EXPECT_NE(error.find("cannot write " + path + ".partial: No space left on device"), std::string::npos) << error;
  EXPECT_FALSE(fs::exists(path + ".partial"));
  EXPECT_FALSE(fs::exists(path));
}

TEST_F(FullDisk, AppendedFileKeepsItsLastFlushedRows) {
  const std::string path = (dir_ / "log.h5").string();
  {
    H5Output out = H5Output::create(path);
    TableOf<Row>(out, "/t");
    out.commit(false);
  }
  std::int64_t flushed = 0;
  std::string error;
  {
    H5Output out = H5Output::open_append(path);
    TableOf<Row> t(out, "/t");
    Row r;
    for (; r.i < 100; ++r.i) t.append(r);
    out.flush();
    flushed = t.rows();
    write_until_full(t, error);
  }
  EXPECT_NE(error.find("No space left on device"), std::string::npos) << error;
  // Free the space, as a user would, then the file reopens (or is refused as damaged, never
  // silently wrong) with at least the flushed rows.
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir_))
    if (e.path() != path) fs::remove(e.path(), ec);
  try {
    H5Output out = H5Output::open_append(path);
    TableOf<Row> t(out, "/t");
    EXPECT_GE(t.rows(), flushed);
    out.close();
    const H5Reader rd(path);
    const auto ids = rd.read_i64("/t/i");
    for (std::int64_t k = 0; k < flushed; ++k) ASSERT_EQ(ids[k], k) << k;  // rows 0..99, flushed before the disk filled
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("damaged"), std::string::npos) << e.what();
  }
}

TEST_F(FullDisk, AtomicWriteLeavesTheOldFileAndNoTemporary) {
  const std::string path = (dir_ / "f.txt").string();
  write_file_atomic(path, "old");
  EXPECT_THROW(write_file_atomic(path, std::string(1 << 20, 'x')), IoError);  // 1 MiB > 256 KiB
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  std::string err;
  try {
    copy_file_atomic(path, (dir_ / "g.txt").string());
    write_file_atomic((dir_ / "big").string(), std::string(300 << 10, 'y'));
  } catch (const IoError& e) {
    err = e.what();
  }
  EXPECT_NE(err.find("No space left on device"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(dir_ / "big.tmp"));
  EXPECT_EQ(fs::file_size(path), 3u);
}
