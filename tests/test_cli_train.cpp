// `huauv train` / `huauv eval --checkpoint` through the real binary: signals, resume, errors.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <thread>

#include "cli_test_util.hpp"
#include "io/h5_output.hpp"

namespace fs = std::filesystem;

namespace {
const std::string kBin = HUAUV_BINARY;
using huauv::test::CmdResult;
CmdResult run(const std::string& args) { return huauv::test::run_huauv(args); }
fs::path tmp(const std::string& name) { return huauv::test::tmp_path("huauv_clitrain_", name); }
std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
}  // namespace

TEST(CliTrain, SigtermCheckpointsAndResumeFinishes) {
  const fs::path out = tmp("run");
  fs::remove_all(out);
  EXPECT_EQ(huauv::test::run_huauv_and_signal({"train", "quick", "--episodes", "100000", "--out", out.string()}, SIGTERM, 2500),
            130);
  ASSERT_TRUE(fs::exists(out / "checkpoint.bin"));
  ASSERT_TRUE(fs::exists(out / "config.yaml"));
  std::int64_t done = 0;
  {
    huauv::io::H5Reader f((out / "train.h5").string());
    EXPECT_EQ(f.get_attr_int("/", "complete"), 0);
    done = f.get_attr_int("/", "episodes_completed");
    EXPECT_GT(done, 0);
    EXPECT_EQ(f.rows("/episodes/return"), done);
    EXPECT_NE(f.get_attr_string("/", "git_commit"), "");
  }
  // Without --resume the directory is refused; with it the run completes.
  CmdResult r = run("train quick --episodes " + std::to_string(done + 2) + " --out " + out.string());
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_NE(r.out.find("--resume"), std::string::npos) << r.out;
  r = run("train quick --episodes " + std::to_string(done + 2) + " --out " + out.string() + " --resume");
  ASSERT_EQ(r.rc, 0) << r.out;
  huauv::io::H5Reader f((out / "train.h5").string());
  EXPECT_EQ(f.get_attr_int("/", "complete"), 1);
  EXPECT_EQ(f.rows("/episodes/return"), done + 2);
  const auto ep = f.read_i64("/episodes/episode");
  for (std::size_t i = 0; i < ep.size(); ++i) EXPECT_EQ(ep[i], static_cast<std::int64_t>(i));
  // The resume is recorded in the config copy, under the line of the binary that started it.
  const std::string cfg_copy = slurp(out / "config.yaml");
  EXPECT_EQ(cfg_copy.rfind("# huauv ", 0), 0u) << cfg_copy;
  EXPECT_NE(cfg_copy.find("# resumed at episode " + std::to_string(done) + " by huauv "), std::string::npos) << cfg_copy;
}

// Resuming a finished run (a rerun of a batch script) changes no byte of it.
TEST(CliTrain, ResumeOfAFinishedRunWritesNothing) {
  const fs::path out = tmp("finished");
  fs::remove_all(out);
  const std::string args = "train quick --episodes 2 --out " + out.string();
  ASSERT_EQ(run(args).rc, 0);
  std::map<std::string, std::string> before;
  for (const auto& e : fs::directory_iterator(out)) before[e.path().filename()] = slurp(e.path());
  ASSERT_TRUE(before.count("checkpoint.bin") && before.count("train.h5") && before.count("config.yaml"));
  const CmdResult r = run(args + " --resume");
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("finished at episode 2/2"), std::string::npos) << r.out;
  std::map<std::string, std::string> after;
  for (const auto& e : fs::directory_iterator(out)) after[e.path().filename()] = slurp(e.path());
  EXPECT_TRUE(before == after) << "a finished run was modified by --resume";
}

TEST(CliTrain, EvalWithCheckpointAndShapeErrors) {
  const fs::path out = tmp("run2");
  fs::remove_all(out);
  CmdResult r = run("train quick --episodes 2 --out " + out.string());
  ASSERT_EQ(r.rc, 0) << r.out;
  const std::string ck = (out / "checkpoint.bin").string();
  r = run("eval quick --checkpoint " + ck + " --trials 2 --out " + tmp("q.h5").string());
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("success"), std::string::npos);
  huauv::io::H5Reader f(tmp("q.h5").string());
  EXPECT_EQ(f.get_attr_string("/", "method"), "ddpg");
  EXPECT_EQ(f.rows("/eval/success"), 2);
  // The same checkpoint under a config with other widths: a clear error, exit 2.
  const fs::path wide = tmp("wide.yaml");
  { std::ofstream(wide) << "scenario: env1\nmethod: ddpg\nagent: {actor_hidden: [128, 64], critic_hidden: [64, 64]}\n"; }
  r = run("eval " + wide.string() + " --checkpoint " + ck + " --trials 1 --out " + tmp("w.h5").string());
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("checkpoint"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(tmp("w.h5")));
  // A SAC config against a DDPG checkpoint, a missing file, and no checkpoint at all.
  r = run("eval configs_do_not_matter --checkpoint " + ck);
  EXPECT_EQ(r.rc, 2);
  const fs::path sac = tmp("sac.yaml");
  { std::ofstream(sac) << "scenario: env1\nmethod: sac\nagent: {actor_hidden: [64, 64], critic_hidden: [64, 64]}\n"; }
  r = run("eval " + sac.string() + " --checkpoint " + ck + " --trials 1");
  EXPECT_EQ(r.rc, 2) << r.out;
  r = run("eval quick --checkpoint " + (out / "nope.bin").string() + " --trials 1");
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_NE(r.out.find("not found"), std::string::npos) << r.out;
  r = run("eval quick --trials 1");
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("needs --checkpoint"), std::string::npos) << r.out;
  r = run("train default --episodes 1 --out " + tmp("lee").string());
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("nothing to train"), std::string::npos) << r.out;
}

TEST(CliBench, JsonHasTheDocumentedKeys) {
  const CmdResult r = run("bench quick --json --seconds 0.05");
  ASSERT_EQ(r.rc, 0) << r.out;
  for (const char* k : {"\"ddpg\": {\"update_ms\"", "\"sac\": {\"update_ms\"", "\"td3\": {\"update_ms\"", "\"gflops\"",
                        "\"gemm_gflops\"", "\"actor_infer_us\"", "\"env_steps_per_s\"", "\"roofline_ratio\"", "\"roofline_ratio_cpu\""})
    EXPECT_NE(r.out.find(k), std::string::npos) << k << "\n" << r.out;
  const CmdResult t = run("bench quick --seconds 0.05");
  ASSERT_EQ(t.rc, 0);
  EXPECT_NE(t.out.find("ms/update"), std::string::npos) << t.out;
}

namespace {
struct EvalRows {
  std::vector<double> t_air, t_under, final_distance;
  std::vector<std::int64_t> steps;
  bool operator==(const EvalRows&) const = default;
};
EvalRows eval_rows(const fs::path& h5) {
  huauv::io::H5Reader f(h5.string());
  return {f.read_f64("/eval/t_air"), f.read_f64("/eval/t_under"), f.read_f64("/eval/final_distance"),
          f.read_i64("/eval/steps")};
}
EvalRows row(const EvalRows& r, std::size_t i) {
  return {{r.t_air.at(i)}, {r.t_under.at(i)}, {r.final_distance.at(i)}, {r.steps.at(i)}};
}
// A small SAC agent that updates from its first episode (warmup 64) and has wind, so that trials differ.
const char* const kSmallSac =
    "scenario: env1\nmethod: sac\n"
    "agent: {actor_hidden: [32, 32], critic_hidden: [32, 32], batch_size: 32, buffer_size: 5000, warmup: 64}\n"
    "task: {train_arrival_radius: 0.5, progress_reward: 10.0}\n"
    "train: {eval_every: 0, keep_checkpoints_every: 2}\n";
}  // namespace

TEST(CliTrain, KeptCheckpointsEvaluateLikeTheRunsOwnAndIgnoreResumeIdentity) {
  const fs::path out = tmp("kept");
  fs::remove_all(out);
  const fs::path cfg2 = tmp("kept2.yaml"), cfg1 = tmp("kept1.yaml");
  { std::ofstream(cfg2) << kSmallSac; }
  {
    std::string t = kSmallSac;
    t.replace(t.find("keep_checkpoints_every: 2"), 25, "keep_checkpoints_every: 1");
    std::ofstream(cfg1) << t;
  }
  ASSERT_EQ(run("train " + cfg2.string() + " --episodes 2 --out " + out.string()).rc, 0);
  EXPECT_TRUE(fs::exists(out / "checkpoints" / "ep00002.bin"));
  EXPECT_FALSE(fs::exists(out / "checkpoints" / "ep00001.bin"));
  // keep_checkpoints_every is an output option: a resume that changes it is accepted.
  const CmdResult r = run("train " + cfg1.string() + " --episodes 4 --out " + out.string() + " --resume");
  ASSERT_EQ(r.rc, 0) << r.out;
  for (const char* n : {"ep00002.bin", "ep00003.bin", "ep00004.bin"}) EXPECT_TRUE(fs::exists(out / "checkpoints" / n)) << n;
  // --keep-checkpoints-every overrides the YAML's 2 (5 is not a multiple of 2), also on resume.
  const CmdResult r5 = run("train " + cfg2.string() + " --episodes 5 --out " + out.string() +
                           " --resume --keep-checkpoints-every 5");
  ASSERT_EQ(r5.rc, 0) << r5.out;
  EXPECT_TRUE(fs::exists(out / "checkpoints" / "ep00005.bin"));
  const CmdResult bad = run("train " + cfg2.string() + " --episodes 6 --out " + out.string() +
                            " --resume --keep-checkpoints-every -1");
  EXPECT_EQ(bad.rc, 2) << bad.out;
  EXPECT_NE(bad.out.find("--keep-checkpoints-every"), std::string::npos) << bad.out;
  // The copy kept at the last episode is the same policy as checkpoint.bin; the one kept two
  // episodes (and hundreds of updates) earlier is another.
  auto ev = [&](const std::string& ck, const std::string& name) {
    const fs::path h5 = tmp(name);
    const CmdResult e = run("eval " + cfg2.string() + " --checkpoint " + ck + " --trials 3 --seed 5 --out " + h5.string());
    EXPECT_EQ(e.rc, 0) << e.out;
    return eval_rows(h5);
  };
  const EvalRows last = ev((out / "checkpoint.bin").string(), "k_last.h5");
  EXPECT_TRUE(ev((out / "checkpoints" / "ep00005.bin").string(), "k5.h5") == last);
  EXPECT_FALSE(ev((out / "checkpoints" / "ep00002.bin").string(), "k2.h5") == last);
}

TEST(CliEval, ExploreIsReproduciblePerTrialAndOffByDefault) {
  const fs::path out = tmp("explore_run");
  fs::remove_all(out);
  const fs::path det = tmp("sac_det.yaml"), exp = tmp("sac_exp.yaml");
  { std::ofstream(det) << kSmallSac; }
  { std::ofstream(exp) << kSmallSac << "eval: {explore: true}\n"; }
  ASSERT_EQ(run("train " + det.string() + " --episodes 2 --out " + out.string()).rc, 0);
  const std::string ck = (out / "checkpoint.bin").string();
  auto ev = [&](const fs::path& c, const std::string& args, const std::string& name) {
    const fs::path h5 = tmp(name);
    const CmdResult e = run("eval " + c.string() + " --checkpoint " + ck + " " + args + " --out " + h5.string());
    EXPECT_EQ(e.rc, 0) << e.out;
    return h5;
  };
  const fs::path d = ev(det, "--trials 3 --seed 100", "e_det.h5");
  const fs::path a = ev(exp, "--trials 3 --seed 100", "e_a.h5");
  const fs::path b = ev(exp, "--trials 3 --seed 100", "e_b.h5");
  const fs::path c = ev(exp, "--trials 1 --seed 102", "e_c.h5");
  EXPECT_EQ(huauv::io::H5Reader(d.string()).get_attr_string("/", "policy"), "deterministic");
  EXPECT_EQ(huauv::io::H5Reader(a.string()).get_attr_string("/", "policy"), "explore");
  // Bit-identical for one seed; trial i depends on its own seed S + i only, not on the trials
  // before it; and sampling the policy changes the trials.
  EXPECT_TRUE(eval_rows(a) == eval_rows(b));
  EXPECT_TRUE(row(eval_rows(a), 2) == eval_rows(c));
  EXPECT_FALSE(eval_rows(a) == eval_rows(d));
  // `huauv report` marks the sampled file as outside the docs/model.md §5 protocol, and only that one.
  const fs::path rep = tmp("explore_report");
  fs::remove_all(rep);
  fs::create_directories(rep / "eval");
  fs::copy_file(a, rep / "eval" / "env1_air_water_sac_s0.h5");
  fs::copy_file(d, rep / "eval" / "env1_air_water_sac_s1.h5");
  const CmdResult r = run("report " + rep.string());
  ASSERT_EQ(r.rc, 0) << r.out;
  const std::string md = slurp(rep / "table2.md"), seeds = slurp(rep / "table2_seeds.csv");
  EXPECT_NE(md.find("Not the docs/model.md §5 protocol:** 1 evaluation file(s)"), std::string::npos) << md;
  EXPECT_NE(md.find("`env1_air_water_sac_s0.h5` (explore)."), std::string::npos) << md;
  EXPECT_EQ(md.find("env1_air_water_sac_s1.h5` ("), std::string::npos) << md;
  EXPECT_NE(seeds.find("env1_air_water_sac_s0.h5,3,"), std::string::npos) << seeds;
  EXPECT_NE(seeds.find(",explore\n"), std::string::npos) << seeds;
  EXPECT_NE(seeds.find(",deterministic\n"), std::string::npos) << seeds;
}

TEST(CliEval, ContinueTrainingUpdatesInNineOfTenTrialsAndIsReproducible) {
  const fs::path out = tmp("continued_run");
  fs::remove_all(out);
  const fs::path det = tmp("sac_ct_det.yaml"), ct = tmp("sac_ct.yaml");
  { std::ofstream(det) << kSmallSac; }
  { std::ofstream(ct) << kSmallSac << "eval: {continue_training: true}\n"; }
  ASSERT_EQ(run("train " + det.string() + " --episodes 2 --out " + out.string()).rc, 0);
  const std::string ck = (out / "checkpoint.bin").string();
  auto ev = [&](const fs::path& c, const std::string& name) {
    const fs::path h5 = tmp(name);
    const CmdResult e = run("eval " + c.string() + " --checkpoint " + ck + " --trials 12 --seed 100 --out " + h5.string());
    EXPECT_EQ(e.rc, 0) << e.out;
    return h5;
  };
  const fs::path d = ev(det, "ct_det.h5"), a = ev(ct, "ct_a.h5"), b = ev(ct, "ct_b.h5");
  const huauv::io::H5Reader fa(a.string());
  EXPECT_EQ(fa.get_attr_string("/", "policy"), "continued_training");
  EXPECT_TRUE(eval_rows(a) == eval_rows(b));
  EXPECT_TRUE(row(eval_rows(a), 0) == row(eval_rows(d), 0));  // trial 0: the trained networks, deterministic
  const auto upd = fa.read_i64("/eval/updates"), steps = fa.read_i64("/eval/steps");
  EXPECT_EQ(upd[0], 0);
  EXPECT_EQ(upd[10], upd[9]);  // deterministic again, past the warmup of 64
  EXPECT_EQ(upd[11] - upd[10], steps[11]);
  EXPECT_TRUE(huauv::io::H5Reader(d.string()).read_i64("/eval/updates") == std::vector<std::int64_t>(12, 0));
  // The report marks it as outside the docs/model.md §5 protocol.
  const fs::path rep = tmp("continued_report");
  fs::remove_all(rep);
  fs::create_directories(rep / "eval");
  fs::copy_file(a, rep / "eval" / "env1_air_water_sac_s0.h5");
  ASSERT_EQ(run("report " + rep.string()).rc, 0);
  EXPECT_NE(slurp(rep / "table2.md").find("`env1_air_water_sac_s0.h5` (continued_training)."), std::string::npos);
  // A whole run directory of them is counted per kind instead of listed.
  for (int k = 1; k <= 4; ++k) fs::copy_file(a, rep / "eval" / ("env1_air_water_sac_s" + std::to_string(k) + ".h5"));
  ASSERT_EQ(run("report " + rep.string()).rc, 0);
  const std::string md = slurp(rep / "table2.md");
  EXPECT_NE(md.find("trained networks: 5 continued_training (the `policy` column"), std::string::npos) << md;
  EXPECT_EQ(md.find("`env1_air_water_sac_s0.h5` (continued_training)"), std::string::npos) << md;
}

TEST(CliEval, DdpgExploreAtZeroSigmaIsTheDeterministicActorAndLeeRefusesExplore) {
  const fs::path out = tmp("explore_ddpg");
  fs::remove_all(out);
  ASSERT_EQ(run("train quick --episodes 2 --out " + out.string()).rc, 0);
  const std::string ck = (out / "checkpoint.bin").string();
  const fs::path base = tmp("ddpg.yaml"), zero = tmp("ddpg0.yaml"), noisy = tmp("ddpg1.yaml");
  const std::string body =
      "scenario: env1\nmethod: ddpg\n"
      "agent: {actor_hidden: [64, 64], critic_hidden: [64, 64], batch_size: 64, buffer_size: 20000, warmup: 256}\n";
  { std::ofstream(base) << body; }
  { std::ofstream(zero) << body << "eval: {explore: true, noise_sigma: 0}\n"; }
  { std::ofstream(noisy) << body << "eval: {explore: true, noise_sigma: 0.3}\n"; }
  auto ev = [&](const fs::path& c, const std::string& name) {
    const fs::path h5 = tmp(name);
    const CmdResult e = run("eval " + c.string() + " --checkpoint " + ck + " --trials 3 --out " + h5.string());
    EXPECT_EQ(e.rc, 0) << e.out;
    return eval_rows(h5);
  };
  const EvalRows d = ev(base, "d_det.h5");
  EXPECT_TRUE(ev(zero, "d_zero.h5") == d);
  EXPECT_FALSE(ev(noisy, "d_noisy.h5") == d);
  const fs::path lee = tmp("lee_explore.yaml");
  { std::ofstream(lee) << "scenario: env1\nmethod: lee\neval:\n  explore: true\n"; }
  const CmdResult r = run("eval " + lee.string() + " --trials 1 --out " + tmp("lee_x.h5").string());
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find(lee.string() + ":4:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("eval.explore"), std::string::npos) << r.out;
}
