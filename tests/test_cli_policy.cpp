// Policy files (docs/policy_format.md): `huauv export-policy` and `huauv eval --policy` give the
// checkpoint's evaluation bit for bit; bad files and mismatching configs are refused with exit 2
// naming the file or key; the shipped models/ reproduce their manifest rows.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "cli_test_util.hpp"
#include "config/config.hpp"
#include "env/nav_env.hpp"
#include "experiment/train/checkpoint.hpp"
#include "experiment/policy/policy_file.hpp"
#include "io/h5_output.hpp"
#include "rl/agent.hpp"
#include "rl/policy.hpp"
#include "common/serialize.hpp"

namespace fs = std::filesystem;
using namespace huauv;
using huauv::test::CmdResult;

namespace {
const std::string kSrc = HUAUV_SOURCE_DIR;
CmdResult run(const std::string& args) { return huauv::test::run_huauv(args); }
fs::path tmp(const std::string& name) { return huauv::test::tmp_path("huauv_policy_", name); }

// Small networks and short episodes; warmup 64 is passed in the first episodes, so the saved
// actor has been updated (not the initial weights).
std::string tiny_yaml(const std::string& method) {
  return "scenario: env1\nmethod: " + method +
         "\nagent: {actor_hidden: [24, 16], critic_hidden: [16, 16], batch_size: 16, buffer_size: 2000, warmup: 64}\n"
         "task: {max_steps: 40, train_arrival_radius: 0.5, progress_reward: 10.0}\n"
         "train: {eval_every: 0, checkpoint_every: 2}\n";
}

// A trained run directory per method, made once per process.
fs::path trained(const std::string& method) {
  static std::map<std::string, fs::path> runs;
  if (auto it = runs.find(method); it != runs.end()) return it->second;
  const fs::path cfg = tmp(method + ".yaml"), dir = tmp(method + "_run");
  fs::remove_all(dir);
  std::ofstream(cfg) << tiny_yaml(method);
  const CmdResult r = run("train " + cfg.string() + " --episodes 4 --seed 5 --out " + dir.string());
  EXPECT_EQ(r.rc, 0) << r.out;
  return runs[method] = dir;
}

std::vector<std::uint8_t> bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::vector<std::uint8_t>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}
void write_bytes(const fs::path& p, const std::vector<std::uint8_t>& b) {
  std::ofstream(p, std::ios::binary).write(reinterpret_cast<const char*>(b.data()), b.size());
}

// Every dataset of two HDF5 files equal bit for bit (the same set of tables and columns).
void expect_same_datasets(const fs::path& a, const fs::path& b) {
  io::H5Reader fa(a.string()), fb(b.string());
  ASSERT_EQ(fa.tables(), fb.tables());
  int n = 0;
  for (const auto& t : fa.tables()) {
    ASSERT_EQ(fa.datasets(t), fb.datasets(t)) << t;
    for (const auto& d : fa.datasets(t)) {
      const std::string path = t + "/" + d;
      const auto x = fa.read_f64_2d(path), y = fb.read_f64_2d(path);
      ASSERT_EQ(x.rows, y.rows) << path;
      ASSERT_EQ(x.width, y.width) << path;
      EXPECT_EQ(std::memcmp(x.data.data(), y.data.data(), x.data.size() * sizeof(double)), 0) << path;
      ++n;
    }
  }
  EXPECT_GE(n, 20);  // /eval (11 columns) and /trajectory
}

fs::path exported(const std::string& method) {
  const fs::path p = tmp(method + ".policy");
  if (!fs::exists(p)) {
    const CmdResult r = run("export-policy " + (trained(method) / "checkpoint.bin").string() + " --out " + p.string());
    EXPECT_EQ(r.rc, 0) << r.out;
  }
  return p;
}
// Along a flight of the agent from (0, 0, 2.5) to (2, 3, -1), the policy file's actor gives the
// agent's deterministic actions bit for bit.
void expect_acts_as_agent(const ExperimentConfig& c, rl::Agent& agent, PolicyFile& pf) {
  NavEnv env(c);
  env.reset(Vector3(0, 0, 2.5), 0.0, Vector3(2, 3, -1), 3);
  int differ = 0, steps = 0;
  for (; steps < 40; ++steps) {
    float a[kActDim], b[kActDim];
    agent.act(env.observation().data(), a, false);
    pf.policy.act(env.observation().data(), b);
    differ += std::memcmp(a, b, sizeof a) != 0;
    if (env.step(Eigen::Vector3d(a[0], a[1], a[2])).done()) break;
  }
  EXPECT_GT(steps, 5);
  EXPECT_EQ(differ, 0);
}
}  // namespace

class PolicyBitIdentity : public ::testing::TestWithParam<std::string> {};

// The policy file's actor acts exactly as the checkpoint's agent, on observations from a flight.
TEST_P(PolicyBitIdentity, ActsAsTheAgent) {
  const std::string method = GetParam();
  const ExperimentConfig c = parse_config(tiny_yaml(method), "tiny.yaml");
  auto agent = rl::make_agent(c.method, c.agent, kObsDim, kActDim, 0);
  load_agent_from_checkpoint((trained(method) / "checkpoint.bin").string(), *agent);
  PolicyFile pf = load_policy_file(exported(method).string());
  EXPECT_EQ(pf.policy.method(), c.method);
  EXPECT_EQ(pf.provenance.train_seed, 5u);
  EXPECT_EQ(pf.provenance.episodes, 4);
  EXPECT_EQ(pf.provenance.source, method + "_run/checkpoint.bin");
  EXPECT_EQ(pf.provenance.alpha, agent->alpha());
  expect_acts_as_agent(c, *agent, pf);
}

// `huauv eval --policy` writes the same datasets as `huauv eval --checkpoint`, given the run's
// config or with the policy's embedded one.
TEST_P(PolicyBitIdentity, EvalEqualsCheckpointEval) {
  const std::string method = GetParam();
  const fs::path run_dir = trained(method), pol = exported(method);
  const std::string cfg = (run_dir / "config.yaml").string();
  const std::string proto = " --test water_air --trials 3 --seed 1000 --set task.max_steps=60";
  const fs::path a = tmp(method + "_ckpt.h5"), b = tmp(method + "_pol.h5"), c = tmp(method + "_own.h5");
  CmdResult r = run("eval " + cfg + " --checkpoint " + (run_dir / "checkpoint.bin").string() + proto + " --out " + a.string());
  ASSERT_EQ(r.rc, 0) << r.out;
  r = run("eval " + cfg + " --policy " + pol.string() + proto + " --out " + b.string());
  ASSERT_EQ(r.rc, 0) << r.out;
  r = run("eval --policy " + pol.string() + proto + " --out " + c.string());
  ASSERT_EQ(r.rc, 0) << r.out;
  expect_same_datasets(a, b);
  expect_same_datasets(a, c);
  io::H5Reader f(b.string());
  EXPECT_EQ(f.get_attr_string("/", "checkpoint"), pol.string());
  EXPECT_EQ(f.get_attr_string("/", "policy"), "deterministic");
}

// `huauv eval --policy --grid` flies the grid as the checkpoint does, dataset for dataset, and
// names the policy file it flew.
TEST_P(PolicyBitIdentity, GridEqualsCheckpointGrid) {
  const std::string method = GetParam();
  const fs::path run_dir = trained(method), pol = exported(method);
  const std::string proto = " --grid '{spacing: 3, trials: 1}' --seed 1000 --set task.max_steps=40";
  const fs::path a = tmp(method + "_ckpt_grid.h5"), b = tmp(method + "_pol_grid.h5");
  CmdResult r = run("eval " + (run_dir / "config.yaml").string() + " --checkpoint " +
                    (run_dir / "checkpoint.bin").string() + proto + " --out " + a.string());
  ASSERT_EQ(r.rc, 0) << r.out;
  r = run("eval --policy " + pol.string() + proto + " --out " + b.string());
  ASSERT_EQ(r.rc, 0) << r.out;
  io::H5Reader fa(a.string()), fb(b.string());
  ASSERT_EQ(fa.tables(), fb.tables());
  int n = 0;
  for (const auto& t : fa.tables())
    for (const auto& d : fa.datasets(t)) {
      const auto x = fa.read_f64_2d(t + "/" + d), y = fb.read_f64_2d(t + "/" + d);
      ASSERT_EQ(x.data.size(), y.data.size()) << t << "/" << d;
      EXPECT_EQ(std::memcmp(x.data.data(), y.data.data(), x.data.size() * sizeof(double)), 0) << t << "/" << d;
      ++n;
    }
  EXPECT_GE(n, 10);
  EXPECT_EQ(fb.get_attr_string("/", "checkpoint"), pol.string());
  EXPECT_EQ(fa.get_attr_string("/", "checkpoint"), (run_dir / "checkpoint.bin").string());
}

INSTANTIATE_TEST_SUITE_P(Methods, PolicyBitIdentity, ::testing::Values("ddpg", "sac", "td3"));

// Policy files carry the actor only: a 26-24-16-3 DDPG actor is 1123 float32 weights, and the
// file is that plus the config text and a few hundred bytes of header.
TEST(PolicyFile, HoldsTheActorOnly) {
  const fs::path pol = exported("ddpg");
  PolicyFile pf = load_policy_file(pol.string());
  EXPECT_EQ(pf.policy.actor().num_params(), 26u * 24 + 24 + 24 * 16 + 16 + 16 * 3 + 3);
  const auto size = fs::file_size(pol);
  EXPECT_GT(size, 4 * pf.policy.actor().num_params() + pf.config_yaml.size());
  EXPECT_LT(size, 4 * pf.policy.actor().num_params() + pf.config_yaml.size() + 1024);
}

// Bad files: exit 2 and a message that names the file and what is wrong.
TEST(PolicyFile, RefusesBadFiles) {
  const fs::path good = exported("ddpg");
  const auto b = bytes_of(good);
  auto expect_refused = [&](const std::vector<std::uint8_t>& bytes, const std::string& name, const std::string& what) {
    const fs::path p = tmp(name);
    write_bytes(p, bytes);
    const CmdResult r = run("eval --policy " + p.string() + " --trials 1 --out " + tmp(name + ".h5").string());
    EXPECT_EQ(r.rc, 2) << name << ": " << r.out;
    EXPECT_NE(r.out.find(p.string() + ": "), std::string::npos) << name << ": " << r.out;
    EXPECT_NE(r.out.find(what), std::string::npos) << name << ": " << r.out;
  };
  auto v2 = b;
  v2[8] = 2;  // format version (u32 after the 8-byte magic)
  expect_refused(v2, "v2.policy", "policy file format version 2, this huauv reads version 1");
  auto magic = b;
  magic[0] = 'X';
  expect_refused(magic, "magic.policy", "not a huauv policy file (bad magic)");
  expect_refused(bytes_of(trained("ddpg") / "checkpoint.bin"), "ckpt.policy", "a huauv training checkpoint, not a policy file");
  expect_refused(std::vector<std::uint8_t>(b.begin(), b.end() - 100), "cut.policy", "truncated");
  expect_refused(std::vector<std::uint8_t>(b.begin(), b.begin() + 10), "header.policy", "truncated in its header");
  auto flipped = b;
  flipped[b.size() - 200] ^= 0x40;  // a weight
  expect_refused(flipped, "flip.policy", "checksum mismatch");

  // A well-formed file whose network is not the one its config builds (16-16 hidden against
  // the config's 24-16).
  PolicyFile pf = load_policy_file(good.string());
  rl::Mlp<float> other({kObsDim, 16, 16, kActDim}, rl::Activation::relu, rl::Activation::tanh);
  const PolicyFile wrong{pf.config_yaml, pf.provenance, rl::DeterministicPolicy(Method::ddpg, other, kActDim)};
  const fs::path p = tmp("shape.policy");
  save_policy_file(p.string(), wrong);
  expect_refused(bytes_of(p), "shape2.policy", "actor network 26-16-16-3 does not have the shape 26-24-16-3");
  EXPECT_THROW(load_policy_file(p.string()), FormatError);
}

// A config that changes the policy's inputs or outputs is refused naming the key; one that only
// changes the test conditions is accepted.
TEST(PolicyFile, RefusesAConfigThatChangesItsInterface) {
  const fs::path pol = exported("ddpg");
  const std::string cfg = (trained("ddpg") / "config.yaml").string();
  const std::string out = " --trials 1 --out " + tmp("iface.h5").string();
  auto refused = [&](const std::string& args, const std::string& key) {
    const CmdResult r = run("eval " + args + " --policy " + pol.string() + out);
    EXPECT_EQ(r.rc, 2) << args << ": " << r.out;
    EXPECT_NE(r.out.find(key), std::string::npos) << args << ": " << r.out;
    EXPECT_NE(r.out.find(pol.string()), std::string::npos) << args << ": " << r.out;
  };
  refused(cfg + " --set agent.actor_hidden=[32,32]", "agent.actor_hidden is [32, 32] but policy");
  refused(cfg + " --set sensor.range_max=8", "sensor.range_max is 8 but policy");
  refused(cfg + " --set task.yaw_max=0.5", "task.yaw_max");
  refused(cfg + " --set task.observe_depth=true", "task.observe_depth is true but policy");
  refused(cfg + " --set task.observe_velocity=true", "task.observe_velocity is true but policy");
  refused(cfg + " --set method=sac", "method is sac but policy");
  refused("--set task.v_max=0.3", "task.v_max is 0.3 but policy");  // the embedded config, overridden
  refused("--set eval.explore=true", "eval.explore needs the training checkpoint");
  refused(kSrc + "/configs/experiments/table2/lee_env1_air_water.yaml", "method is lee but policy");
  CmdResult r = run("eval " + cfg + " --policy " + pol.string() + " --checkpoint " +
                    (trained("ddpg") / "checkpoint.bin").string() + out);
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("--policy and --checkpoint"), std::string::npos) << r.out;
  r = run("eval" + out);
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("CONFIG is required"), std::string::npos) << r.out;
  // Test conditions (wind, sensor noise, scenario) may differ.
  r = run("eval " + cfg + " --policy " + pol.string() + " --set wind.sigma=0.2 --set sensor.noise_std_air=0.01" + out);
  EXPECT_EQ(r.rc, 0) << r.out;
  // Every interface key is a config key (a renamed key would make the check pass silently).
  const std::string dump = dump_config(ExperimentConfig{});
  for (const auto& k : policy_interface_keys()) {
    const auto dot = k.find('.');
    const std::string leaf = dot == std::string::npos ? k : "  " + k.substr(dot + 1);
    EXPECT_NE(dump.find("\n" + leaf + ":"), std::string::npos) << k;
  }
}

// A run that observes its own state (task.observe_depth, observe_velocity) exports a 30-input
// actor whose layout names the two, acts as its agent, and evaluates as its checkpoint does.
TEST(PolicyFile, CarriesTheObservedState) {
  const fs::path cfg = tmp("state.yaml"), dir = tmp("state_run"), pol = tmp("state.policy");
  fs::remove_all(dir);
  std::ofstream(cfg) << tiny_yaml("ddpg");  // the two keys through --set: tiny_yaml's task is a flow map
  const std::string obs = " --set task.observe_depth=true --set task.observe_velocity=true";
  CmdResult r = run("train " + cfg.string() + obs + " --episodes 4 --seed 5 --out " + dir.string());
  ASSERT_EQ(r.rc, 0) << r.out;
  r = run("export-policy " + (dir / "checkpoint.bin").string() + " --out " + pol.string());
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("actor 30-24-16-3"), std::string::npos) << r.out;
  PolicyFile pf = load_policy_file(pol.string());
  EXPECT_EQ(pf.policy.obs_dim(), 30);
  const ExperimentConfig c = parse_stored_config(pf.config_yaml, "embedded");
  ASSERT_TRUE(c.task.observe_depth && c.task.observe_velocity);
  auto agent = rl::make_agent(c.method, c.agent, obs_dim(c.task), kActDim, 0);
  load_agent_from_checkpoint((dir / "checkpoint.bin").string(), *agent);
  expect_acts_as_agent(c, *agent, pf);
  const std::string proto = " --test water_air --trials 3 --seed 1000 --set task.max_steps=60";
  const fs::path ha = tmp("state_ckpt.h5"), hb = tmp("state_pol.h5");
  r = run("eval " + (dir / "config.yaml").string() + " --checkpoint " + (dir / "checkpoint.bin").string() + proto +
          " --out " + ha.string());
  ASSERT_EQ(r.rc, 0) << r.out;
  r = run("eval --policy " + pol.string() + proto + " --out " + hb.string());
  ASSERT_EQ(r.rc, 0) << r.out;
  expect_same_datasets(ha, hb);
  // The paper's config cannot fly it, nor can this config fly a 26-input policy.
  r = run("eval " + cfg.string() + " --policy " + pol.string() + " --trials 1 --out " + tmp("state_x.h5").string());
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("task.observe_depth is false but policy"), std::string::npos) << r.out;
  r = run("eval " + cfg.string() + obs + " --policy " + exported("ddpg").string() + " --trials 1 --out " +
          tmp("state_y.h5").string());
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("task.observe_depth is true but policy"), std::string::npos) << r.out;
}

TEST(PolicyFile, ExportRefusesAConfigThatIsNotTheRuns) {
  const fs::path run_dir = trained("ddpg");
  const fs::path other = tmp("other.yaml");
  std::ofstream(other) << tiny_yaml("ddpg") << "seed: 5\nwind: {sigma: 0.2}\n";
  CmdResult r = run("export-policy " + (run_dir / "checkpoint.bin").string() + " --config " + other.string() +
                    " --out " + tmp("x.policy").string());
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find(other.string() + ": not the config"), std::string::npos) << r.out;
  r = run("export-policy " + tmp("nothing/checkpoint.bin").string() + " --out " + tmp("y.policy").string());
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("config.yaml not found"), std::string::npos) << r.out;
}

// A config.yaml written before scenarios had named tests reads back with env 1's tests, whatever
// its scenario; export gives it the tests of its built-in scenario, so `--test` flies env 2's pairs.
TEST(PolicyFile, ExportRestoresTheNamedTestsOfAnOldConfig) {
  const fs::path cfg = tmp("env2.yaml"), dir = tmp("env2_run");
  fs::remove_all(dir);
  std::string yaml = tiny_yaml("ddpg");
  yaml.replace(yaml.find("env1"), 4, "env2");
  std::ofstream(cfg) << yaml;
  CmdResult r = run("train " + cfg.string() + " --episodes 2 --seed 5 --out " + dir.string());
  ASSERT_EQ(r.rc, 0) << r.out;
  // The run's config.yaml as the older binary wrote it: no scenario.tests, no scenario.test.
  std::ifstream in(dir / "config.yaml");
  std::string old, line;
  bool in_tests = false;
  while (std::getline(in, line)) {
    if (line == "  tests:") in_tests = true;
    else if (in_tests && line.rfind("    ", 0) != 0) in_tests = false;
    if (in_tests || line.rfind("  test:", 0) == 0) continue;
    old += line + "\n";
  }
  in.close();
  ASSERT_EQ(old.find("air_water"), std::string::npos) << old;
  std::ofstream(dir / "config.yaml") << old;
  // Read back, it has env 2's tests, not the default scenario's (env 1's).
  ASSERT_TRUE(parse_stored_config(old, "old").scenario.tests.at(0).target == scenario_env2().tests.at(0).target);
  const fs::path pol = tmp("env2.policy");
  r = run("export-policy " + (dir / "checkpoint.bin").string() + " --out " + pol.string());
  ASSERT_EQ(r.rc, 0) << r.out;
  const ExperimentConfig c = parse_stored_config(load_policy_file(pol.string()).config_yaml, "embedded");
  ASSERT_EQ(c.scenario.tests.size(), scenario_env2().tests.size());
  for (std::size_t i = 0; i < c.scenario.tests.size(); ++i) {
    EXPECT_EQ(c.scenario.tests[i].name, scenario_env2().tests[i].name);
    EXPECT_EQ(c.scenario.tests[i].start, scenario_env2().tests[i].start);
    EXPECT_EQ(c.scenario.tests[i].target, scenario_env2().tests[i].target);
  }
  EXPECT_NE(scenario_env2().tests.at(0).target, scenario_env1().tests.at(0).target);
}

// models/: every manifest row's policy file is there, with its recorded size, and loads; the
// rows of models/ddpg_env1_s2.policy are reproduced by `huauv eval --policy` with the Table II
// protocol (100 trials, seeds 1000-1099), success exactly and the mean times to the manifest's
// 4 decimals.
TEST(ShippedModels, ReproduceTheirManifestRows) {
  std::ifstream in(kSrc + "/models/manifest.csv");
  ASSERT_TRUE(in) << "models/manifest.csv";
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  {
    std::stringstream ss(line);
    for (std::string f; std::getline(ss, f, ',');) header.push_back(f);
  }
  int checked = 0, rows = 0;
  while (std::getline(in, line)) {
    std::map<std::string, std::string> row;
    std::stringstream ss(line);
    for (std::size_t i = 0; i < header.size(); ++i) std::getline(ss, row[header[i]], ',');
    ++rows;
    const std::string pol = kSrc + "/" + row["policy"];
    ASSERT_TRUE(fs::exists(pol)) << pol;
    EXPECT_EQ(std::to_string(fs::file_size(pol)), row["bytes"]) << pol;
    const PolicyFile pf = load_policy_file(pol);
    EXPECT_EQ(method_name(pf.policy.method()), row["method"]);
    EXPECT_EQ(std::to_string(pf.provenance.train_seed), row["train_seed"]);
    if (row["policy"] != "models/ddpg_env1_s2.policy") continue;
    const fs::path out = tmp("shipped_" + row["test"] + ".h5");
    const CmdResult r = run("eval --policy " + pol + " --test " + row["test"] + " --trials " + row["trials"] + " --seed " +
                            row["seed"] + " --no-trajectories --out " + out.string());
    ASSERT_EQ(r.rc, 0) << r.out;
    io::H5Reader f(out.string());
    const auto success = f.read_i64("/eval/success");
    const auto t_air = f.read_f64("/eval/t_air"), t_under = f.read_f64("/eval/t_under");
    ASSERT_EQ(std::to_string(success.size()), row["trials"]);
    double ok = 0, ta = 0, tu = 0;
    for (std::size_t i = 0; i < success.size(); ++i) ok += success[i], ta += t_air[i], tu += t_under[i];
    const double n = static_cast<double>(success.size());
    EXPECT_NEAR(100.0 * ok / n, std::stod(row["success_pct"]), 0.005) << row["test"];
    EXPECT_NEAR(ta / n, std::stod(row["t_air_mean"]), 5e-5) << row["test"];
    EXPECT_NEAR(tu / n, std::stod(row["t_under_mean"]), 5e-5) << row["test"];
    ++checked;
  }
  EXPECT_EQ(checked, 2);  // air_water and water_air
  EXPECT_GE(rows, 4);
}

// Every shipped policy was trained before task.rng_streams 2: its embedded config lacks the key
// (exported before the key) or says 1 (exported after it, from an older run), reads as 1, the
// streams it was trained with, and `eval --policy` writes 1 in its eval file.
TEST(ShippedModels, ReadAsTrainedWithTheOldStreams) {
  int policies = 0;
  for (const auto& e : fs::recursive_directory_iterator(kSrc + "/models")) {
    if (e.path().extension() != ".policy") continue;
    ++policies;
    const PolicyFile pf = load_policy_file(e.path().string());
    const std::size_t key = pf.config_yaml.find("rng_streams:");
    if (key != std::string::npos) EXPECT_EQ(pf.config_yaml.substr(key, 15), "rng_streams: 1\n") << e.path();
    EXPECT_EQ(parse_stored_config(pf.config_yaml, e.path().string()).task.rng_streams, 1) << e.path();
  }
  EXPECT_GE(policies, 32);
  const fs::path out = tmp("shipped_streams.h5");
  const CmdResult r = run("eval --policy " + kSrc + "/models/ddpg_env1_s2.policy --trials 1 --no-trajectories --out " +
                          out.string());
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_EQ(parse_stored_config(io::H5Reader(out.string()).get_attr_string("/", "config"), "attr").task.rng_streams, 1);
}
