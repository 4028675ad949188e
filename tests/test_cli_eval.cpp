// End-to-end tests of `huauv eval` and `huauv config show` through the real binary.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>

#include "config/config.hpp"
#include "cli_test_util.hpp"
#include "io/h5_output.hpp"

namespace fs = std::filesystem;
using namespace huauv;

namespace {
const std::string kBin = HUAUV_BINARY;
const std::string kSrc = HUAUV_SOURCE_DIR;

using huauv::test::CmdResult;
CmdResult run(const std::string& args) { return huauv::test::run_huauv(args); }
fs::path tmp(const std::string& name) { return huauv::test::tmp_path("huauv_cli_", name); }
std::string cfg(const std::string& name) { return kSrc + "/configs/experiments/table2/" + name; }
}  // namespace

TEST(CliEval, LeeWaterToAirWritesTheDocumentedSchema) {
  const auto out = tmp("w2a.h5");
  const CmdResult r = run("eval " + cfg("lee_env1_water_air.yaml") + " --trials 4 --seed 10 --out " + out.string());
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("success 100.0 % (4/4)"), std::string::npos) << r.out;
  io::H5Reader f(out.string());
  EXPECT_EQ(f.get_attr_int("/", "complete"), 1);
  EXPECT_EQ(f.get_attr_int("/", "seed"), 10);
  EXPECT_NE(f.get_attr_string("/", "version").find("commit"), std::string::npos);
  // The stored config is the resolved YAML and parses back to the same experiment.
  const std::string yaml = f.get_attr_string("/", "config");
  EXPECT_EQ(dump_config(parse_config(yaml, "attr")), yaml);
  const auto success = f.read_i64("/eval/success");
  const auto steps = f.read_i64("/eval/steps");
  const auto seeds = f.read_i64("/eval/seed");
  const auto t_air = f.read_f64("/eval/t_air");
  const auto t_under = f.read_f64("/eval/t_under");
  const auto dist = f.read_f64("/eval/final_distance");
  ASSERT_EQ(success.size(), 4u);
  std::int64_t rows = 0;
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(success[i], 1);
    EXPECT_EQ(seeds[i], 10 + i);
    EXPECT_LT(dist[i], 0.25);
    EXPECT_NEAR(t_air[i] + t_under[i], steps[i] * 0.2, 1e-9);  // every simulated second is in one medium
    rows += steps[i] + 1;
  }
  // One trajectory row per env step plus the reset state.
  EXPECT_EQ(f.rows("/trajectory/time"), rows);
  EXPECT_EQ(f.width("/trajectory/position"), 3);
  EXPECT_EQ(f.width("/trajectory/orientation"), 4);
  EXPECT_EQ(f.width("/trajectory/ranges"), 20);
  const auto pos = f.read_f64_2d("/trajectory/position");
  EXPECT_DOUBLE_EQ(pos(0, 0), 2.0);  // trial 0 starts at the water-air start (2, 3, -1)
  EXPECT_DOUBLE_EQ(pos(0, 2), -1.0);
  const auto medium = f.read_i64("/trajectory/medium");
  EXPECT_EQ(medium.front(), 1);
  EXPECT_EQ(medium[steps[0]], 0);  // trial 0 ends in the air
}

TEST(CliEval, SameSeedIsBitIdenticalAndOtherSeedsDifferWithWind) {
  const auto a = tmp("a.h5"), b = tmp("b.h5"), c = tmp("c.h5");
  ASSERT_EQ(run("eval " + cfg("lee_env1_water_air.yaml") + " --trials 3 --seed 5 --out " + a.string()).rc, 0);
  ASSERT_EQ(run("eval " + cfg("lee_env1_water_air.yaml") + " --trials 3 --seed 5 --out " + b.string()).rc, 0);
  ASSERT_EQ(run("eval " + cfg("lee_env1_water_air.yaml") + " --trials 3 --seed 6 --out " + c.string()).rc, 0);
  io::H5Reader fa(a.string()), fb(b.string()), fc(c.string());
  for (const char* col : {"/trajectory/position", "/trajectory/orientation", "/trajectory/rotor_speed", "/trajectory/ranges"}) {
    EXPECT_EQ(fa.read_f64_2d(col).data, fb.read_f64_2d(col).data) << col;
  }
  EXPECT_EQ(fa.read_f64("/eval/t_air"), fb.read_f64("/eval/t_air"));
  // Seed 6's trial 0 is seed 5's trial 1: identical; its trial 0 differs from seed 5's trial 0.
  const auto pa = fa.read_f64_2d("/trajectory/position"), pc = fc.read_f64_2d("/trajectory/position");
  const auto sa = fa.read_i64("/eval/steps");
  bool differs = false;
  for (std::int64_t r = 1; r <= sa[0]; ++r) differs |= pa(r, 0) != pc(r, 0) || pa(r, 1) != pc(r, 1);
  EXPECT_TRUE(differs) << "wind should change the trajectory between seeds";
}

TEST(CliEval, WindOffMakesSeedsIrrelevant) {
  const auto y = tmp("nowind.yaml");
  {
    std::ofstream f(y);
    f << "scenario: {base: env1, start: [2.0, 3.0, -1.0], target: [0.0, 0.0, 2.5]}\nmethod: lee\nwind: {enabled: false}\n";
  }
  const auto a = tmp("nw_a.h5"), b = tmp("nw_b.h5");
  ASSERT_EQ(run("eval " + y.string() + " --trials 1 --seed 1 --out " + a.string()).rc, 0);
  ASSERT_EQ(run("eval " + y.string() + " --trials 1 --seed 2 --out " + b.string()).rc, 0);
  EXPECT_EQ(io::H5Reader(a.string()).read_f64_2d("/trajectory/position").data,
            io::H5Reader(b.string()).read_f64_2d("/trajectory/position").data);
}

TEST(CliEval, BadInputExitsTwoWithFileKeyAndLine) {
  const auto y = tmp("bad.yaml");
  {
    std::ofstream f(y);
    f << "scenario: env1\nmethod: lee\nwind:\n  sigma: -0.1\n";
  }
  CmdResult r = run("eval " + y.string() + " --trials 1 --out " + tmp("x.h5").string());
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.out.find(y.string() + ":4:10: wind.sigma: must be >= 0"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(tmp("x.h5")));
  r = run("eval " + tmp("missing.yaml").string());
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.out.find("config file not found"), std::string::npos) << r.out;
  r = run("eval " + cfg("lee_env1_air_water.yaml") + " --target 6,0,1");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.out.find("outside the tank"), std::string::npos) << r.out;
  r = run("eval " + cfg("lee_env2_air_water.yaml") + " --target 2,2,1");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.out.find("inside riser"), std::string::npos) << r.out;
  r = run("eval " + cfg("lee_env1_air_water.yaml") + " --target 1,2");
  EXPECT_EQ(r.rc, 2);
  r = run("eval " + cfg("lee_env1_air_water.yaml") + " --checkpoint x.bin");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.out.find("method is lee"), std::string::npos) << r.out;
  r = run("eval " + cfg("lee_env1_air_water.yaml") + " --trails 3");
  EXPECT_EQ(r.rc, 2);
  r = run("frobnicate");
  EXPECT_EQ(r.rc, 2);
}

TEST(CliEval, FailedRunLeavesAnExistingFileUntouched) {
  const auto out = tmp("keep.h5");
  { std::ofstream(out) << "precious"; }
  // An output directory that cannot be made (a file is in the way; a missing one is created):
  // runtime failure (1) before anything is written.
  CmdResult r = run("eval " + cfg("lee_env1_water_air.yaml") + " --trials 1 --out " + (out / "x.h5").string());
  EXPECT_EQ(r.rc, 1) << r.out;
  r = run("eval " + cfg("lee_env1_water_air.yaml") + " --trials 1 --out " + out.string() + " --target 9,9,9");
  EXPECT_EQ(r.rc, 2);
  std::ifstream in(out);
  std::string s;
  in >> s;
  EXPECT_EQ(s, "precious");
}

TEST(CliEval, InterruptLeavesAValidFileWithEveryCompletedTrial) {
  const auto out = tmp("interrupted.h5");
  EXPECT_EQ(huauv::test::run_huauv_and_signal(
                {"eval", cfg("lee_env1_water_air.yaml"), "--trials", "10000000", "--out", out.string()}, SIGINT, 1500),
            130);
  ASSERT_TRUE(fs::exists(out));
  io::H5Reader f(out.string());
  EXPECT_EQ(f.get_attr_int("/", "complete"), 0);
  const std::int64_t done = f.get_attr_int("/", "trials_completed");
  EXPECT_GT(done, 0);
  EXPECT_EQ(f.rows("/eval/success"), done);
  const auto trial = f.read_i64("/trajectory/trial");
  EXPECT_EQ(trial.back(), done - 1);  // no rows of an unfinished trial
}

TEST(CliConfig, ShowPrintsEveryResolvedKey) {
  const CmdResult r = run("config show " + cfg("lee_env2_water_air.yaml"));
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("force_constant: 8.54858e-06"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("start: [3.6, -2.4, -1.0]"), std::string::npos) << r.out;
  EXPECT_EQ(dump_config(parse_config(r.out, "show")), r.out);
  const CmdResult v = run("--version");
  EXPECT_EQ(v.rc, 0);
  EXPECT_NE(v.out.find("commit"), std::string::npos);
}

// The commit in --version (and so in every output's provenance) is the one that was built:
// it is refreshed at build time, not frozen when cmake configured the tree.
TEST(CliConfig, VersionNamesTheBuiltCommit) {
  const CmdResult head =
      huauv::test::run_shell("git -C " + std::string(HUAUV_SOURCE_DIR) + " rev-parse --short=12 HEAD 2>/dev/null");
  if (head.rc != 0 || head.out.size() < 12) GTEST_SKIP() << "source tree is not a git checkout";
  const CmdResult v = run("--version");
  ASSERT_EQ(v.rc, 0);
  EXPECT_NE(v.out.find("(commit " + head.out.substr(0, 12)), std::string::npos) << v.out << " vs HEAD " << head.out;
}
