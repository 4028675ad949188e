// compute.threads / --threads: short DDPG and SAC trainings on 1, 2 and 3 threads write the same
// datasets and end with the same agent bytes; a run trained on 1 thread resumes on 2 into the
// straight run; the thread count is no part of the stored config; an eval that updates
// (eval.continue_training) is the same on 2 threads; bad values exit 2 naming the key or option.
// compute.fill_cores / --fill-cores: a thread count that changes between episodes changes no
// result, and other_trainings counts the live lock holders beside a run directory.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "cli_test_util.hpp"
#include "config/config.hpp"
#include "experiment/train/train.hpp"
#include "experiment/train/train_run.hpp"
#include "io/h5_output.hpp"
#include "train_test_util.hpp"

namespace fs = std::filesystem;
using namespace huauv;
using huauv::test::agent_bytes;
using huauv::test::expect_same_episodes;
using huauv::test::run_huauv;
using huauv::test::tmp_path;
using huauv::test::train_opts;

namespace {

// Hidden 128 at batch 64: the large products are above the GEMM's one-thread cut-off (1 MFLOP),
// so 2 and 3 threads really split them. Short episodes; updates start after 64 transitions.
std::string yaml(const std::string& method, int threads) {
  return "scenario: env1\nmethod: " + method +
         "\n"
         "agent: {actor_hidden: [128, 128], critic_hidden: [128, 128], batch_size: 64, buffer_size: 2000, warmup: 64}\n"
         "task: {max_steps: 25, train_arrival_radius: 0.5, progress_reward: 10.0}\n"
         "train: {eval_every: 3, checkpoint_every: 2}\n"
         "compute: {threads: " + std::to_string(threads) + "}\n";
}

fs::path dir(const std::string& name) {
  const fs::path d = tmp_path("huauv_threads_", name);
  fs::remove_all(d);
  return d;
}

// Every dataset of two HDF5 files, wall-clock columns aside.
void expect_same_h5(const fs::path& a, const fs::path& b) {
  io::H5Reader fa(a.string()), fb(b.string());
  ASSERT_EQ(fa.tables(), fb.tables());
  int compared = 0;
  for (const auto& t : fa.tables())
    for (const auto& d : fa.datasets(t)) {
      if (d.find("wall_time") != std::string::npos) continue;
      const std::string p = t + "/" + d;
      ASSERT_EQ(fa.width(p), fb.width(p)) << p;
      if (fa.width(p) == 1)
        EXPECT_EQ(fa.read_f64(p), fb.read_f64(p)) << p;
      else
        EXPECT_EQ(fa.read_f64_2d(p).data, fb.read_f64_2d(p).data) << p;
      ++compared;
    }
  EXPECT_GT(compared, 3) << a;
}

class Threads : public ::testing::TestWithParam<std::string> {};

TEST_P(Threads, TrainingsOnOneTwoAndThreeThreadsAreBitIdentical) {
  std::atomic<bool> no_stop{false};
  fs::path out[3];
  for (int t = 1; t <= 3; ++t) {
    const ExperimentConfig c = parse_config(yaml(GetParam(), t), "t.yaml");
    ASSERT_EQ(c.compute.threads, t);
    out[t - 1] = dir(GetParam() + "_t" + std::to_string(t));
    const TrainResult r = run_training(c, train_opts(c, out[t - 1], 6, false), no_stop);
    ASSERT_EQ(r.episodes_done, 6);
  }
  const ExperimentConfig c1 = parse_config(yaml(GetParam(), 1), "t.yaml");
  const auto bytes = agent_bytes(c1, out[0]);
  {
    io::H5Reader f((out[0] / "train.h5").string());
    EXPECT_GT(f.read_i64("/episodes/updates").back(), 20) << "the trainings must update (cumulative count)";
  }
  for (int t = 2; t <= 3; ++t) {
    expect_same_episodes(out[0], out[t - 1]);
    expect_same_h5(out[0] / "train.h5", out[t - 1] / "train.h5");
    EXPECT_EQ(agent_bytes(c1, out[t - 1]), bytes) << t << " threads";
  }
}

// The checkpoint's identity (and the stored config) leave compute out: a run stopped on one
// thread resumes on two, and ends as the straight one-thread run.
TEST_P(Threads, OneThreadRunResumesOnTwoIntoTheStraightRun) {
  const ExperimentConfig c1 = parse_config(yaml(GetParam(), 1), "t.yaml");
  const ExperimentConfig c2 = parse_config(yaml(GetParam(), 2), "t.yaml");
  EXPECT_EQ(dump_config(c1), dump_config(c2));
  EXPECT_EQ(dump_config(c1).find("compute"), std::string::npos);
  huauv::test::expect_stopped_run_resumes_into_straight(c1, c2, dir(GetParam() + "_straight"),
                                                        dir(GetParam() + "_split"), 6, 3);
}

// What compute.fill_cores does mid-run: 3, 2, 1, 2, 3, ... threads, a new count every episode.
TEST_P(Threads, ThreadCountChangedEveryEpisodeIsTheStraightOneThreadRun) {
  const ExperimentConfig c1 = parse_config(yaml(GetParam(), 1), "t.yaml");
  const fs::path straight = dir(GetParam() + "_fill_straight"), varied = dir(GetParam() + "_fill_varied");
  std::atomic<bool> no_stop{false};
  run_training(c1, train_opts(c1, straight, 8, false), no_stop);
  TrainOptions o = train_opts(c1, varied, 8, false);
  int calls = 0;
  o.threads_now = [&] { return 1 + std::abs(calls++ % 4 - 2) % 3; };  // 3, 2, 1, 2, 3, ...
  run_training(c1, o, no_stop);
  EXPECT_EQ(calls, 8);
  expect_same_episodes(straight, varied);
  expect_same_h5(straight / "train.h5", varied / "train.h5");
  EXPECT_EQ(agent_bytes(c1, straight), agent_bytes(c1, varied));
}

INSTANTIATE_TEST_SUITE_P(Methods, Threads, ::testing::Values("ddpg", "sac"));

// Beside `self`: a live holder (this process), a killed one (a reaped child's PID), one on
// another host, a finished run (empty line), a stray file and a garbled line. Only the live
// holder and a RunLock this process takes count; `self`'s own lock does not.
TEST(FillCores, OtherTrainingsCountsLiveHoldersOnThisHostOnly) {
  const fs::path parent = dir("siblings"), self = parent / "self";
  fs::create_directories(self);
  char host[256] = {};
  ASSERT_EQ(gethostname(host, sizeof host - 1), 0);
  const pid_t child = fork();
  if (child == 0) _exit(0);
  ASSERT_GT(child, 0);
  ASSERT_EQ(waitpid(child, nullptr, 0), child);
  auto holder = [&](const std::string& name, const std::string& line) {
    fs::create_directories(parent / name);
    std::ofstream(parent / name / ".lock") << line;
  };
  const std::string h(host);
  holder("self", "host " + h + " pid " + std::to_string(getpid()) + " started 2026-12-24T00:00:00Z\n");
  EXPECT_EQ(other_trainings(self), 0);
  holder("live", "host " + h + " pid " + std::to_string(getpid()) + " started 2026-12-24T00:00:00Z\n");
  holder("killed", "host " + h + " pid " + std::to_string(child) + " started 2026-12-24T00:00:00Z\n");
  holder("elsewhere", "host not-" + h + " pid " + std::to_string(getpid()) + " started 2026-12-24T00:00:00Z\n");
  holder("finished", "");
  holder("garbled", "pid " + std::to_string(getpid()) + "\n");
  std::ofstream(parent / "stray.txt") << "host " + h + " pid 1\n";
  EXPECT_EQ(other_trainings(self), 1);
  EXPECT_EQ(other_trainings(parent / "live"), 1) << "seen from the live one: self's line";
  {
    const RunLock lock(RunPaths((parent / "held").string()));
    EXPECT_EQ(other_trainings(self), 2);
  }
  EXPECT_EQ(other_trainings(self), 1) << "a released lock empties its line";
  EXPECT_EQ(other_trainings(dir("no_parent") / "x" / "y"), 0);
}

TEST(ThreadsCli, OptionAndKeyAreValidatedAndContinuedTrainingEvalMatches) {
  const fs::path cfg = dir("cli.yaml");
  fs::create_directories(cfg.parent_path());
  std::ofstream(cfg) << yaml("ddpg", 1);
  const std::string c = cfg.string();

  // Bad values: exit 2, naming the option or the key.
  for (const char* v : {"0", "257", "1.5", "two"}) {
    for (const std::string& cmd : std::initializer_list<std::string>{"train " + c + " --episodes 1 --out " + dir("bad").string(), "bench " + c,
                                  "eval " + c + " --checkpoint x.bin"}) {
      const auto r = run_huauv(cmd + " --threads " + v);
      EXPECT_EQ(r.rc, 2) << cmd << " --threads " << v << ": " << r.out;
      EXPECT_NE(r.out.find(std::string("--threads ") + v), std::string::npos) << r.out;
      EXPECT_NE(r.out.find("compute.threads"), std::string::npos) << r.out;
    }
  }
  const fs::path bad = dir("bad.yaml");
  std::ofstream(bad) << yaml("ddpg", 300);
  auto r = run_huauv("train " + bad.string() + " --episodes 1 --out " + dir("bad2").string());
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("compute.threads: must be in [1, 256], got 300"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir("bad2")));
  r = run_huauv("config show " + c + " --set compute.threads=4");
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_EQ(r.out.find("compute"), std::string::npos) << "compute is no part of the resolved config";

  // The option wins over the key (here 1): a training on --threads 2, then an eval that keeps
  // training (eval.continue_training) on 1 and on 2 threads writes the same file.
  const fs::path run = dir("run");
  r = run_huauv("train " + c + " --episodes 4 --seed 3 --threads 2 --out " + run.string());
  ASSERT_EQ(r.rc, 0) << r.out;
  const std::string ckpt = (run / "checkpoint.bin").string();
  const fs::path e1 = dir("e1.h5"), e2 = dir("e2.h5");
  for (const auto& [t, e] : {std::pair{"1", e1}, std::pair{"2", e2}}) {
    r = run_huauv("eval " + c + " --checkpoint " + ckpt + " --trials 3 --set eval.continue_training=true --threads " +
                  t + " --out " + e.string());
    ASSERT_EQ(r.rc, 0) << r.out;
  }
  expect_same_h5(e1, e2);
}

// --fill-cores: checked like compute.fill_cores; alone in its parent directory a training takes
// all N threads (its log says so), beside a live holder half of them, and writes what --threads 1
// writes.
TEST(FillCores, OptionIsValidatedAndAFilledRunIsTheOneThreadRun) {
  const fs::path cfg = dir("fill.yaml");
  fs::create_directories(cfg.parent_path());
  std::ofstream(cfg) << yaml("sac", 1);
  const std::string c = cfg.string();
  for (const char* v : {"-1", "257", "1.5", "all"}) {
    const auto r = run_huauv("train " + c + " --episodes 1 --out " + dir("fill_bad").string() + " --fill-cores " + v);
    EXPECT_EQ(r.rc, 2) << v << ": " << r.out;
    EXPECT_NE(r.out.find(std::string("--fill-cores ") + v + ": compute.fill_cores"), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(dir("fill_bad")));
  }
  const fs::path runs = dir("fill_runs");
  auto r = run_huauv("train " + c + " --episodes 6 --seed 3 --out " + (runs / "plain").string());
  ASSERT_EQ(r.rc, 0) << r.out;
  // "plain" is finished (empty holder line): nothing beside this run, so 3 threads.
  r = run_huauv("train " + c + " --episodes 6 --seed 3 --fill-cores 3 --out " + (runs / "filled").string());
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("threads 1 -> 3: 0 other trainings beside this one, --fill-cores 3"), std::string::npos) << r.out;
  expect_same_h5(runs / "plain" / "train.h5", runs / "filled" / "train.h5");
  // Beside a live holder (this test process, whose child the CLI is): 5 cores shared by 2, 2 threads.
  fs::create_directories(runs / "busy");
  char host[256] = {};
  ASSERT_EQ(gethostname(host, sizeof host - 1), 0);
  std::ofstream(runs / "busy" / ".lock") << "host " << host << " pid " << getpid() << " started 2026-12-24T00:00:00Z\n";
  r = run_huauv("train " + c + " --episodes 6 --seed 3 --set compute.fill_cores=5 --out " + (runs / "beside").string());
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("threads 1 -> 2: 1 other training beside this one, --fill-cores 5"), std::string::npos) << r.out;
  // 3 cores shared by 2 give 1 thread each: no change, nothing logged.
  r = run_huauv("train " + c + " --episodes 6 --seed 3 --fill-cores 3 --out " + (runs / "shared").string());
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_EQ(r.out.find("threads 1 ->"), std::string::npos) << r.out;
  expect_same_h5(runs / "plain" / "train.h5", runs / "beside" / "train.h5");
  EXPECT_EQ(run_huauv("config show " + c + " --set compute.fill_cores=2").out.find("fill_cores"), std::string::npos)
      << "compute is no part of the resolved config";
}

}  // namespace
