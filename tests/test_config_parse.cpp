#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "config/config.hpp"

using namespace huauv;

namespace {
std::string error_of(const std::string& yaml) {
  try {
    parse_config(yaml, "test.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}
std::filesystem::path tmpdir() {
  auto d = std::filesystem::temp_directory_path() / ("huauv_cfg_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d;
}
}  // namespace

TEST(Config, TwoLineConfigIsCompleteWithSpecDefaults) {
  const auto c = parse_config("scenario: env1\nmethod: lee\n", "t.yaml");
  EXPECT_EQ(c.method, Method::lee);
  EXPECT_DOUBLE_EQ(c.vehicle.mass, 2.079);            // docs/model.md §2
  EXPECT_DOUBLE_EQ(c.vehicle.force_constant, 8.54858e-6);
  EXPECT_DOUBLE_EQ(c.medium.fluid_density, 1028.0);
  EXPECT_DOUBLE_EQ(c.lee.velocity_gain[2], 4.7);      // docs/model.md §4
  EXPECT_DOUBLE_EQ(c.scenario.floor_z, -1.4);         // docs/model.md §1
  EXPECT_TRUE(c.scenario.risers.empty());
  EXPECT_EQ(c.sensor.beams, 20);
  EXPECT_EQ(c.task.max_steps, 500);
  const auto c2 = parse_config("scenario: env2\nmethod: sac\n", "t.yaml");
  ASSERT_EQ(c2.scenario.risers.size(), 4u);
  EXPECT_DOUBLE_EQ(c2.scenario.risers[0].radius, 0.6);
  EXPECT_EQ(c2.method, Method::sac);
}

TEST(Config, DumpParsesBackToTheSameConfig) {
  auto c = parse_config("scenario: {base: env2, target: [3.0, -3.0, -0.5]}\nmethod: td3\nagent: {actor_hidden: [64, 32]}\n", "t.yaml");
  const std::string d1 = dump_config(c);
  const std::string d2 = dump_config(parse_config(d1, "dump.yaml"));
  EXPECT_EQ(d1, d2);
  EXPECT_NE(d1.find("actor_hidden: [64, 32]"), std::string::npos);
  EXPECT_NE(d1.find("target: [3.0, -3.0, -0.5]"), std::string::npos);
}

TEST(Config, ScenarioOverridesAndFiles) {
  auto dir = tmpdir();
  {
    std::ofstream f(dir / "tank.yaml");
    f << "base: env2\nrisers:\n  - {x: 1.0, y: 1.0, radius: 0.3}\nstart: [0, 0, 1.0]\n";
  }
  {
    std::ofstream f(dir / "exp.yaml");
    f << "scenario: {base: tank.yaml, target: [3, 3, -1]}\nmethod: lee\n";
  }
  const auto c = load_config((dir / "exp.yaml").string());
  ASSERT_EQ(c.scenario.risers.size(), 1u);
  EXPECT_DOUBLE_EQ(c.scenario.risers[0].radius, 0.3);
  EXPECT_DOUBLE_EQ(c.scenario.risers[0].z_min, -1.4);
  EXPECT_DOUBLE_EQ(c.scenario.start[2], 1.0);
  EXPECT_DOUBLE_EQ(c.scenario.target[0], 3.0);
  EXPECT_EQ(c.scenario.name, "tank");
}

TEST(Config, UnknownKeyNamesKeyLineAndSuggestion) {
  const std::string e = error_of("scenario: env1\nmethod: lee\nvehicle:\n  mas: 2.0\n");
  EXPECT_NE(e.find("test.yaml:4:3"), std::string::npos) << e;
  EXPECT_NE(e.find("vehicle.mas"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'mass'"), std::string::npos) << e;
  EXPECT_NE(error_of("scenario: env1\nmethd: lee\n").find("test.yaml:2:1: methd: unknown key"), std::string::npos);
}

TEST(Config, WrongTypesAreRejected) {
  std::string e = error_of("method: lee\nvehicle: {mass: heavy}\n");
  EXPECT_NE(e.find("vehicle.mass: expected a number, got 'heavy'"), std::string::npos) << e;
  e = error_of("method: lee\nvehicle: {inertia: [1, 2]}\n");
  EXPECT_NE(e.find("vehicle.inertia: expected a list of 3 numbers"), std::string::npos) << e;
  e = error_of("method: lee\ntask: {max_steps: 2.5}\n");
  EXPECT_NE(e.find("task.max_steps: expected an integer"), std::string::npos) << e;
  e = error_of("method: lee\nlee: {reference_speed: -0.5}\n");
  EXPECT_NE(e.find("reference_speed"), std::string::npos) << e;
  e = error_of("method: lee\nwind: {enabled: maybe}\n");
  EXPECT_NE(e.find("wind.enabled: expected true or false"), std::string::npos) << e;
  e = error_of("method: dqn\n");
  EXPECT_NE(e.find("test.yaml:1:9: method: must be one of lee, ddpg, sac, td3, got 'dqn'"), std::string::npos) << e;
  e = error_of("method: lee\nwind: 3\n");
  EXPECT_NE(e.find("wind: expected a mapping"), std::string::npos) << e;
  e = error_of("method: lee\nseed: -4\n");
  EXPECT_NE(e.find("seed: expected a non-negative integer"), std::string::npos) << e;
}

TEST(Config, OutOfRangeAndNonFiniteNumbersAreRejected) {
  std::string e = error_of("method: lee\nvehicle: {mass: -1}\n");
  EXPECT_NE(e.find("test.yaml:2:17: vehicle.mass: must be > 0, got -1"), std::string::npos) << e;
  e = error_of("method: lee\nmedium: {volume: .nan}\n");
  EXPECT_NE(e.find("medium.volume: must be finite"), std::string::npos) << e;
  e = error_of("method: lee\nsim: {physics_dt: .inf}\n");
  EXPECT_NE(e.find("sim.physics_dt: must be finite"), std::string::npos) << e;
  e = error_of("method: lee\nsim: {physics_dt: 0.02}\n");
  EXPECT_NE(e.find("sim.physics_dt: must be in (0, 0.01]"), std::string::npos) << e;
  e = error_of("method: lee\nsim: {physics_dt: 0.003}\n");
  EXPECT_NE(e.find("sim.physics_dt: must divide sim.control_dt"), std::string::npos) << e;
  EXPECT_EQ(error_of("method: lee\nsim: {physics_dt: 0.0025}\n"), "");
}

TEST(Config, PosesOutsideTheTankOrInsideARiserAreRejected) {
  std::string e = error_of("scenario: {base: env1, start: [5.2, 0, 2.5]}\nmethod: lee\n");
  EXPECT_NE(e.find("test.yaml:1:24: scenario.start"), std::string::npos) << e;
  EXPECT_NE(e.find("outside the tank"), std::string::npos) << e;
  e = error_of("scenario: {base: env1, target: [1, 1, -1.5]}\nmethod: lee\n");
  EXPECT_NE(e.find("scenario.target: z = -1.5 is outside the tank"), std::string::npos) << e;
  // (2.2, 2.2) is 0.28 m from the riser axis at (2, 2), inside its 0.6 m radius.
  e = error_of("scenario:\n  base: env2\n  target: [2.2, 2.2, -1.0]\nmethod: lee\n");
  EXPECT_NE(e.find("test.yaml:3:3: scenario.target"), std::string::npos) << e;
  EXPECT_NE(e.find("inside riser 0 at (2, 2)"), std::string::npos) << e;
  // The same point is fine in env 1 (no risers).
  EXPECT_EQ(error_of("scenario: {base: env1, target: [2.2, 2.2, -1.0]}\nmethod: lee\n"), "");
}

TEST(Config, MissingEmptyAndMalformedFiles) {
  auto dir = tmpdir();
  try {
    load_config((dir / "nope.yaml").string());
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("nope.yaml: config file not found"), std::string::npos) << e.what();
  }
  {
    std::ofstream f(dir / "empty.yaml");
    f << "# nothing\n\n";
  }
  try {
    load_config((dir / "empty.yaml").string());
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("empty.yaml: config file is empty"), std::string::npos) << e.what();
  }
  const std::string e = error_of("method: lee\nvehicle: {mass: [1\n");
  EXPECT_NE(e.find("YAML syntax error"), std::string::npos) << e;
  EXPECT_NE(error_of("scenario: env9\nmethod: lee\n").find("scenario: 'env9' is not env1, env2 or an existing scenario file"),
            std::string::npos);
}

TEST(Config, EmbeddedDefaultParses) {
  const auto c = parse_config(kDefaultConfigYaml, "<default>");
  EXPECT_EQ(c.method, Method::lee);
  EXPECT_EQ(c.scenario.name, "env1");
}
