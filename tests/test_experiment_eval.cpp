// run_eval as a library call: the `policy` attribute comes from the caller's EvalOptions, and a
// kind that contradicts the policy it is given is refused before any file is written.
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <set>
#include <stdexcept>

#include "cli_test_util.hpp"
#include "config/config.hpp"
#include "experiment/eval/eval.hpp"
#include "io/h5_output.hpp"

namespace fs = std::filesystem;
using namespace huauv;

namespace {
fs::path tmp(const std::string& name) { return huauv::test::tmp_path("huauv_lib_eval_", name); }

ExperimentConfig env1() { return parse_config(kDefaultConfigYaml, "<default>"); }

// Full speed ahead and down: a fixed network-free "policy" in [-1, 1]^3.
const Policy kConstant = [](const Observation&) { return Eigen::Vector3d(1.0, 0.0, -1.0); };

std::string policy_attr(const fs::path& h5) {
  return io::H5Reader(h5.string()).get_attr_string("/", "policy");
}

// The default env-1 experiment, never stopped, with short evaluations and no trajectories.
class RunEval : public ::testing::Test {
 protected:
  EvalOptions options(int trials) const {
    EvalOptions opt;
    opt.trials = trials;
    opt.record_trajectories = false;
    return opt;
  }
  const ExperimentConfig cfg = env1();
  std::atomic<bool> stop{false};
};
}  // namespace

TEST_F(RunEval, PolicyAttributeIsTheCallersKind) {
  EvalOptions opt = options(2);

  opt.out = tmp("lee.h5").string();
  run_eval(cfg, "", opt, Policy{}, stop);
  EXPECT_EQ(policy_attr(opt.out), "lee");

  opt.out = tmp("det.h5").string();
  run_eval(cfg, "", opt, kConstant, stop);
  EXPECT_EQ(policy_attr(opt.out), "deterministic");

  // An explore policy: begin_trial sees one seed per trial, each derived from S + i.
  std::vector<std::uint64_t> seen;
  opt.seed = 40;
  opt.trials = 3;
  opt.policy_kind = PolicyKind::explore;
  opt.begin_trial = [&](std::uint64_t s) { seen.push_back(s); };
  opt.out = tmp("explore.h5").string();
  run_eval(cfg, "", opt, kConstant, stop);
  EXPECT_EQ(policy_attr(opt.out), "explore");
  ASSERT_EQ(seen.size(), 3u);
  EXPECT_EQ(std::set<std::uint64_t>(seen.begin(), seen.end()).size(), 3u);
  // Trial 1 of seed 40 draws the stream that trial 0 of seed 41 draws.
  std::vector<std::uint64_t> seen41;
  opt.seed = 41;
  opt.trials = 1;
  opt.begin_trial = [&](std::uint64_t s) { seen41.push_back(s); };
  opt.out.clear();
  run_eval(cfg, "", opt, kConstant, stop);
  ASSERT_EQ(seen41.size(), 1u);
  EXPECT_EQ(seen41[0], seen[1]);
}

TEST_F(RunEval, RefusesAKindThatContradictsThePolicy) {
  EvalOptions opt = options(1);
  opt.out = tmp("refused.h5").string();
  fs::remove(opt.out);

  opt.policy_kind = PolicyKind::explore;  // no begin_trial: the noise would not be seeded per trial
  EXPECT_THROW(run_eval(cfg, "", opt, kConstant, stop), std::invalid_argument);
  opt.policy_kind = PolicyKind::continued_training;  // begin_trial but no on_transition: nothing would learn
  opt.begin_trial = [](std::uint64_t) {};
  EXPECT_THROW(run_eval(cfg, "", opt, kConstant, stop), std::invalid_argument);
  EXPECT_FALSE(fs::exists(opt.out));
  EXPECT_FALSE(fs::exists(opt.out + ".partial"));
}
