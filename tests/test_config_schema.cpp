// The schema's key tags (config.hpp KeyTag) against the four lists they replace, as those lists
// stood before (train.cpp's resume identity, report_read.cpp's replicate and method-unused keys,
// policy_file.cpp's interface keys, and the compute section that dump_config leaves out); key
// values and differences; stored configs read with keys dropped; the method names.
#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

#include "config/config.hpp"

using namespace huauv;

namespace {

const std::string kSrc = HUAUV_SOURCE_DIR;

// Every key path of a config, with paths below keys and unknown ones a reader may meet.
std::vector<std::string> all_paths() {
  std::vector<std::string> out;
  for (const KeyValue& kv : key_values(ExperimentConfig{})) out.push_back(kv.key);
  for (const char* extra : {"compute", "agent", "train", "agent.her", "scenario.tests.air_water.start",
                            "scenario.risers[0].x", "agent.future_key", "compute.future_key", "train.future_key",
                            "future_section.key", "future_top"})
    out.push_back(extra);
  return out;
}

// report_read.cpp before the tags.
bool old_per_replicate_key(const std::string& k) {
  static const std::set<std::string> keys = {"seed",          "scenario.start", "scenario.target",
                                             "scenario.test", "eval.trials",    "train.keep_checkpoints_every",
                                             "train.log_steps"};
  return keys.count(k) || k == "compute" || k.rfind("compute.", 0) == 0;
}
bool old_unused_by_method(const std::string& k, const std::string& method) {
  const auto in = [&](const std::string& s) { return k == s || k.rfind(s + ".", 0) == 0; };
  // task.rng_streams came after the tags: the training's goal streams, which no evaluation reads.
  if (method == "lee") return in("agent") || in("train") || k == "task.rng_streams";
  return k == "lee.reference_speed";
}

// train.cpp's config_identity before the tags.
std::string old_identity(const ExperimentConfig& cfg) {
  ExperimentConfig c = cfg;
  c.train.episodes = 0;
  c.train.keep_checkpoints_every = 0;
  c.scenario.tests.clear();
  c.scenario.test.clear();
  c.lee.reference_speed = 0.0;
  return dump_config(c);
}

}  // namespace

TEST(KeyTags, ReportKeysAreTheListsTheReportHad) {
  for (const std::string& k : all_paths()) {
    EXPECT_EQ((key_tags(k) & (kTagReplicate | kTagOutput | kTagCompute)) != 0, old_per_replicate_key(k)) << k;
    EXPECT_EQ((key_tags(k) & kTagLearnerOnly) != 0, old_unused_by_method(k, "lee")) << k;
    EXPECT_EQ((key_tags(k) & kTagLeeOnly) != 0, old_unused_by_method(k, "ddpg")) << k;
  }
  EXPECT_EQ(key_tags("agent.her.k"), kTagLearnerOnly);  // from its section
  EXPECT_EQ(key_tags("future_top"), 0u);
}

TEST(KeyTags, InterfaceKeysAreThePolicyFormatsList) {
  const std::vector<std::string> keys = keys_tagged(kTagInterface);
  // docs/policy_format.md, "a CONFIG that disagrees".
  const std::set<std::string> documented = {
      "method",           "agent.actor_hidden", "sensor.beams",           "sensor.fov_min_deg", "sensor.fov_max_deg",
      "sensor.range_min", "sensor.range_max",   "sensor.range_max_water", "sensor.no_return",   "task.step_duration",
      "task.v_max",       "task.vz_max",        "task.yaw_max",           "task.observe_depth", "task.observe_velocity"};
  EXPECT_EQ(std::set<std::string>(keys.begin(), keys.end()), documented);
  EXPECT_EQ(keys.size(), documented.size());
  EXPECT_EQ(keys_tagged(kTagCompute), std::vector<std::string>{"compute"});  // one section
}

TEST(KeyTags, ZeroedIdentityIsByteForByteTheOldOne) {
  std::vector<ExperimentConfig> configs = {ExperimentConfig{}, resolve_config("default").cfg,
                                           resolve_config("quick").cfg};
  for (const char* f : {"table2/ddpg_env1.yaml", "table2/sac_env2.yaml", "table2/lee_env2_water_air.yaml"})
    configs.push_back(load_config(kSrc + "/configs/experiments/" + f));
  configs.back().train.keep_checkpoints_every = 20;
  configs.back().lee.reference_speed = 0.5;
  for (const ExperimentConfig& c : configs) {
    const std::string zeroed = dump_config(zero_tagged(c, kTagResumable | kTagLabel | kTagLeeOnly));
    EXPECT_EQ(zeroed, old_identity(c));
    EXPECT_EQ(zeroed.find("compute"), std::string::npos);
  }
}

TEST(KeyValues, DifferencesAreKeyByKey) {
  const ExperimentConfig a = parse_config("scenario: env2\nmethod: ddpg\n", "a.yaml");
  EXPECT_TRUE(config_differences(a, a, 0).empty());
  ExperimentConfig b = a;
  b.agent.tau = 0.005;  // ddpg's default is 0.001 (params.hpp default_tau)
  b.lee.reference_speed = 0.0;
  b.compute.threads = 4;
  std::vector<KeyDifference> d = config_differences(a, b, 0);
  ASSERT_EQ(d.size(), 3u);
  EXPECT_EQ(d[0].key, "lee.reference_speed");
  EXPECT_EQ(d[0].a, "0.25");
  EXPECT_EQ(d[0].b, "0");
  EXPECT_EQ(d[1].key, "agent.tau");
  EXPECT_EQ(d[1].a, "0.001");
  EXPECT_EQ(d[1].b, "0.005");
  EXPECT_EQ(d[2].key, "compute.threads");
  d = config_differences(a, b, kTagLeeOnly | kTagCompute);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].key, "agent.tau");
  // Lists and named tests are one value each.
  b = a;
  b.scenario.risers[3].radius = 0.5;
  d = config_differences(a, b, 0);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].key, "scenario.risers");
  EXPECT_NE(d[0].b.find("{x: -2, y: 2, radius: 0.5, z_min: -1.4, z_max: 5.4}"), std::string::npos) << d[0].b;
}

// A checkpoint identity holds train.episodes 0, below the key's minimum: read whole it is
// refused, read with the resumable keys dropped it takes the default.
TEST(StoredConfig, DroppedKeysReadAsAbsent) {
  ExperimentConfig c = parse_config("scenario: env1\nmethod: sac\ntrain: {episodes: 7}\n", "t.yaml");
  c.train.episodes = 0;
  const std::string identity = dump_config(c);
  try {
    parse_stored_config(identity, "checkpoint config");
    FAIL() << "episodes 0 read";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("train.episodes: must be in [1, 100000000], got 0"), std::string::npos)
        << e.what();
  }
  const ExperimentConfig back = parse_stored_config(identity, "checkpoint config", kTagResumable);
  EXPECT_EQ(back.train.episodes, TrainParams{}.episodes);
  EXPECT_TRUE(config_differences(back, c, kTagResumable).empty());
}

// task.rng_streams came after every run in models/ and results/: a stored config without it (any
// file an older binary wrote) reads as 1, the streams those runs drew; a new config is 2.
TEST(StoredConfig, WithoutRngStreamsReadsAsTheOldStreams) {
  const ExperimentConfig c = parse_config("scenario: env1\nmethod: ddpg\n", "t.yaml");
  EXPECT_EQ(c.task.rng_streams, 2);
  const std::string now = dump_config(c), line = "  rng_streams: 2\n";
  ASSERT_NE(now.find(line), std::string::npos) << now;
  std::string before = now;
  before.erase(before.find(line), line.size());
  EXPECT_EQ(parse_stored_config(now, "new").task.rng_streams, 2);
  const ExperimentConfig old = parse_stored_config(before, "old");
  const std::vector<KeyDifference> d = config_differences(old, c, 0);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].key, "task.rng_streams");
  EXPECT_EQ(d[0].a, "1");
  EXPECT_EQ(parse_stored_config("scenario: env1\nmethod: ddpg\n", "old").task.rng_streams, 1);  // no task section
  // A config file (not a stored one) without the key is a new experiment.
  EXPECT_EQ(parse_config(before, "cfg").task.rng_streams, 2);
  // Overrides come after the stored default; key_given tells a set key from the default.
  const ConfigOverride two{"--set task.rng_streams=2", "task.rng_streams", "2"};
  const ResolvedConfig o = resolve_stored_config(before, "old", {two});
  EXPECT_EQ(o.cfg.task.rng_streams, 2);
  EXPECT_TRUE(key_given(o, "task.rng_streams"));
  EXPECT_TRUE(key_given(resolve_stored_config(before, "old", {}), "task.rng_streams"));
  EXPECT_FALSE(key_given(resolve_config("quick"), "task.rng_streams"));
  EXPECT_TRUE(key_given(resolve_config("quick", {two}), "task.rng_streams"));
  // Only 1 and 2, in a config or a stored one.
  for (const std::string v : {"0", "3", "1.5", "two", "[2]"}) {
    for (const bool stored : {false, true}) {
      const std::string text = "scenario: env1\nmethod: ddpg\ntask: {rng_streams: " + v + "}\n";
      try {
        stored ? parse_stored_config(text, "t.yaml") : parse_config(text, "t.yaml");
        FAIL() << v;
      } catch (const ConfigError& e) {
        const std::string what = e.what();
        EXPECT_EQ(what.rfind("t.yaml:3:", 0), 0u) << what;
        EXPECT_NE(what.find(": task.rng_streams: "), std::string::npos) << what;
      }
    }
  }
}

TEST(MethodNames, OneTableBothWays) {
  for (Method m : {Method::lee, Method::ddpg, Method::sac, Method::td3}) {
    EXPECT_EQ(method_from_name(method_name(m)), m);
    const std::string cfg = std::string("scenario: env1\nmethod: ") + method_name(m) + "\n";
    EXPECT_EQ(parse_config(cfg, "m.yaml").method, m);  // the parser reads the same table
  }
  EXPECT_STREQ(method_name(Method::td3), "td3");
  EXPECT_EQ(method_label(Method::ddpg), "DDPG");
  EXPECT_EQ(method_label(Method::lee), "LEE");
  EXPECT_FALSE(method_from_name("DDPG"));
  EXPECT_FALSE(method_from_name(""));
}
