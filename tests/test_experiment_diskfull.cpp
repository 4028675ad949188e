// A full disk on every write path (issue 14 part 6), on a real small filesystem: a tmpfs of a
// few hundred KiB mounted for the test (needs root; skipped with a message otherwise). Each
// path must exit 1 with a message naming the file and "No space left on device", never crash,
// leave no temporary file, leave an existing output untouched, and keep the last good
// checkpoint resumable to the same result as an uninterrupted run.
#include <gtest/gtest.h>
#include <sys/mount.h>
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli_test_util.hpp"
#include "train_test_util.hpp"
#include "config/config.hpp"
#include "env/nav_env.hpp"
#include "experiment/train/checkpoint.hpp"
#include "experiment/train/train.hpp"
#include "io/h5_output.hpp"
#include "rl/agent.hpp"

namespace fs = std::filesystem;
using namespace huauv;
using huauv::test::agent_bytes;
using huauv::test::expect_same_episodes;
using huauv::test::train_opts;
using huauv::test::run_huauv;

namespace {

// A tmpfs mounted on `dir` for the lifetime of the object; always unmounted (lazily, so an
// open file cannot keep it).
class Tmpfs {
 public:
  Tmpfs(const fs::path& dir, const std::string& size) : dir_(dir) {
    if (::geteuid() != 0) {
      why_ = "not running as root";
      return;
    }
    fs::create_directories(dir);
    if (::mount("tmpfs", dir.c_str(), "tmpfs", 0, ("size=" + size).c_str()) != 0) {
      why_ = std::string("mount -t tmpfs failed: ") + std::strerror(errno);
      return;
    }
    mounted_ = true;
  }
  ~Tmpfs() {
    if (mounted_) ::umount2(dir_.c_str(), MNT_DETACH);
  }
  Tmpfs(const Tmpfs&) = delete;
  Tmpfs& operator=(const Tmpfs&) = delete;
  bool ok() const { return mounted_; }
  const std::string& why() const { return why_; }

 private:
  fs::path dir_;
  bool mounted_ = false;
  std::string why_;
};

#define REQUIRE_TMPFS(m) \
  if (!(m).ok()) GTEST_SKIP() << "needs a tmpfs mount (run as root): " << (m).why()

// Writes `file` until the filesystem is full (the last write fails with ENOSPC).
void fill(const fs::path& file) {
  const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  ASSERT_GE(fd, 0) << file;
  const std::string block(4096, 'x');
  for (std::size_t n : {block.size(), std::size_t{1}})
    while (::write(fd, block.data(), n) == static_cast<ssize_t>(n)) {
    }
  EXPECT_EQ(errno, ENOSPC);
  ::close(fd);
}

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("huauv_diskfull_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// Files left by an interrupted atomic write: *.tmp (checkpoints, kept copies, text files),
// *.partial (HDF5 outputs and snapshots).
std::vector<std::string> temporaries(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    if (n.ends_with(".tmp") || n.ends_with(".partial")) out.push_back(e.path().string());
  }
  return out;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

void expect_clean_failure(const huauv::test::CmdResult& r, const std::string& names) {
  EXPECT_EQ(r.rc, 1) << r.out;  // not 139 (the segfault HDF5 1.10 gave at exit)
  EXPECT_NE(r.out.find("No space left on device"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(names), std::string::npos) << r.out;
}

// Tiny networks and short episodes (as test_train_resume): the bookkeeping, not the learning.
const char* kTrainYaml =
    "scenario: env1\nmethod: ddpg\n"
    "agent: {actor_hidden: [16, 16], critic_hidden: [16, 16], batch_size: 16, buffer_size: 500, warmup: 32}\n"
    "task: {max_steps: 25, train_arrival_radius: 0.5, progress_reward: 10.0}\n"
    "train: {eval_every: 3, checkpoint_every: 2}\n";

fs::path write_yaml(const fs::path& dir) {
  const fs::path p = dir / "tiny.yaml";
  std::ofstream(p) << kTrainYaml;
  return p;
}

}  // namespace

// `eval` with trajectories fills 300 KiB. It used to print HDF5's error and segfault (139).
TEST(DiskFull, EvalExitsCleanlyAndKeepsTheOldFile) {
  const fs::path d = scratch("eval");
  Tmpfs m(d, "300k");
  REQUIRE_TMPFS(m);
  const fs::path out = d / "e.h5";
  std::ofstream(out) << "an earlier result";
  const auto r = run_huauv("eval " + std::string(HUAUV_SOURCE_DIR) + "/configs/experiments/table2/lee_env1_air_water.yaml --trials 100 --out " +
                           out.string());
  expect_clean_failure(r, out.string());
  EXPECT_EQ(slurp(out), "an earlier result");
  EXPECT_EQ(temporaries(d), std::vector<std::string>{});
}

// The disk fills during training (at episode 3, before the checkpoint of episode 4): the run
// stops with an error, the checkpoint of episode 2 stays intact with no temporary beside it,
// and once space is back the resume ends exactly where an uninterrupted run does.
TEST(DiskFull, TrainingResumesFromTheLastGoodCheckpoint) {
  const ExperimentConfig c = parse_config(kTrainYaml, "tiny.yaml");
  std::atomic<bool> no_stop{false};
  const fs::path straight = scratch("straight") / "run";
  run_training(c, train_opts(c, straight, 8, false), no_stop);

  const fs::path d = scratch("train");
  Tmpfs m(d, "1m");
  REQUIRE_TMPFS(m);
  const fs::path run = d / "run", ballast = d / "ballast";
  try {
    run_training(c, train_opts(c, run, 8, false), no_stop, [&](const TrainProgress& p) {
      if (p.episode == 3) fill(ballast);
    });
    ADD_FAILURE() << "training on a full disk did not fail";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("No space left on device"), std::string::npos) << e.what();
  }
  EXPECT_EQ(temporaries(d), std::vector<std::string>{});
  {
    auto a = rl::make_agent(c.method, c.agent, kObsDim, kActDim, 0);
    TrainLoopState loop;
    load_checkpoint(checkpoint_path(run.string()), *a, loop);
    EXPECT_EQ(loop.episode, 2);
  }
  // Still full: the CLI resume fails cleanly too (no crash at exit), and leaves the same state.
  const fs::path yaml = write_yaml(scratch("yaml"));
  const std::string resume = yaml.string() + " --episodes 8 --seed 17 --resume --out " + run.string();
  expect_clean_failure(run_huauv("train " + resume), run.string());
  EXPECT_EQ(temporaries(d), std::vector<std::string>{});

  fs::remove(ballast);
  const auto r = run_huauv("train " + resume);
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_EQ(agent_bytes(c, straight), agent_bytes(c, run));
  expect_same_episodes(straight, run);
  io::H5Reader f((run / "train.h5").string());
  EXPECT_EQ(f.get_attr_int("/", "complete"), 1);
}

// Kept checkpoints go to OUT/checkpoints, here a full filesystem of its own: the copy fails
// cleanly, and the run resumes from checkpoint.bin once there is space.
TEST(DiskFull, KeptCheckpointFailsCleanly) {
  const fs::path d = scratch("kept");
  const fs::path run = d / "run", kept = run / "checkpoints";
  Tmpfs m(kept, "200k");
  REQUIRE_TMPFS(m);
  fill(kept / "ballast");
  const fs::path yaml = write_yaml(d);
  const std::string args = "train " + yaml.string() + " --episodes 4 --seed 17 --keep-checkpoints-every 2 --out " +
                           run.string();
  expect_clean_failure(run_huauv(args), (kept / "ep00002.bin").string());
  EXPECT_EQ(temporaries(d), std::vector<std::string>{});
  EXPECT_FALSE(fs::exists(kept / "ep00002.bin"));
  fs::remove(kept / "ballast");
  const auto r = run_huauv(args + " --resume");
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_TRUE(fs::exists(kept / "ep00004.bin"));
  EXPECT_EQ(slurp(kept / "ep00004.bin"), slurp(run / "checkpoint.bin"));
}

// `report` on a full disk: the earlier table2.* stay as they were.
TEST(DiskFull, ReportKeepsTheEarlierTables) {
  const fs::path src = scratch("report_src");
  const std::string cfg = std::string(HUAUV_SOURCE_DIR) + "/configs/experiments/table2/lee_env1_air_water.yaml";
  ASSERT_EQ(run_huauv("eval " + cfg + " --trials 2 --no-trajectories --out " + (src / "a.h5").string()).rc, 0);
  ASSERT_EQ(run_huauv("eval " + cfg + " --trials 3 --seed 5 --no-trajectories --out " + (src / "b.h5").string()).rc, 0);

  const fs::path d = scratch("report");
  Tmpfs m(d, "300k");
  REQUIRE_TMPFS(m);
  fs::create_directories(d / "eval");
  fs::copy_file(src / "a.h5", d / "eval" / "a.h5");
  ASSERT_EQ(run_huauv("report " + d.string()).rc, 0);
  const std::string md = slurp(d / "table2.md"), csv = slurp(d / "table2.csv");
  fs::copy_file(src / "b.h5", d / "eval" / "b.h5");  // a second replicate: the tables would change
  fill(d / "ballast");
  expect_clean_failure(run_huauv("report " + d.string()), (d / "table2.md").string());
  EXPECT_EQ(slurp(d / "table2.md"), md);
  EXPECT_EQ(slurp(d / "table2.csv"), csv);
  EXPECT_EQ(temporaries(d), std::vector<std::string>{});
  fs::remove(d / "ballast");
  ASSERT_EQ(run_huauv("report " + d.string()).rc, 0);
  EXPECT_NE(slurp(d / "table2.md"), md);  // the change the full disk held back
}
