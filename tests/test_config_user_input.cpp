// What a newcomer types (issue 29): a key written twice is refused with both places, and a
// scenario file given where an experiment is expected runs as `scenario: FILE`; YAML that nests
// without end (an alias inside its own anchor) is refused by name.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "config/config.hpp"

namespace fs = std::filesystem;
using namespace huauv;

namespace {

fs::path dir() {
  const auto d = fs::temp_directory_path() / ("huauv_user_input_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}
void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

std::string error_of(const std::string& path) {
  try {
    resolve_config(path);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(DuplicateKeys, AreRefusedWithTheFileAndLineOfBoth) {
  const auto d = dir();
  const std::string f = (d / "dup.yaml").string();
  write(f, "method: sac\nagent: {tau: 0.005, tau: 0.01}\n");
  EXPECT_EQ(error_of(f), f + ":2:21: agent.tau: duplicate key, already given at " + f +
                             ":2:9 (YAML keys must be unique; remove one)");
  // Block style, a top-level key, and a key in a list item.
  write(f, "method: sac\nseed: 1\nagent:\n  gamma: 0.9\nseed: 2\n");
  EXPECT_EQ(error_of(f), f + ":5:1: seed: duplicate key, already given at " + f + ":2:1 (YAML keys must be unique; remove one)");
  write(f, "scenario: {base: env1, risers: [{x: 1, y: 1, x: 2}]}\n");
  EXPECT_NE(error_of(f).find("scenario.risers[0].x: duplicate key"), std::string::npos) << error_of(f);
  // In a base file, the base file is named; in a scenario file too.
  write(d / "base.yaml", "method: ddpg\ntrain: {episodes: 3}\ntrain: {episodes: 4}\n");
  write(f, "base: base.yaml\n");
  EXPECT_NE(error_of(f).find((d / "base.yaml").string() + ":3:1: train: duplicate key, already given at " +
                             (d / "base.yaml").string() + ":2:1"),
            std::string::npos)
      << error_of(f);
  write(d / "scen.yaml", "base: env1\nname: a\nname: b\n");
  write(f, "scenario: scen.yaml\n");
  EXPECT_NE(error_of(f).find("name: duplicate key"), std::string::npos) << error_of(f);
  // The same key in two different mappings is no duplicate.
  write(f, "agent: {tau: 0.005}\ntask: {max_steps: 5}\nmethod: sac\n");
  EXPECT_EQ(error_of(f), "");
}

TEST(ScenarioFileAsConfig, RunsAsThatScenarioWithEveryOtherKeyAtItsDefault) {
  const std::string env2 = std::string(HUAUV_SOURCE_DIR) + "/configs/scenarios/env2.yaml";
  const ResolvedConfig r = resolve_config(env2);
  EXPECT_EQ(r.cfg.scenario.name, "env2");
  EXPECT_EQ(r.cfg.scenario.risers.size(), 4u);
  EXPECT_EQ(r.cfg.method, Method::lee);
  // The same as the experiment that names it.
  const auto d = dir();
  write(d / "exp.yaml", "scenario: " + env2 + "\n");
  EXPECT_EQ(dump_config(r.cfg), dump_config(resolve_config((d / "exp.yaml").string()).cfg));
  EXPECT_EQ(dump_config(resolve_config(std::string(HUAUV_SOURCE_DIR) + "/configs/scenarios/env1.yaml").cfg),
            dump_config(parse_config("scenario: env1\n", "<s>", ".")));
  // A file mixing scenario and experiment keys is an experiment, and its scenario key unknown.
  write(d / "mixed.yaml", "method: lee\nrisers: []\n");
  EXPECT_NE(error_of((d / "mixed.yaml").string()).find("risers"), std::string::npos);
  // A bad key in the scenario file is named there.
  write(d / "bad.yaml", "base: env1\nrisers: [{x: 1, y: 1, radius: -1, z_min: 0, z_max: 1}]\n");
  EXPECT_NE(error_of((d / "bad.yaml").string()).find("radius"), std::string::npos) << error_of((d / "bad.yaml").string());
}

// Aliases are expanded by every walk over the tree: an alias inside its own anchor nests without
// end, and ran the walks out of stack (a fuzzer's find). A value 101 levels below the top is
// refused by name; at 100 it reaches the key checks.
TEST(YamlLimits, AnAliasInsideItsOwnAnchorAndDeepNestingAreRefused) {
  const auto d = dir();
  write(d / "self.yaml", "scenario: env1\nmethod: lee\nx: &a [1, *a]\n");
  EXPECT_EQ(error_of((d / "self.yaml").string()),
            (d / "self.yaml").string() + ": the YAML nests more than 100 levels deep (an alias inside its own anchor?)");
  const auto nested = [](int levels) { return std::string(levels, '[') + std::string(levels, ']'); };
  write(d / "deep.yaml", "scenario: env1\nmethod: lee\nx: " + nested(101) + "\n");
  EXPECT_NE(error_of((d / "deep.yaml").string()).find("nests more than 100 levels deep"), std::string::npos);
  write(d / "shallow.yaml", "scenario: env1\nmethod: lee\nx: " + nested(100) + "\n");
  const std::string e = error_of((d / "shallow.yaml").string());
  EXPECT_EQ(e.find("nests more than"), std::string::npos) << e;
  EXPECT_NE(e.find("shallow.yaml:3:1: x: unknown key"), std::string::npos) << e;
  try {
    resolve_config("default", {parse_set_option("seed=&a [*a]")});
    ADD_FAILURE() << "--set with an alias inside its own anchor accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "--set seed=&a [*a]: the YAML nests more than 100 levels deep (an alias inside its own anchor?)");
  }
}

// A name in a config is one line of printable UTF-8: what the dump writes reads back to it.
// Accepted: ASCII, 2-, 3- and 4-byte UTF-8. Refused by key and byte: broken and overlong UTF-8,
// a surrogate, C0 and C1 controls, DEL, YAML 1.1's line and paragraph separators (a fuzzer's
// find: a scenario name of such bytes dumped as another name).
TEST(Names, AreOneLineOfPrintableUtf8) {
  const auto d = dir();
  const std::string f = (d / "name.yaml").string();
  for (const std::string ok : {"tank", "réservoir", "水槽", "tank 🌊"}) {
    write(f, "scenario: {base: env1, name: \"" + ok + "\"}\n");
    EXPECT_EQ(resolve_config(f).cfg.scenario.name, ok);
  }
  const std::pair<std::string, std::string> bad[] = {
      {"a\xFD", "not UTF-8 (byte 0xFD at 1)"},         {"\xC3", "not UTF-8 (byte 0xC3 at 0)"},
      {"\xC0\xAF", "not UTF-8 (byte 0xC0 at 0)"},      {"x\xED\xA0\x80", "not UTF-8 (byte 0xED at 1)"},
      {"a\\tb", "(U+0009 at byte 1)"},                  {"a\\rb", "(U+000D at byte 1)"},
      {"a\\x7Fb", "(U+007F at byte 1)"},                {"a\xC2\x85", "(U+0085 at byte 1)"},
      {"a\xE2\x80\xA8", "(U+2028 at byte 1)"},          {"\\0", "(U+0000 at byte 0)"}};
  for (const auto& [name, why] : bad) {
    write(f, "scenario: {base: env1, name: \"" + name + "\"}\n");
    const std::string e = error_of(f);
    EXPECT_NE(e.find("scenario.name: expected one line of printable UTF-8 text, got "), std::string::npos) << e;
    EXPECT_NE(e.find(why), std::string::npos) << name << ": " << e;
  }
  write(f, "scenario: {base: env1, tests: {\"a\\nb\": {start: [0, 0, 2.5], target: [2, 3, -1]}}}\n");
  EXPECT_NE(error_of(f).find("a test name must be one line of printable UTF-8 text, got a control character"),
            std::string::npos)
      << error_of(f);
}
