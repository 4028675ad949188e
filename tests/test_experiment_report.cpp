// `huauv report` on eval files: rows split by the config keys their files differ in (and not by
// the per-replicate ones), the training seed of a file, and the refusal of one seed twice.
// The statistics against values worked by hand and against scipy: tests/report_check.py.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include "cli_test_util.hpp"
#include "config/config.hpp"
#include "experiment/report/report.hpp"

namespace fs = std::filesystem;
using huauv::test::CmdResult;
using huauv::test::run_huauv;

namespace {

fs::path tmp(const std::string& name) { return huauv::test::tmp_path("huauv_report_", name); }

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string dumped(const std::string& yaml) { return huauv::dump_config(huauv::parse_config(yaml, "t.yaml")); }

const std::string kLee = std::string(HUAUV_SOURCE_DIR) + "/configs/experiments/table2/lee_env1_air_water.yaml";

// A fresh run directory with an empty eval/.
fs::path run_dir(const std::string& name) {
  const fs::path d = tmp(name);
  fs::remove_all(d);
  fs::create_directories(d / "eval");
  return d;
}

void eval_lee(const fs::path& out, const std::string& args) {
  const CmdResult r = run_huauv("eval " + kLee + " --no-trajectories " + args + " --out " + out.string());
  ASSERT_EQ(r.rc, 0) << r.out;
}

}  // namespace

TEST(ReportVariants, OneDifferingKeyLabelsTheRowsByItsLastComponent) {
  const std::string base = "scenario: env2\nmethod: sac\n";
  const auto l = huauv::variant_labels({dumped(base + "agent: {critic_loss: mse}\n"),
                                        dumped(base + "agent: {critic_loss: huber}\n"), dumped(base)});
  // The SAC default is mse (docs/model.md §6), so the third file is the first's variant.
  EXPECT_EQ(l, (std::vector<std::string>{"critic_loss=mse", "critic_loss=huber", "critic_loss=mse"}));
}

TEST(ReportVariants, PerReplicateKeysAndTheComputeSectionMakeNoVariant) {
  const std::string base = "scenario: env1\nmethod: ddpg\n";
  const std::string a = dumped(base + "seed: 1000\neval: {trials: 100}\n");
  const std::string b = dumped("method: ddpg\nseed: 7\neval: {trials: 3}\ntrain: {keep_checkpoints_every: 100}\n"
                               "scenario: {base: env1, test: water_air}\n");
  // A `compute: {threads: N}` section does not change results; a binary that does not know it
  // compares the stored text as it is.
  const std::string c = a + "compute:\n  threads: 2\n";
  EXPECT_EQ(huauv::variant_labels({a, b, c}), (std::vector<std::string>{"", "", ""}));
}

// A key the method never reads makes no variant: DDPG files evaluated by binaries with different
// lee.reference_speed defaults are one row; for the Lee baseline, so are different `agent`
// sections. A key the method does read still splits the row, the Lee gains for DDPG too (its
// velocity commands go through the Lee controller).
TEST(ReportVariants, SectionsTheMethodDoesNotReadMakeNoVariant) {
  const std::string ddpg = "scenario: env1\nmethod: ddpg\n";
  EXPECT_EQ(huauv::variant_labels({dumped(ddpg + "lee: {reference_speed: 0}\n"),
                                   dumped(ddpg + "lee: {reference_speed: 0.25}\n")}),
            (std::vector<std::string>{"", ""}));
  EXPECT_EQ(huauv::variant_labels({dumped(ddpg + "lee: {position_gain: [4, 4, 4]}\n"),
                                   dumped(ddpg + "lee: {position_gain: [5, 5, 5]}\n")}),
            (std::vector<std::string>{"position_gain=[4.0, 4.0, 4.0]", "position_gain=[5.0, 5.0, 5.0]"}));
  const std::string lee = "scenario: env1\nmethod: lee\n";
  EXPECT_EQ(huauv::variant_labels({dumped(lee + "agent: {batch_size: 64}\n"), dumped(lee + "agent: {batch_size: 32}\n")}),
            (std::vector<std::string>{"", ""}));
  EXPECT_EQ(huauv::variant_labels({dumped(lee + "lee: {reference_speed: 0}\n"),
                                   dumped(lee + "lee: {reference_speed: 0.25}\n")}),
            (std::vector<std::string>{"reference_speed=0.0", "reference_speed=0.25"}));
}

TEST(ReportVariants, KeysWithTheSameLastComponentAreNamedInFull) {
  const std::string base = "scenario: env1\nmethod: ddpg\n";
  const auto l = huauv::variant_labels({dumped(base + "agent: {noise_sigma: 0.3, tau: 0.01}\neval: {noise_sigma: 0.1}\n"),
                                        dumped(base + "agent: {noise_sigma: 0.2, tau: 0.01}\neval: {noise_sigma: 0.05}\n")});
  EXPECT_EQ(l, (std::vector<std::string>{"agent.noise_sigma=0.3 eval.noise_sigma=0.1",
                                         "agent.noise_sigma=0.2 eval.noise_sigma=0.05"}));
  // A list value is one value, in flow style.
  const auto h = huauv::variant_labels({dumped(base + "agent: {actor_hidden: [64, 64]}\n"),
                                        dumped(base + "agent: {actor_hidden: [32]}\n")});
  EXPECT_EQ(h, (std::vector<std::string>{"actor_hidden=[64, 64]", "actor_hidden=[32]"}));
}

// Eval files of two configs that differ in one key give two rows labelled by it; files that
// differ only in the trial count and the evaluation seed are replicates of one row.
TEST(ReportVariants, EvalFilesSplitIntoRowsByTheirConfig) {
  const fs::path d = run_dir("variants");
  eval_lee(d / "eval" / "a.h5", "--trials 2");
  eval_lee(d / "eval" / "c.h5", "--trials 3 --seed 7");
  {
    const CmdResult r = run_huauv("report " + d.string());
    ASSERT_EQ(r.rc, 0) << r.out;
    const std::string csv = slurp(d / "table2.csv");
    // The Table II row, as before: no variant, two replicates (seeds column), 5 trials.
    EXPECT_NE(csv.find("\n1,Air-Water,LEE,14.32"), std::string::npos) << csv;
    EXPECT_NE(slurp(d / "table2_seeds.csv").find("1,Air-Water,LEE,c.h5,3,"), std::string::npos);
    EXPECT_NE(csv.find(",2,5,3.73,0.42,39.21,2.94,100,"), std::string::npos) << csv;
  }
  eval_lee(d / "eval" / "b.h5", "--trials 2 --set lee.reference_speed=0.5");
  const CmdResult r = run_huauv("report " + d.string());
  ASSERT_EQ(r.rc, 0) << r.out;
  const std::string seeds = slurp(d / "table2_seeds.csv"), csv = slurp(d / "table2.csv");
  EXPECT_NE(seeds.find("1,Air-Water,LEE reference_speed=0.25,a.h5,2,"), std::string::npos) << seeds;
  EXPECT_NE(seeds.find("1,Air-Water,LEE reference_speed=0.25,c.h5,3,"), std::string::npos) << seeds;
  EXPECT_NE(seeds.find("1,Air-Water,LEE reference_speed=0.5,b.h5,2,"), std::string::npos) << seeds;
  // Both rows are held against the paper's LEE row; the variant column names the key.
  EXPECT_NE(csv.find(",2,5,3.73,0.42,39.21,2.94,100,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",1,2,3.73,0.42,39.21,2.94,100,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",reference_speed=0.5,"), std::string::npos) << csv;
  const std::string md = slurp(d / "table2.md");
  EXPECT_NE(md.find("| 1 | Air-Water | LEE reference_speed=0.5 | 1 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 1 | Air-Water | LEE reference_speed=0.25 | LEE reference_speed=0.5 | 2 / 1 |"), std::string::npos)
      << md;
}

// Two files of one row with the same training seed (`_s<N>`) are refused, naming both.
TEST(ReportSeeds, OneSeedTwiceInARowIsRefused) {
  const fs::path d = run_dir("dup");
  eval_lee(d / "eval" / "x_s0.h5", "--trials 1");
  fs::copy_file(d / "eval" / "x_s0.h5", d / "eval" / "y_s0.h5");
  const CmdResult r = run_huauv("report " + d.string());
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("seed 0: given twice"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("x_s0.h5"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("y_s0.h5"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(d / "table2.md"));
}

// An eval file's config holds the evaluation seed only: without `_s<N>` in its name, the
// training seed is the `seed` attribute of the train.h5 beside the checkpoint it names.
TEST(ReportSeeds, TrainingSeedFromTheCheckpointsRun) {
  const fs::path d = run_dir("ckseed"), run = d / "train" / "ddpg_run";
  ASSERT_EQ(run_huauv("train quick --episodes 2 --seed 5 --out " + run.string()).rc, 0);
  const CmdResult e = run_huauv("eval quick --test air_water --no-trajectories --trials 1 --checkpoint " +
                                (run / "checkpoint.bin").string() + " --out " + (d / "eval" / "ddpg.h5").string());
  ASSERT_EQ(e.rc, 0) << e.out;
  ASSERT_EQ(run_huauv("report " + d.string()).rc, 0);
  const std::string per = slurp(d / "table2_per_seed.csv");
  EXPECT_NE(per.find("env 1 Air-Water,DDPG,5,"), std::string::npos) << per;
  // With `_s<N>` in the file name, the name's seed (the label the pipelines give) wins.
  fs::rename(d / "eval" / "ddpg.h5", d / "eval" / "ddpg_s2.h5");
  ASSERT_EQ(run_huauv("report " + d.string()).rc, 0);
  EXPECT_NE(slurp(d / "table2_per_seed.csv").find("env 1 Air-Water,DDPG,2,"), std::string::npos);
  // Without train.h5 beside the checkpoint, the run directory's `_s<N>` is the last resort.
  const fs::path d2 = run_dir("ckseed_dir"), run2 = d2 / "train" / "ddpg_env1_s7";
  ASSERT_EQ(run_huauv("train quick --episodes 2 --seed 5 --out " + run2.string()).rc, 0);
  ASSERT_EQ(run_huauv("eval quick --test air_water --no-trajectories --trials 1 --checkpoint " +
                      (run2 / "checkpoint.bin").string() + " --out " + (d2 / "eval" / "ddpg.h5").string())
                .rc,
            0);
  ASSERT_EQ(run_huauv("report " + d2.string()).rc, 0);
  EXPECT_NE(slurp(d2 / "table2_per_seed.csv").find("env 1 Air-Water,DDPG,5,"), std::string::npos);
  fs::remove(run2 / "train.h5");
  ASSERT_EQ(run_huauv("report " + d2.string()).rc, 0);
  EXPECT_NE(slurp(d2 / "table2_per_seed.csv").find("env 1 Air-Water,DDPG,7,"), std::string::npos)
      << slurp(d2 / "table2_per_seed.csv");
}
