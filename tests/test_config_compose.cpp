// Config composition (docs/configs.md): `base:` files, --set overrides, where each key came
// from, the per-method defaults resolved at load time, and the scenarios' named tests.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "config/config.hpp"

namespace fs = std::filesystem;
using namespace huauv;

namespace {

fs::path dir() {
  const auto d = fs::temp_directory_path() / ("huauv_compose_" + std::to_string(::getpid()));
  fs::create_directories(d / "agents");
  fs::create_directories(d / "exp" / "sub");
  return d;
}
void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

std::string error_of(const std::string& path, const std::vector<std::string>& sets = {}) {
  try {
    std::vector<ConfigOverride> ov;
    for (const auto& s : sets) ov.push_back(parse_set_option(s));
    resolve_config(path, ov);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

std::string source_of(const ResolvedConfig& r, const std::string& key_value) {
  for (const auto& [kv, who] : r.sources)
    if (kv == key_value) return who;
  return "(no such key: " + key_value + ")";
}

}  // namespace

TEST(Compose, BasesMergeInOrderLaterWinsMappingsKeyByKeyListsWhole) {
  const auto d = dir();
  write(d / "agents" / "a.yaml", "method: ddpg\nagent: {tau: 0.002, actor_hidden: [8, 8], gamma: 0.9}\ntask: {max_steps: 7}\n");
  write(d / "agents" / "b.yaml", "agent: {tau: 0.003}\n");
  write(d / "exp" / "e.yaml", "base: [../agents/a.yaml, ../agents/b.yaml]\nagent: {actor_hidden: [5], batch_size: 4}\n");
  const ExperimentConfig c = load_config((d / "exp" / "e.yaml").string());
  EXPECT_EQ(c.method, Method::ddpg);                  // a
  EXPECT_DOUBLE_EQ(*c.agent.tau, 0.003);              // b over a
  EXPECT_DOUBLE_EQ(c.agent.gamma, 0.9);               // a, kept beside b's tau
  EXPECT_EQ(c.agent.actor_hidden, std::vector<int>{5});  // the file over its bases, the list whole
  EXPECT_EQ(c.agent.batch_size, 4);
  EXPECT_EQ(c.task.max_steps, 7);
  // A single base, relative to the including file, which is itself a base.
  write(d / "exp" / "sub" / "f.yaml", "base: ../e.yaml\ntask: {max_steps: 9}\n");
  const ExperimentConfig f = load_config((d / "exp" / "sub" / "f.yaml").string());
  EXPECT_DOUBLE_EQ(*f.agent.tau, 0.003);
  EXPECT_EQ(f.task.max_steps, 9);
}

TEST(Compose, CyclesMissingBasesAndUnknownKeysNameTheChain) {
  const auto d = dir();
  const std::string a = (d / "exp" / "cyc_a.yaml").string(), b = (d / "exp" / "cyc_b.yaml").string();
  write(a, "base: cyc_b.yaml\nmethod: lee\n");
  write(b, "base: cyc_a.yaml\n");
  std::string e = error_of(a);
  EXPECT_NE(e.find(a + " includes " + b + ":1:7: base: cycle"), std::string::npos) << e;
  write(d / "exp" / "self.yaml", "base: self.yaml\n");
  EXPECT_NE(error_of((d / "exp" / "self.yaml").string()).find("base: cycle"), std::string::npos);

  write(d / "agents" / "b.yaml", "agent: {tau: 0.003}\n");
  write(d / "exp" / "missing.yaml", "method: lee\nbase: [../agents/b.yaml, nope.yaml]\n");
  e = error_of((d / "exp" / "missing.yaml").string());
  EXPECT_NE(e.find("missing.yaml:2:26: base: 'nope.yaml' not found (looked for " + (d / "exp" / "nope.yaml").string()),
            std::string::npos)
      << e;

  write(d / "agents" / "typo.yaml", "agent:\n  taux: 0.1\n");
  write(d / "exp" / "uses_typo.yaml", "base: ../agents/typo.yaml\nmethod: sac\n");
  e = error_of((d / "exp" / "uses_typo.yaml").string());
  EXPECT_NE(e.find("uses_typo.yaml includes " + (d / "agents" / "typo.yaml").string() +
                   ":2:3: agent.taux: unknown key (did you mean 'tau'?)"),
            std::string::npos)
      << e;
  // A bad value in a base: the chain and the base's line.
  write(d / "agents" / "bad.yaml", "method: sac\nagent:\n  tau: 2\n");
  write(d / "exp" / "uses_bad.yaml", "base: ../agents/bad.yaml\n");
  e = error_of((d / "exp" / "uses_bad.yaml").string());
  EXPECT_NE(e.find("includes " + (d / "agents" / "bad.yaml").string() + ":3:8: agent.tau: must be in [0, 1], got 2"),
            std::string::npos)
      << e;
  write(d / "exp" / "base_map.yaml", "base: {a: 1}\n");
  EXPECT_NE(error_of((d / "exp" / "base_map.yaml").string()).find("base: expected a file or a list of files"),
            std::string::npos);
}

TEST(Compose, SetIsYamlCheckedAsInAFileAndNamesTheOption) {
  const auto d = dir();
  write(d / "exp" / "s.yaml", "method: sac\n");
  const std::string s = (d / "exp" / "s.yaml").string();
  const ResolvedConfig r = resolve_config(
      s, {parse_set_option("agent.tau=0.02"), parse_set_option("agent.actor_hidden=[3, 4]"),
          parse_set_option("scenario=env2"), parse_set_option("wind.enabled=false"), parse_set_option("seed=7")});
  EXPECT_DOUBLE_EQ(*r.cfg.agent.tau, 0.02);
  EXPECT_EQ(r.cfg.agent.actor_hidden, (std::vector<int>{3, 4}));
  EXPECT_EQ(r.cfg.scenario.risers.size(), 4u);
  EXPECT_FALSE(r.cfg.wind.enabled);
  EXPECT_EQ(r.cfg.seed, 7u);
  // Later overrides win over earlier ones.
  EXPECT_DOUBLE_EQ(*resolve_config(s, {parse_set_option("agent.tau=0.02"), parse_set_option("agent.tau=0.04")}).cfg.agent.tau, 0.04);

  // The same bad value gives the same reason in a file and on the command line.
  write(d / "exp" / "abc.yaml", "method: sac\nagent: {tau: abc}\n");
  const std::string in_file = error_of((d / "exp" / "abc.yaml").string());
  const std::string in_set = error_of(s, {"agent.tau=abc"});
  EXPECT_NE(in_file.find(":2:14: agent.tau: expected a number, got 'abc'"), std::string::npos) << in_file;
  EXPECT_EQ(in_set, "--set agent.tau=abc: agent.tau: expected a number, got 'abc'");
  EXPECT_EQ(error_of(s, {"agent.taux=1"}), "--set agent.taux=1: agent.taux: unknown key (did you mean 'tau'?)");
  EXPECT_NE(error_of(s, {"wind.enabled=maybe"}).find("--set wind.enabled=maybe: wind.enabled: expected true or false"),
            std::string::npos);
  EXPECT_NE(error_of(s, {"scenario.start=[0, 0, 9]"}).find("--set scenario.start=[0, 0, 9]: scenario.start: z = 9 is outside"),
            std::string::npos);
  EXPECT_NE(error_of(s, {"agent.tau=[1"}).find("--set agent.tau=[1: agent.tau: cannot read the value as YAML"),
            std::string::npos);
  // Malformed --set arguments.
  for (const char* bad : {"agent.tau", "=3", "agent..tau=1", "Agent.tau=1", "agent.tau.=1"}) {
    try {
      parse_set_option(bad);
      ADD_FAILURE() << bad;
    } catch (const ConfigError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(std::string("--set ") + bad + ": ", 0), 0u) << e.what();
    }
  }
}

TEST(Compose, SourcesNameTheFileTheOptionOrTheDefault) {
  const auto d = dir();
  write(d / "agents" / "src.yaml", "method: sac\nagent: {gamma: 0.95}\n");
  write(d / "exp" / "src.yaml", "base: ../agents/src.yaml\nscenario: env2\ntask: {max_steps: 11}\n");
  const ResolvedConfig r = resolve_config((d / "exp" / "src.yaml").string(), {parse_set_option("agent.batch_size=8")});
  EXPECT_EQ(source_of(r, "agent.gamma: 0.95"), (d / "agents" / "src.yaml").string());
  EXPECT_EQ(source_of(r, "task.max_steps: 11"), (d / "exp" / "src.yaml").string());
  EXPECT_EQ(source_of(r, "agent.batch_size: 8"), "--set agent.batch_size=8");
  EXPECT_EQ(source_of(r, "agent.buffer_size: 50000"), "default");
  EXPECT_EQ(source_of(r, "agent.tau: 0.01"), "default for method sac");
  EXPECT_EQ(source_of(r, "scenario.name: env2"), "configs/scenarios/env2.yaml (built in)");
  EXPECT_EQ(source_of(r, "scenario.risers: [{x: 2.0, y: 2.0, radius: 0.6, z_min: -1.4, z_max: 5.4}, "
                         "{x: -2.0, y: -2.0, radius: 0.6, z_min: -1.4, z_max: 5.4}, "
                         "{x: 2.0, y: -2.0, radius: 0.6, z_min: -1.4, z_max: 5.4}, "
                         "{x: -2.0, y: 2.0, radius: 0.6, z_min: -1.4, z_max: 5.4}]"),
            "configs/scenarios/env2.yaml (built in)");
  // One line per key of the resolved config, in its order, each with a source.
  std::size_t pos = 0, found = 0;
  const std::string dumped = dump_config(r.cfg);
  for (const auto& [kv, who] : r.sources) {
    EXPECT_FALSE(who.empty()) << kv;
    const std::string leaf = kv.substr(kv.rfind('.', kv.find(':')) + 1, kv.find(':') - kv.rfind('.', kv.find(':')) - 1);
    const auto at = dumped.find(leaf + ":", pos);
    if (at != std::string::npos) pos = at, ++found;
  }
  EXPECT_EQ(found, r.sources.size());
  EXPECT_GT(r.sources.size(), 100u);
}

// docs/model.md §6: DDPG tau 0.001 and Huber (the authors' code), SAC and TD3 tau 0.01 and MSE.
TEST(Compose, MethodDefaultsAreResolvedAndSentinelsOnlyReadFromStoredConfigs) {
  const ExperimentConfig sac = parse_config("method: sac\n", "t.yaml");
  EXPECT_DOUBLE_EQ(*sac.agent.tau, 0.01);
  EXPECT_EQ(*sac.agent.critic_loss, CriticLoss::mse);
  const ExperimentConfig ddpg = parse_config("method: ddpg\n", "t.yaml");
  EXPECT_DOUBLE_EQ(*ddpg.agent.tau, 0.001);
  EXPECT_EQ(*ddpg.agent.critic_loss, CriticLoss::huber);
  EXPECT_EQ(*parse_config("method: td3\n", "t.yaml").agent.critic_loss, CriticLoss::mse);
  const std::string dumped = dump_config(sac);
  EXPECT_NE(dumped.find("  tau: 0.01\n"), std::string::npos);
  EXPECT_NE(dumped.find("  critic_loss: mse\n"), std::string::npos);
  EXPECT_EQ(dumped.find("auto"), std::string::npos);
  // The default follows the method that is finally set, by whichever layer.
  const auto d = dir();
  write(d / "exp" / "m.yaml", "method: sac\n");
  EXPECT_DOUBLE_EQ(*resolve_config((d / "exp" / "m.yaml").string(), {parse_set_option("method=ddpg")}).cfg.agent.tau, 0.001);
  // The sentinels of older binaries: refused in a config, read as the default from a stored one.
  std::string e;
  try {
    parse_config("method: sac\nagent: {tau: -1}\n", "t.yaml");
  } catch (const ConfigError& x) {
    e = x.what();
  }
  EXPECT_NE(e.find("agent.tau: must be in [0, 1], got -1 (leave agent.tau out for the method's default)"), std::string::npos) << e;
  e.clear();
  try {
    parse_config("method: sac\nagent: {critic_loss: auto}\n", "t.yaml");
  } catch (const ConfigError& x) {
    e = x.what();
  }
  EXPECT_NE(e.find("agent.critic_loss: must be one of huber, mse, got 'auto'"), std::string::npos) << e;
  const ExperimentConfig old = parse_stored_config("method: sac\nagent: {tau: -1.0, critic_loss: auto}\n", "attr");
  EXPECT_DOUBLE_EQ(*old.agent.tau, 0.01);
  EXPECT_EQ(*old.agent.critic_loss, CriticLoss::mse);
  // Written before task.rng_streams too: the old streams (test_config_schema.cpp, StoredConfig).
  EXPECT_EQ(old.task.rng_streams, 1);
  ExperimentConfig same_streams = old;
  same_streams.task.rng_streams = 2;
  EXPECT_EQ(dump_config(same_streams), dumped);
}

// Table II (docs/model.md §5): env 1 flies between (0, 0, 2.5) in air and (2, 3, -1) under water, env 2
// between (0, 0, 2.5) and (3.6, -2.4, -1).
TEST(Compose, NamedTestsSetStartAndTargetUnlessALaterLayerDoes) {
  const Scenario e1 = scenario_env1(), e2 = scenario_env2();
  ASSERT_EQ(e1.tests.size(), 2u);
  EXPECT_EQ(e1.tests[0].name, "air_water");
  EXPECT_EQ(e1.tests[0].start, (Vec3d{0.0, 0.0, 2.5}));
  EXPECT_EQ(e1.tests[0].target, (Vec3d{2.0, 3.0, -1.0}));
  EXPECT_EQ(e1.tests[1].start, e1.tests[0].target);
  EXPECT_EQ(e1.tests[1].target, e1.tests[0].start);
  EXPECT_EQ(e1.test, "air_water");
  EXPECT_EQ(e1.start, e1.tests[0].start);
  EXPECT_TRUE(e1.risers.empty());
  ASSERT_EQ(e2.risers.size(), 4u);
  EXPECT_EQ(e2.tests[0].start, (Vec3d{0.0, 0.0, 2.5}));
  EXPECT_EQ(e2.tests[0].target, (Vec3d{3.6, -2.4, -1.0}));
  EXPECT_EQ(e2.tests[1].start, (Vec3d{3.6, -2.4, -1.0}));
  EXPECT_EQ(e2.target, (Vec3d{3.6, -2.4, -1.0}));

  const ExperimentConfig w = parse_config("scenario: {base: env2, test: water_air}\n", "t.yaml");
  EXPECT_EQ(w.scenario.start, (Vec3d{3.6, -2.4, -1.0}));
  EXPECT_EQ(w.scenario.target, (Vec3d{0.0, 0.0, 2.5}));
  EXPECT_EQ(w.scenario.test, "water_air");
  // A later start replaces the test's start only; the poses are then no named test's.
  const ExperimentConfig moved = parse_config("scenario: {base: env1, start: [1.0, 1.0, 1.0]}\n", "t.yaml");
  EXPECT_EQ(moved.scenario.start, (Vec3d{1.0, 1.0, 1.0}));
  EXPECT_EQ(moved.scenario.target, (Vec3d{2.0, 3.0, -1.0}));
  EXPECT_EQ(moved.scenario.test, "");
  // A later test replaces earlier poses; poses equal to a test's take its name.
  const auto d = dir();
  write(d / "exp" / "t.yaml", "scenario: {base: env1, start: [1.0, 1.0, 1.0]}\n");
  const ExperimentConfig back =
      resolve_config((d / "exp" / "t.yaml").string(), {parse_set_option("scenario.test=water_air")}).cfg;
  EXPECT_EQ(back.scenario.start, (Vec3d{2.0, 3.0, -1.0}));
  EXPECT_EQ(parse_config("scenario: {base: env1, start: [2, 3, -1], target: [0, 0, 2.5]}\n", "t.yaml").scenario.test,
            "water_air");
  // The resolved config reads back to itself, tests included.
  EXPECT_EQ(dump_config(parse_config(dump_config(w), "dump")), dump_config(w));
  // Unknown names list the scenario's tests; tests' poses are checked like start and target.
  std::string e = error_of((d / "exp" / "t.yaml").string(), {"scenario.test=up"});
  EXPECT_EQ(e, "--set scenario.test=up: scenario.test: unknown test 'up'; scenario env1 has air_water, water_air");
  write(d / "exp" / "badtest.yaml", "scenario:\n  tests:\n    deep: {start: [0, 0, 1], target: [0, 0, -3]}\n");
  e = error_of((d / "exp" / "badtest.yaml").string());
  EXPECT_NE(e.find("badtest.yaml:3:30: scenario.tests.deep.target: z = -3 is outside the tank"), std::string::npos) << e;
  write(d / "exp" / "half.yaml", "scenario:\n  tests:\n    half: {start: [0, 0, 1]}\n");
  EXPECT_NE(error_of((d / "exp" / "half.yaml").string()).find("scenario.tests.half: needs both start and target"),
            std::string::npos);
}

TEST(Compose, AScenarioReferenceReplacesTheScenarioAMappingChangesIt) {
  const auto d = dir();
  write(d / "agents" / "in_env2.yaml", "scenario: env2\nmethod: lee\n");
  write(d / "exp" / "noriser.yaml", "base: ../agents/in_env2.yaml\nscenario: {risers: []}\n");
  write(d / "exp" / "back1.yaml", "base: ../agents/in_env2.yaml\nscenario: env1\n");
  const ExperimentConfig n = load_config((d / "exp" / "noriser.yaml").string());
  EXPECT_EQ(n.scenario.name, "env2");
  EXPECT_TRUE(n.scenario.risers.empty());
  EXPECT_EQ(n.scenario.target, (Vec3d{3.6, -2.4, -1.0}));
  const ExperimentConfig b = load_config((d / "exp" / "back1.yaml").string());
  EXPECT_EQ(b.scenario.name, "env1");
  EXPECT_TRUE(b.scenario.risers.empty());
  EXPECT_EQ(b.scenario.target, (Vec3d{2.0, 3.0, -1.0}));
  // A scenario file without tests must give start and target.
  write(d / "exp" / "bare_scn.yaml", "name: bare\n");
  write(d / "exp" / "bare.yaml", "scenario: bare_scn.yaml\n");
  const std::string e = error_of((d / "exp" / "bare.yaml").string());
  EXPECT_NE(e.find("scenario.start: not set"), std::string::npos) << e;
}

TEST(Compose, OldFlatConfigPathsPointToTheirReplacement) {
  const auto d = dir();
  fs::create_directories(d / "configs");
  std::string e = error_of((d / "configs" / "sac_r025_huber_env2.yaml").string());
  EXPECT_NE(e.find("config file not found; configs/ was reorganised by purpose: configs/sac_r025_huber_env2.yaml is now "
                   "configs/experiments/table2/sac_env2.yaml (docs/configs.md)"),
            std::string::npos)
      << e;
  e = error_of((d / "configs" / "whatever.yaml").string());
  EXPECT_NE(e.find("docs/configs.md"), std::string::npos) << e;
  EXPECT_EQ(error_of((d / "elsewhere.yaml").string()), (d / "elsewhere.yaml").string() + ": config file not found");
}

// A stored config (a run's config.yaml, a policy's embedded config) holds the whole scenario:
// its tests are exactly those it lists, not those merged over env 1's (a fuzzer's find).
TEST(Compose, AStoredScenarioHasExactlyItsOwnTests) {
  const auto d = dir();
  write(d / "exp" / "one_scn.yaml", "name: one\ntests:\n  only: {start: [0, 0, 2.5], target: [2, 3, -1]}\ntest: only\n");
  write(d / "exp" / "one.yaml", "scenario: one_scn.yaml\nmethod: lee\n");
  const ExperimentConfig c = load_config((d / "exp" / "one.yaml").string());
  ASSERT_EQ(c.scenario.tests.size(), 1u);
  const std::string dumped = dump_config(c);
  const ExperimentConfig back = parse_stored_config(dumped, "stored.yaml");
  ASSERT_EQ(back.scenario.tests.size(), 1u);
  EXPECT_EQ(back.scenario.tests[0].name, "only");
  EXPECT_EQ(dump_config(back), dumped);
  // So a test the scenario lacks is refused, as it is for the config the run was given.
  try {
    resolve_stored_config(dumped, "stored.yaml", {parse_set_option("scenario.test=water_air")});
    ADD_FAILURE() << "env 1's water_air accepted in scenario one";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "--set scenario.test=water_air: scenario.test: unknown test 'water_air'; scenario one has only");
  }
  // env 2's tests, merged over env 1's when composed, are stored and read back as env 2's.
  const ExperimentConfig e2 = parse_config("scenario: {base: env2, test: water_air}\nmethod: lee\n", "t.yaml");
  const ExperimentConfig e2_back = parse_stored_config(dump_config(e2), "stored.yaml");
  ASSERT_EQ(e2_back.scenario.tests.size(), 2u);
  EXPECT_EQ(e2_back.scenario.tests[1].start, (Vec3d{3.6, -2.4, -1.0}));
  EXPECT_EQ(dump_config(e2_back), dump_config(e2));
}
