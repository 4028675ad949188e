// What a newcomer meets in the first hour (issue 29), through the real binary: eval creates the
// folders of --out, a default output never overwrites an earlier result, a scenario file is a
// config, a key given twice is refused, a refused resume names the key, the docs test's episode
// cap (HUAUV_DOCS_EPISODES), and the defaults in --help.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "cli_test_util.hpp"
#include "io/h5_output.hpp"

namespace fs = std::filesystem;
using huauv::test::CmdResult;

namespace {
const std::string kBin = HUAUV_BINARY;
const std::string kSrc = HUAUV_SOURCE_DIR;

// A fresh directory per test; commands run inside it.
fs::path scratch(const std::string& name) {
  const fs::path d = huauv::test::tmp_path("huauv_first_hour_", name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}
CmdResult in(const fs::path& d, const std::string& args, const std::string& env = "") {
  return huauv::test::run_shell("cd '" + d.string() + "' && " + env + " " + kBin + " " + args + " 2>&1");
}
}  // namespace

TEST(FirstHour, EvalCreatesTheFoldersOfOut) {
  const auto d = scratch("mkdir");
  const CmdResult r = in(d, "eval default --trials 2 --no-trajectories --out runs/eval/env1_lee.h5");
  ASSERT_EQ(r.rc, 0) << r.out;
  huauv::io::H5Reader f((d / "runs/eval/env1_lee.h5").string());
  EXPECT_EQ(f.get_attr_int("/", "complete"), 1);
  // The report of README "way 1" reads it.
  const CmdResult rep = in(d, "report runs --out runs");
  EXPECT_EQ(rep.rc, 0) << rep.out;
  EXPECT_TRUE(fs::exists(d / "runs/table2.md"));
  // A folder that cannot be made (a file is in the way) is a runtime failure naming it, and
  // nothing is written.
  std::ofstream(d / "blocker") << "x";
  const CmdResult bad = in(d, "eval default --trials 1 --out blocker/x.h5");
  EXPECT_EQ(bad.rc, 1) << bad.out;
  EXPECT_NE(bad.out.find("cannot create directory blocker for blocker/x.h5"), std::string::npos) << bad.out;
}

TEST(FirstHour, ADefaultOutputNeverOverwritesAnEarlierOne) {
  const auto d = scratch("default_out");
  ASSERT_EQ(in(d, "eval default --trials 1 --seed 0 --no-trajectories").rc, 0);
  const auto first = fs::last_write_time(d / "eval.h5");
  const CmdResult r = in(d, "eval default --trials 1 --seed 5 --no-trajectories");
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("wrote eval-2.h5"), std::string::npos) << r.out;
  EXPECT_EQ(fs::last_write_time(d / "eval.h5"), first);
  EXPECT_EQ(huauv::io::H5Reader((d / "eval.h5").string()).get_attr_int("/", "seed"), 0);
  EXPECT_EQ(huauv::io::H5Reader((d / "eval-2.h5").string()).get_attr_int("/", "seed"), 5);
  ASSERT_EQ(in(d, "eval default --trials 1 --no-trajectories").rc, 0);
  EXPECT_TRUE(fs::exists(d / "eval-3.h5"));
  // An explicit --out overwrites, as documented.
  ASSERT_EQ(in(d, "eval default --trials 1 --seed 7 --no-trajectories --out eval.h5").rc, 0);
  EXPECT_EQ(huauv::io::H5Reader((d / "eval.h5").string()).get_attr_int("/", "seed"), 7);
  // --help says each default.
  const CmdResult h = in(d, "eval --help");
  EXPECT_NE(h.out.find("default: eval.h5"), std::string::npos) << h.out;
  EXPECT_NE(in(d, "train --help").out.find("(default: run)"), std::string::npos);
}

TEST(FirstHour, AScenarioFileIsAConfigAndADuplicateKeyExits2) {
  const auto d = scratch("scenario");
  const CmdResult r = in(d, "eval " + kSrc + "/configs/scenarios/env1.yaml --trials 1 --no-trajectories --out s.h5");
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("success 100.0 % (1/1)"), std::string::npos) << r.out;  // Lee, env 1, air -> water
  std::ofstream(d / "dup.yaml") << "method: lee\nagent:\n  tau: 0.005\n  tau: 0.01\n";
  const CmdResult dup = in(d, "eval dup.yaml --trials 1 --out never.h5");
  EXPECT_EQ(dup.rc, 2) << dup.out;
  EXPECT_NE(dup.out.find("dup.yaml:4:3: agent.tau: duplicate key, already given at dup.yaml:3:3"), std::string::npos)
      << dup.out;
  EXPECT_FALSE(fs::exists(d / "never.h5"));
}

TEST(FirstHour, DocsEpisodesCapsTrainingAndARefusedResumeNamesTheKey) {
  const auto d = scratch("docs_episodes");
  const CmdResult r = in(d, "train quick --episodes 500 --out q", "HUAUV_DOCS_EPISODES=2");
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("HUAUV_DOCS_EPISODES=2: training 2 episodes instead of 500"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("finished at episode 2/2"), std::string::npos) << r.out;
  // Below the cap, nothing changes and nothing is said.
  const CmdResult below = in(d, "train quick --episodes 1 --out q1", "HUAUV_DOCS_EPISODES=2");
  ASSERT_EQ(below.rc, 0) << below.out;
  EXPECT_EQ(below.out.find("HUAUV_DOCS_EPISODES"), std::string::npos) << below.out;
  const CmdResult bad = in(d, "train quick --out q2", "HUAUV_DOCS_EPISODES=abc");
  EXPECT_EQ(bad.rc, 2) << bad.out;
  EXPECT_NE(bad.out.find("HUAUV_DOCS_EPISODES=abc: expected a positive whole number"), std::string::npos) << bad.out;
  // A resume with another seed and learning rate: both keys, both values.
  const CmdResult res = in(d, "train quick --episodes 4 --out q --resume --seed 3 --set agent.actor_lr=0.002");
  EXPECT_EQ(res.rc, 1) << res.out;
  EXPECT_NE(res.out.find("agent.actor_lr: 0.001 in the checkpoint, 0.002 in this run; seed: 0 in the checkpoint, 3 in "
                         "this run"),
            std::string::npos)
      << res.out;
  EXPECT_NE(res.out.find("only train.episodes, train.keep_checkpoints_every and compute.threads may change"),
            std::string::npos)
      << res.out;
  // What may change does not refuse: more episodes, another thread count.
  const CmdResult ok = in(d, "train quick --episodes 3 --out q --resume --threads 2");
  EXPECT_EQ(ok.rc, 0) << ok.out;
}
