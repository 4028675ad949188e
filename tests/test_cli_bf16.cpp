// agent.precision from the command line (docs/speed.md, "BF16 updates"): dumped with the
// config, a bad value or the compute.precision spelling refused with exit 2 and the key named,
// and bf16 refused before anything is written where the CPU lacks AVX512_BF16 (simulated with
// HUAUV_GEMM_NO_BF16=1, so the refusal is tested on every machine).
#include <gtest/gtest.h>

#include <filesystem>

#include "cli_test_util.hpp"

namespace fs = std::filesystem;

namespace {
using huauv::test::CmdResult;
using huauv::test::run_huauv;
using huauv::test::run_shell;

TEST(CliPrecision, DumpedAndBadValuesRefused) {
  const CmdResult d = run_huauv("config show quick");
  EXPECT_EQ(d.rc, 0) << d.out;
  EXPECT_NE(d.out.find("  precision: fp32\n"), std::string::npos) << d.out;
  const CmdResult b = run_huauv("config show quick --set agent.precision=bf16");
  EXPECT_EQ(b.rc, 0) << b.out;
  EXPECT_NE(b.out.find("  precision: bf16\n"), std::string::npos) << b.out;
  const CmdResult bad = run_huauv("config show quick --set agent.precision=fp16");
  EXPECT_EQ(bad.rc, 2) << bad.out;
  EXPECT_NE(bad.out.find("agent.precision: must be one of fp32, bf16"), std::string::npos) << bad.out;
  const CmdResult moved = run_huauv("config show quick --set compute.precision=bf16");
  EXPECT_EQ(moved.rc, 2) << moved.out;
  EXPECT_NE(moved.out.find("compute.precision: precision changes the results"), std::string::npos) << moved.out;
  EXPECT_NE(moved.out.find("set agent.precision"), std::string::npos) << moved.out;
}

TEST(CliPrecision, Bf16WithoutTheCpuFeatureExitsTwoAndWritesNothing) {
  const fs::path out = huauv::test::tmp_path("huauv_clibf16_", "run");
  fs::remove_all(out);
  const CmdResult r = run_shell("HUAUV_GEMM_NO_BF16=1 " + std::string(HUAUV_BINARY) +
                                " train quick --episodes 1 --set agent.precision=bf16 --out " + out.string() + " 2>&1");
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("huauv: config error: agent.precision: bf16 needs a CPU with AVX512_BF16"), std::string::npos)
      << r.out;
  EXPECT_FALSE(fs::exists(out / "checkpoint.bin"));
  EXPECT_FALSE(fs::exists(out / "train.h5"));
  const CmdResult bench = run_shell("HUAUV_GEMM_NO_BF16=1 " + std::string(HUAUV_BINARY) +
                                    " bench quick --precision bf16 --seconds 0.01 2>&1");
  EXPECT_EQ(bench.rc, 2) << bench.out;
  EXPECT_NE(bench.out.find("agent.precision: bf16 needs a CPU with AVX512_BF16"), std::string::npos) << bench.out;
}

}  // namespace
