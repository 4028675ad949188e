// The command line as a new user meets it (docs/configs.md): every option value is checked as
// the config value it stands for, with exit code 2 and the option named; --set, --sources and
// --test; and checkpoints of older binaries, whose stored config has the old sentinels.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "cli_test_util.hpp"
#include "common/serialize.hpp"
#include "config/config.hpp"
#include "env/nav_env.hpp"
#include "experiment/train/checkpoint.hpp"
#include "experiment/train/train.hpp"
#include "io/h5_output.hpp"
#include "rl/agent.hpp"

namespace fs = std::filesystem;
using namespace huauv;

namespace {
using huauv::test::CmdResult;
CmdResult run(const std::string& args) { return huauv::test::run_huauv(args); }
fs::path tmp(const std::string& name) { return huauv::test::tmp_path("huauv_cliconfig_", name); }
const std::string kSrc = HUAUV_SOURCE_DIR;
std::string lee(const std::string& test) { return kSrc + "/configs/experiments/table2/lee_env1_" + test + ".yaml"; }

// A bad value: exit 2, the message starts with the option as given, and no output file.
void expect_refused(const std::string& args, const std::string& message) {
  const fs::path out = tmp("refused.h5");
  fs::remove(out);
  const CmdResult r = run(args + (args.rfind("eval", 0) == 0 ? " --out " + out.string() : ""));
  EXPECT_EQ(r.rc, 2) << args << "\n" << r.out;
  EXPECT_NE(r.out.find("huauv: config error: " + message), std::string::npos) << args << "\n" << r.out;
  EXPECT_FALSE(fs::exists(out)) << args;
}

const std::string kTinySac =
    "scenario: env1\nmethod: sac\n"
    "agent: {actor_hidden: [16], critic_hidden: [16], batch_size: 16, buffer_size: 2000, warmup: 32}\n"
    "task: {max_steps: 30, train_arrival_radius: 0.5, progress_reward: 10.0}\n"
    "train: {episodes: 2, checkpoint_every: 1}\n";
}  // namespace

TEST(CliOptions, NonFiniteValuesAreRefused) {
  expect_refused("eval " + lee("air_water") + " --start 0,0,nan", "--start 0,0,nan: scenario.start[2]: expected a number, got 'nan'");
  expect_refused("eval " + lee("air_water") + " --target 1,.inf,1", "--target 1,.inf,1: scenario.target[1]: must be finite");
  expect_refused("eval " + lee("air_water") + " --set wind.sigma=.nan", "--set wind.sigma=.nan: wind.sigma: must be finite");
}

TEST(CliOptions, NegativeValuesAreRefused) {
  expect_refused("eval " + lee("air_water") + " --seed -1 --trials 1",
                 "--seed -1: seed: expected a non-negative integer below 2^64, got '-1'");
  expect_refused("train quick --seed=-5", "--seed -5: seed: expected a non-negative integer");
  expect_refused("train quick --keep-checkpoints-every -3",
                 "--keep-checkpoints-every -3: train.keep_checkpoints_every: must be in [0, 100000000], got -3");
}

TEST(CliOptions, OutOfRangeValuesAreRefused) {
  expect_refused("eval " + lee("air_water") + " --trials 0", "--trials 0: eval.trials: must be in [1, 10000000], got 0");
  expect_refused("eval " + lee("air_water") + " --trials 1e400", "--trials 1e400: eval.trials: expected a number");
  expect_refused("eval " + lee("air_water") + " --seed 18446744073709551616",
                 "--seed 18446744073709551616: seed: expected a non-negative integer below 2^64");
  expect_refused("train quick --episodes 0", "--episodes 0: train.episodes: must be in [1, 100000000], got 0");
  expect_refused("eval " + lee("air_water") + " --start 0,0,9", "--start 0,0,9: scenario.start: z = 9 is outside the tank");
  const CmdResult r = run("bench default --seconds 0");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.out.find("--seconds 0: expected a number of seconds in (0, 3600]"), std::string::npos) << r.out;
}

TEST(CliOptions, WrongTypesAreRefused) {
  expect_refused("eval " + lee("air_water") + " --trials abc", "--trials abc: eval.trials: expected a number, got 'abc'");
  expect_refused("eval " + lee("air_water") + " --trials 2.5", "--trials 2.5: eval.trials: expected an integer, got 2.5");
  expect_refused("eval " + lee("air_water") + " --start 1,2", "--start 1,2: scenario.start: expected a list of 3 numbers");
  expect_refused("config show quick --set agent.tau=abc", "--set agent.tau=abc: agent.tau: expected a number, got 'abc'");
  expect_refused("config show quick --set agent.noise=pink", "--set agent.noise=pink: agent.noise: must be one of ou, gaussian");
}

TEST(CliOptions, UnknownKeysAndMalformedSetsAreRefused) {
  expect_refused("eval " + lee("air_water") + " --set agent.taux=1",
                 "--set agent.taux=1: agent.taux: unknown key (did you mean 'tau'?)");
  expect_refused("train quick --set trian.episodes=3", "--set trian.episodes=3: trian: unknown key (did you mean 'train'?)");
  expect_refused("bench quick --set agent.tau", "--set agent.tau: expected KEY.PATH=VALUE");
  expect_refused("config show quick --set =3", "--set =3: '' is not a key path");
  // The old sentinels are no values any more.
  expect_refused("config show quick --set agent.tau=-1", "--set agent.tau=-1: agent.tau: must be in [0, 1], got -1");
  expect_refused("config show quick --set agent.critic_loss=auto",
                 "--set agent.critic_loss=auto: agent.critic_loss: must be one of huber, mse, got 'auto'");
}

// A GRIDSPEC key given twice, inline or in a file: exit 2 naming both places, as a config's.
TEST(CliOptions, DuplicateGridSpecKeysAreRefused) {
  expect_refused("eval " + lee("air_water") + " --grid '{trials: 1, spacing: 3, spacing: 2}'",
                 "grid spec --grid '{trials: 1, spacing: 3, spacing: 2}':1:25: spacing: duplicate key, already given "
                 "at --grid '{trials: 1, spacing: 3, spacing: 2}':1:13 (YAML keys must be unique; remove one)");
  const fs::path spec = tmp("dup_grid.yaml");
  std::ofstream(spec) << "spacing: 3\ntrials: 1\nspacing: 2\n";
  expect_refused("eval " + lee("air_water") + " --grid " + spec.string(),
                 "grid spec " + spec.string() + ":3:1: spacing: duplicate key, already given at " + spec.string() +
                     ":1:1 (YAML keys must be unique; remove one)");
}

TEST(CliConfigShow, SetAndSourcesShowTheResolvedConfigAndWhoSetEachKey) {
  CmdResult r = run("config show quick --set agent.tau=0.02 --set seed=4");
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("  tau: 0.02\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("seed: 4\n"), std::string::npos);
  // One value per --set, so the config may come after it.
  EXPECT_EQ(run("config show --set seed=4 quick").out, run("config show quick --set seed=4").out);
  r = run("config show " + kSrc + "/configs/experiments/table2/sac_env2.yaml --sources --set seed=4");
  ASSERT_EQ(r.rc, 0) << r.out;
  for (const std::string line : {"seed: 4  ", "# --set seed=4", "agent.critic_loss: huber", "agent.gamma: 0.99"}) {
    EXPECT_NE(r.out.find(line), std::string::npos) << line << "\n" << r.out;
  }
  std::istringstream in(r.out);
  std::map<std::string, std::string> who;
  for (std::string line; std::getline(in, line);)
    who[line.substr(0, line.find(':'))] = line.substr(line.find("  # ") + 4);
  EXPECT_EQ(who["agent.critic_loss"], kSrc + "/configs/agents/sac_results.yaml");
  EXPECT_EQ(who["task.progress_reward"], kSrc + "/configs/agents/shaping.yaml");
  EXPECT_EQ(who["train.episodes"], kSrc + "/configs/experiments/table2/sac_env2.yaml");
  EXPECT_EQ(who["agent.gamma"], "default");
  EXPECT_EQ(who["seed"], "--set seed=4");
}

// Table II env 1: air_water flies (0, 0, 2.5) -> (2, 3, -1), water_air the reverse.
TEST(CliEvalTest, NamedTestsSetThePosesAndAreStoredInTheFile) {
  const fs::path out = tmp("water_air.h5");
  CmdResult r = run("eval " + lee("air_water") + " --test water_air --trials 1 --seed 3 --out " + out.string());
  ASSERT_EQ(r.rc, 0) << r.out;
  {
    const io::H5Reader f(out.string());
    EXPECT_EQ(f.get_attr_string("/", "test"), "water_air");
    EXPECT_EQ(f.get_attr_doubles("/", "start"), (std::vector<double>{2.0, 3.0, -1.0}));
    EXPECT_EQ(f.get_attr_doubles("/", "target"), (std::vector<double>{0.0, 0.0, 2.5}));
    const ExperimentConfig stored = parse_config(f.get_attr_string("/", "config"), "attr");
    EXPECT_EQ(stored.scenario.test, "water_air");
    EXPECT_EQ(stored.seed, 3u);  // the eval's seed
  }
  // Poses of no named test: no `test` attribute.
  const fs::path other = tmp("other.h5");
  ASSERT_EQ(run("eval " + lee("air_water") + " --start 1,1,1 --trials 1 --out " + other.string()).rc, 0);
  EXPECT_FALSE(io::H5Reader(other.string()).has_attr("/", "test"));
  r = run("eval " + lee("air_water") + " --test water_air --start 1,1,1");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.out.find("--test water_air: cannot be combined with --start or --target"), std::string::npos) << r.out;
  expect_refused("eval " + lee("air_water") + " --test up",
                 "--test up: scenario.test: unknown test 'up'; scenario env1 has air_water, water_air");
}

// The report reads a file's direction from its `test` attribute. Here the named air_water test
// of a made-up scenario starts under water, where the old guess (start z > 0) says Water-Air.
TEST(CliReport, DirectionComesFromTheTestAttribute) {
  const fs::path run_dir = tmp("report_run");
  fs::remove_all(run_dir);
  fs::create_directories(run_dir / "eval");
  const fs::path scn = tmp("deep.yaml"), exp = tmp("deep_exp.yaml");
  std::ofstream(scn) << "name: env1\ntests:\n  air_water: {start: [0.0, 0.0, -0.5], target: [2.0, 3.0, -1.0]}\ntest: air_water\n";
  std::ofstream(exp) << "scenario: " << scn.string() << "\nmethod: lee\n";
  ASSERT_EQ(run("eval " + exp.string() + " --trials 1 --out " + (run_dir / "eval" / "x.h5").string()).rc, 0);
  const CmdResult r = run("report " + run_dir.string());
  ASSERT_EQ(r.rc, 0) << r.out;
  std::ifstream csv(run_dir / "table2_seeds.csv");
  const std::string text((std::istreambuf_iterator<char>(csv)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("1,Air-Water,LEE,x.h5"), std::string::npos) << text;
}

// A checkpoint of an older binary stores its config with `tau: -1.0` and `critic_loss: auto`
// and without the scenario's named tests: `train --resume` and `eval --checkpoint` still work,
// and a changed config is still refused.
TEST(CliLegacyCheckpoint, OldConfigIdentityResumesAndEvaluates) {
  const fs::path run_dir = tmp("legacy_run"), cfg = tmp("legacy.yaml");
  fs::remove_all(run_dir);
  std::ofstream(cfg) << kTinySac;
  ASSERT_EQ(run("train " + cfg.string() + " --out " + run_dir.string() + " --seed 4").rc, 0);
  // Rewrite the checkpoint as an older binary wrote it.
  const ExperimentConfig c = parse_config(kTinySac, "t.yaml");
  auto agent = rl::make_agent(c.method, c.agent, kObsDim, kActDim, 0);
  TrainLoopState loop;
  const std::string ckpt = checkpoint_path(run_dir.string());
  const CheckpointHeader h = load_checkpoint(ckpt, *agent, loop);
  std::string old = h.config_identity;
  auto replace = [&](const std::string& from, const std::string& to) {
    const auto at = old.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    old.replace(at, from.size(), to);
  };
  replace("  tau: 0.01\n", "  tau: -1.0\n");
  replace("  critic_loss: mse\n", "  critic_loss: auto\n");
  const auto tests_at = old.find("  tests:\n");
  ASSERT_NE(tests_at, std::string::npos);
  old.erase(tests_at, old.find("method:") - tests_at);
  save_checkpoint(ckpt, old, *agent, loop);
  EXPECT_EQ(old.find("tests"), std::string::npos);

  CmdResult r = run("train " + cfg.string() + " --out " + run_dir.string() + " --seed 4 --episodes 3 --resume");
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("finished at episode 3/3"), std::string::npos) << r.out;
  r = run("eval " + cfg.string() + " --checkpoint " + ckpt + " --trials 1 --out " + tmp("legacy_eval.h5").string());
  EXPECT_EQ(r.rc, 0) << r.out;
  // An old identity with tau -1 (SAC: 0.01) does not match a config with another tau.
  save_checkpoint(ckpt, old, *agent, loop);
  r = run("train " + cfg.string() + " --out " + run_dir.string() + " --seed 4 --episodes 4 --resume --set agent.tau=0.02");
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_NE(r.out.find("different config"), std::string::npos) << r.out;
}

// A run made before task.rng_streams keeps its streams (issue 31, section 4): its checkpoint's
// identity has no such key and reads as 1, a resume of it under a config that leaves the key
// out goes on with them, bit for bit, and `eval --checkpoint` names them. A config that sets
// the key itself is refused, as any other change.
TEST(CliLegacyCheckpoint, RunBeforeRngStreamsResumesWithItsStreams) {
  const fs::path straight = tmp("streams_straight"), split = tmp("streams_split"), fresh = tmp("streams_new"),
                 cfg = tmp("streams.yaml");
  for (const fs::path& d : {straight, split, fresh}) fs::remove_all(d);
  std::ofstream(cfg) << kTinySac;
  const std::string train = "train " + cfg.string() + " --seed 4 --episodes ";
  ASSERT_EQ(run(train + "4 --set task.rng_streams=1 --out " + straight.string()).rc, 0);
  ASSERT_EQ(run(train + "2 --set task.rng_streams=1 --out " + split.string()).rc, 0);
  ASSERT_EQ(run(train + "4 --out " + fresh.string()).rc, 0);
  // The checkpoint as the binary before the key wrote it: the same identity without its line.
  const ExperimentConfig c = parse_config(kTinySac, "t.yaml");
  auto agent = rl::make_agent(c.method, c.agent, kObsDim, kActDim, 0);
  TrainLoopState loop;
  const std::string ckpt = checkpoint_path(split.string());
  std::string old = load_checkpoint(ckpt, *agent, loop).config_identity;
  const std::string line = "  rng_streams: 1\n";
  ASSERT_NE(old.find(line), std::string::npos) << old;
  old.erase(old.find(line), line.size());
  save_checkpoint(ckpt, old, *agent, loop);

  CmdResult r = run(train + "4 --resume --set task.rng_streams=2 --out " + split.string());
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_NE(r.out.find("task.rng_streams: 1 in the checkpoint, 2 in this run"), std::string::npos) << r.out;
  r = run(train + "4 --resume --out " + split.string());
  ASSERT_EQ(r.rc, 0) << r.out;
  const auto agent_bytes = [&](const fs::path& d) {
    auto a = rl::make_agent(c.method, c.agent, kObsDim, kActDim, 0);
    load_agent_from_checkpoint(checkpoint_path(d.string()), *a);
    ByteWriter w;
    a->save(w);
    return w.take();
  };
  EXPECT_EQ(agent_bytes(split), agent_bytes(straight));
  EXPECT_NE(agent_bytes(fresh), agent_bytes(straight));  // the new streams are other numbers
  {
    const io::H5Reader a((straight / "train.h5").string()), b((split / "train.h5").string());
    for (const auto& name : a.datasets("/episodes")) {
      if (name == "wall_time") continue;
      EXPECT_EQ(a.read_f64("/episodes/" + name), b.read_f64("/episodes/" + name)) << name;
    }
  }
  EXPECT_EQ(trained_rng_streams(load_agent_from_checkpoint(ckpt, *agent).config_identity), 1);

  // The eval file of a checkpoint names the streams that trained it, unless the config sets them.
  const auto eval_streams = [&](const fs::path& run_dir, const std::string& extra) {
    const fs::path out = tmp("streams_eval.h5");
    const CmdResult e = run("eval " + cfg.string() + " --checkpoint " + checkpoint_path(run_dir.string()) +
                            " --trials 1 --no-trajectories --out " + out.string() + extra);
    EXPECT_EQ(e.rc, 0) << e.out;
    return parse_stored_config(io::H5Reader(out.string()).get_attr_string("/", "config"), "attr").task.rng_streams;
  };
  EXPECT_EQ(eval_streams(split, ""), 1);
  EXPECT_EQ(eval_streams(fresh, ""), 2);
  EXPECT_EQ(eval_streams(split, " --set task.rng_streams=2"), 2);
}
