// The HDF5 file format on the command line: a file of format 1 (an older binary) reports as the
// same run written now in format 2, and a damaged format-2 file exits 2 naming the file and the
// object, in `huauv report` and `huauv view`.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli_test_util.hpp"
#include "io/h5_output.hpp"

namespace fs = std::filesystem;
using huauv::test::run_huauv;
using huauv::test::tmp_path;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// A run directory holding one eval file, eval/lee_s0.h5; returns the file.
fs::path run_dir_with(const fs::path& dir) {
  fs::remove_all(dir);
  fs::create_directories(dir / "eval");
  fs::create_directories(dir / "rep");
  return dir / "eval" / "lee_s0.h5";
}

// The byte offset of the middle of a dataset's first chunk.
haddr_t chunk_middle(const fs::path& file, const char* ds) {
  hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  hid_t d = H5Dopen2(f, ds, H5P_DEFAULT);
  hid_t sp = H5Dget_space(d);
  haddr_t addr = 0;
  hsize_t size = 0, off[1];
  unsigned mask = 0;
  EXPECT_GE(H5Dget_chunk_info(d, sp, 0, off, &mask, &addr, &size), 0);
  H5Sclose(sp);
  H5Dclose(d);
  H5Fclose(f);
  return addr + size / 2;
}

bool view_built() {
  static const bool built = run_huauv("view --help").rc == 0 &&
                            run_huauv("view " + std::string(HUAUV_SOURCE_DIR) + "/tests/data/h5_format1_eval.h5 --no-replay --out " +
                                      tmp_path("huauv_h5fmt_", "probe.html").string())
                                    .out.find("built without the viewer page") == std::string::npos;
  return built;
}

}  // namespace

// tests/data/h5_format1_eval.h5 (commit 5e287fd, `eval default --trials 3 --seed 0
// --no-trajectories`) and the same eval now: the report's tables are identical.
TEST(CliH5Format, FormatOneFileReportsAsTheSameRunNow) {
  const fs::path a = tmp_path("huauv_h5fmt_", "old"), b = tmp_path("huauv_h5fmt_", "new");
  fs::copy_file(std::string(HUAUV_SOURCE_DIR) + "/tests/data/h5_format1_eval.h5", run_dir_with(a));
  const fs::path now = run_dir_with(b);
  ASSERT_EQ(run_huauv("eval default --trials 3 --seed 0 --no-trajectories --out " + now.string()).rc, 0);
  EXPECT_EQ(huauv::io::H5Reader((a / "eval" / "lee_s0.h5").string()).get_attr_int("/", "io_format_version"), 1);
  EXPECT_EQ(huauv::io::H5Reader(now.string()).get_attr_int("/", "io_format_version"), 3);
  for (const fs::path& d : {a, b}) {
    const auto r = run_huauv("report " + d.string() + " --out " + (d / "rep").string());
    ASSERT_EQ(r.rc, 0) << r.out;
  }
  for (const char* t : {"table2.csv", "table2_per_seed.csv"}) EXPECT_EQ(slurp(a / "rep" / t), slurp(b / "rep" / t)) << t;
  const auto tables = [](const fs::path& md) {  // the provenance names the binaries' commits
    const std::string s = slurp(md);
    return s.substr(0, s.find("## Provenance"));
  };
  EXPECT_EQ(tables(a / "rep" / "table2.md"), tables(b / "rep" / "table2.md"));
  EXPECT_NE(slurp(a / "rep" / "table2.csv").find("100"), std::string::npos);  // 3 of 3 arrived
  if (view_built()) {
    const auto v = run_huauv("view " + (a / "eval" / "lee_s0.h5").string() + " --no-replay --out " + (a / "v.html").string());
    EXPECT_EQ(v.rc, 0) << v.out;
  }
}

// A byte flipped in the chunk of /eval/t_air, and the file cut short: exit 2, the file and (for
// the chunk) the column named; never a table of other numbers.
TEST(CliH5Format, DamagedFileExitsTwoNamingIt) {
  const fs::path d = tmp_path("huauv_h5fmt_", "bad");
  const fs::path f = run_dir_with(d);
  ASSERT_EQ(run_huauv("eval default --trials 3 --seed 0 --no-trajectories --out " + f.string()).rc, 0);
  const std::string good = slurp(f);
  std::string bad = good;
  bad[chunk_middle(f, "/eval/t_air")] ^= 0x20;
  std::ofstream(f, std::ios::binary) << bad;
  auto r = run_huauv("report " + d.string() + " --out " + (d / "rep").string());
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find(f.string() + ":/eval/t_air"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(d / "rep" / "table2.csv"));
  if (view_built()) {
    r = run_huauv("view " + f.string() + " --no-replay --out " + (d / "v.html").string());
    EXPECT_EQ(r.rc, 2) << r.out;
    EXPECT_NE(r.out.find(f.string()), std::string::npos) << r.out;
  }
  std::ofstream(f, std::ios::binary) << good.substr(0, good.size() / 2);
  r = run_huauv("report " + d.string() + " --out " + (d / "rep").string());
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find(f.string()), std::string::npos) << r.out;
}
