// One run, one writer: the flock on OUT/.lock (RunLock, train_run.hpp) through the real binary.
// A second training into a busy OUT is refused at once, names the holder and changes no byte;
// a SIGKILLed holder leaves no lock behind; run directories from before the lock still resume.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <thread>

#include "cli_test_util.hpp"
#include "experiment/train/train_run.hpp"
#include "io/h5_output.hpp"

namespace fs = std::filesystem;

namespace {
const std::string kBin = HUAUV_BINARY;
using huauv::test::CmdResult;
CmdResult run(const std::string& args) { return huauv::test::run_huauv(args); }
fs::path tmp(const std::string& name) {
  const fs::path p = huauv::test::tmp_path("huauv_trainlock_", name);
  fs::remove_all(p);
  return p;
}
std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
// Every file under `dir`, by relative path, with its bytes.
std::map<std::string, std::string> contents(const fs::path& dir) {
  std::map<std::string, std::string> m;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) m[fs::relative(e.path(), dir).string()] = slurp(e.path());
  return m;
}
std::string hostname() {
  char h[256] = {};
  ::gethostname(h, sizeof h - 1);
  return h;
}

// Tiny networks and short episodes (as test_train_resume): the bookkeeping, not the learning.
fs::path small_config() {
  const fs::path p = huauv::test::tmp_path("huauv_trainlock_", "small.yaml");
  std::ofstream(p) << "scenario: env1\nmethod: ddpg\n"
                      "agent: {actor_hidden: [16, 16], critic_hidden: [16, 16], batch_size: 16, buffer_size: 500, "
                      "warmup: 32}\n"
                      "task: {max_steps: 40, train_arrival_radius: 0.5, progress_reward: 10.0}\n"
                      "train: {checkpoint_every: 3}\n";
  return p;
}

pid_t start_train(const fs::path& config, int episodes, const fs::path& out) {
  const pid_t pid = fork();
  if (pid == 0) {
    const std::string c = config.string(), e = std::to_string(episodes), o = out.string();
    // Quiet: the child's progress lines are not the test's output.
    std::freopen("/dev/null", "w", stdout);
    std::freopen("/dev/null", "w", stderr);
    execl(kBin.c_str(), kBin.c_str(), "train", c.c_str(), "--episodes", e.c_str(), "--out", o.c_str(), (char*)nullptr);
    _exit(127);
  }
  return pid;
}

// Waits (up to 60 s) until `ready` holds; false if it never did.
template <class F>
bool wait_for(F ready) {
  for (int i = 0; i < 6000; ++i) {
    if (ready()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

void expect_same_episodes(const fs::path& a, const fs::path& b) {
  huauv::io::H5Reader fa((a / "train.h5").string()), fb((b / "train.h5").string());
  EXPECT_EQ(fa.rows("/episodes/return"), fb.rows("/episodes/return"));
  for (const auto& name : fa.datasets("/episodes")) {
    if (name == "wall_time") continue;  // the only non-reproducible column
    EXPECT_EQ(fa.read_f64("/episodes/" + name), fb.read_f64("/episodes/" + name)) << name;
  }
}
}  // namespace

// Two RunLocks on one directory conflict even inside one process (flock is per open file),
// and the lock is free again once the first is gone.
TEST(TrainLock, SecondLockInOneProcessIsRefusedUntilReleased) {
  const fs::path out = tmp("inproc");
  const huauv::RunPaths p(out.string());
  {
    const huauv::RunLock first(p);
    EXPECT_NE(slurp(p.lock).find("pid " + std::to_string(::getpid()) + " started "), std::string::npos);
    try {
      const huauv::RunLock second(p);
      ADD_FAILURE() << "a second lock on a held directory was granted";
    } catch (const huauv::RunBusyError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("host " + hostname() + " pid " + std::to_string(::getpid())), std::string::npos) << m;
    }
  }
  EXPECT_EQ(slurp(p.lock), "");  // released: the holder line is cleared
  EXPECT_NO_THROW(huauv::RunLock again(p));
}

// While a training holds OUT (stopped with SIGSTOP, so that it writes nothing meanwhile and
// keeps its lock), `train` with and without --resume exits 1 naming host and PID, and every
// file under OUT is byte for byte what it was.
TEST(TrainLock, SecondTrainingIntoABusyRunIsRefusedAndWritesNothing) {
  const fs::path out = tmp("busy");
  const pid_t pid = start_train(small_config(), 100000, out);
  ASSERT_GT(pid, 0);
  // Past the first checkpoint, so that --resume has one to load were it not refused.
  const bool started = wait_for([&] { return fs::exists(out / "checkpoint.bin"); });
  kill(pid, SIGSTOP);
  int stopped = 0;  // the signal is asynchronous: wait until the holder has really stopped writing
  ASSERT_EQ(waitpid(pid, &stopped, WUNTRACED), pid);
  ASSERT_TRUE(WIFSTOPPED(stopped));
  ASSERT_TRUE(started);
  const auto before = contents(out);
  ASSERT_TRUE(before.count(".lock")) << "the holder took no lock";
  const std::string who = "host " + hostname() + " pid " + std::to_string(pid) + " started ";
  EXPECT_EQ(before.at(".lock").rfind(who, 0), 0u) << before.at(".lock");
  for (const std::string extra : {"", " --resume"}) {
    const auto t0 = std::chrono::steady_clock::now();
    const CmdResult r = run("train " + small_config().string() + " --episodes 100000 --out " + out.string() + extra);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(r.rc, 1) << extra << ": " << r.out;
    EXPECT_NE(r.out.find("is in use by another training (" + who), std::string::npos) << r.out;
    EXPECT_NE(r.out.find((out / ".lock").string()), std::string::npos) << r.out;
    EXPECT_LT(s, 30.0) << "refused only after waiting";  // no waiting on the lock (the holder never ends)
    EXPECT_TRUE(contents(out) == before) << "a refused training changed" << extra << " the run directory";
  }
  kill(pid, SIGKILL);
  kill(pid, SIGCONT);
  int st = 0;
  waitpid(pid, &st, 0);
}

// A holder killed with SIGKILL (no handler runs, the holder line stays) blocks nothing: the
// retry with --resume acquires the lock, and the finished run equals an uninterrupted one.
TEST(TrainLock, ResumeAfterSigkillOfTheHolderEqualsAStraightRun) {
  // Long enough to be killed mid-run on a fast machine: 600 episodes took 0.94 s on the AMD
  // development machine, where 60 ended before the kill.
  const int episodes = 600;
  const fs::path straight = tmp("straight"), killed = tmp("killed");
  CmdResult r = run("train " + small_config().string() + " --episodes " + std::to_string(episodes) + " --out " +
                    straight.string());
  ASSERT_EQ(r.rc, 0) << r.out;
  const pid_t pid = start_train(small_config(), episodes, killed);
  ASSERT_GT(pid, 0);
  const bool started = wait_for([&] { return fs::exists(killed / "checkpoint.bin"); });
  std::this_thread::sleep_for(std::chrono::milliseconds(50));  // between checkpoints, likely mid-write
  kill(pid, SIGKILL);
  int st = 0;
  waitpid(pid, &st, 0);
  ASSERT_TRUE(started);
  ASSERT_TRUE(WIFSIGNALED(st) && WTERMSIG(st) == SIGKILL) << "the run ended before it was killed; lengthen it";
  EXPECT_NE(slurp(killed / ".lock").find("pid " + std::to_string(pid) + " "), std::string::npos);  // stale line

  r = run("train " + small_config().string() + " --episodes " + std::to_string(episodes) + " --out " +
          killed.string() + " --resume");
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("finished at episode " + std::to_string(episodes)), std::string::npos) << r.out;
  EXPECT_EQ(slurp(killed / ".lock"), "");
  expect_same_episodes(straight, killed);
}

// A run directory written before the lock existed has no .lock: --resume creates it and
// continues as before.
TEST(TrainLock, OldRunDirectoryWithoutLockFileResumes) {
  const fs::path out = tmp("old");
  CmdResult r = run("train " + small_config().string() + " --episodes 4 --out " + out.string());
  ASSERT_EQ(r.rc, 0) << r.out;
  ASSERT_TRUE(fs::remove(out / ".lock"));
  r = run("train " + small_config().string() + " --episodes 7 --out " + out.string() + " --resume");
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_TRUE(fs::exists(out / ".lock"));
  huauv::io::H5Reader f((out / "train.h5").string());
  EXPECT_EQ(f.get_attr_int("/", "complete"), 1);
  EXPECT_EQ(f.rows("/episodes/episode"), 7);
}

// --resume into a directory that does not exist creates nothing (no directory for the lock).
TEST(TrainLock, ResumeIntoMissingDirectoryCreatesNothing) {
  const fs::path out = tmp("missing");
  const CmdResult r = run("train " + small_config().string() + " --episodes 4 --out " + out.string() + " --resume");
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_NE(r.out.find("no checkpoint"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out));
}
