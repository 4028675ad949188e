// YAML experiment specs -> typed ExperimentConfig. A config file may start from other files
// (`base:`), and the command line may override any key (`--set key.path=value`); every key is
// optional and defaults to docs/model.md. Unknown keys, wrong types, non-finite or out-of-range
// numbers, and start/target poses outside the tank or inside a riser are rejected with
// "file:line:col: key: reason", where `file` names the chain of files that included it
// ("a.yaml includes b.yaml") or the option that set it ("--set agent.tau=abc"). User guide:
// docs/configs.md.
#pragma once
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "config/names.hpp"
#include "config/params.hpp"

namespace huauv {

struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// One command-line override of a config key. `--set agent.tau=0.005` is one, and so is every
// option that stands for a config key (`--seed 3` is seed=3), so that each value is checked
// exactly as the same value in a file.
struct ConfigOverride {
  std::string option;  // as given, names the override in messages: "--set agent.tau=abc", "--seed -1"
  std::string key;     // dotted key path: "agent.tau"
  std::string value;   // YAML text: "abc", "[1, 2, 3]"
};
// Reads the argument of --set, "KEY.PATH=VALUE". Throws ConfigError naming the option.
ConfigOverride parse_set_option(const std::string& arg);

struct ResolvedConfig {
  ExperimentConfig cfg;
  std::string source;  // the file path, or "<default>" / "<quick>"
  // Every key of dump_config(cfg) with its value ("agent.tau: 0.01") and who set it: a file,
  // an option, or "default".
  std::vector<std::pair<std::string, std::string>> sources;
};

// Resolves CONFIG (a file, or the embedded "default" or "quick"): its bases, then the
// overrides in order. Throws ConfigError.
ResolvedConfig resolve_config(const std::string& config, const std::vector<ConfigOverride>& overrides = {});
// Reads and validates a YAML file (resolve_config without overrides).
ExperimentConfig load_config(const std::string& path);
// Same, from text; `source` names it in messages, `base_dir` resolves `base:` and scenario files.
ExperimentConfig parse_config(const std::string& yaml_text, const std::string& source,
                              const std::string& base_dir = ".");
// parse_config, then the overrides in order, as resolve_config applies them to a file.
ExperimentConfig parse_config(const std::string& yaml_text, const std::string& source, const std::string& base_dir,
                              const std::vector<ConfigOverride>& overrides);
// A resolved config that huauv stored (the HDF5 `config` attribute, a checkpoint's identity),
// maybe by an older binary: also reads `agent.tau: -1` and `agent.critic_loss: auto`, which
// older binaries wrote for "the method's default", as that default.
// Keys tagged any of `drop` are read as absent (this binary's defaults), so that a key a
// comparison ignores cannot refuse the rest (a checkpoint identity's train.episodes 0).
ExperimentConfig parse_stored_config(const std::string& yaml_text, const std::string& source, unsigned drop = 0);
// resolve_config for a stored resolved config (a policy file's, docs/policy_format.md), read as
// parse_stored_config, then the overrides; `source` names it in messages.
ResolvedConfig resolve_stored_config(const std::string& yaml_text, const std::string& source,
                                     const std::vector<ConfigOverride>& overrides);
// resolve_stored_config of a file (a run's config.yaml; `huauv config show --stored`).
ResolvedConfig resolve_stored_file(const std::string& path, const std::vector<ConfigOverride>& overrides = {});
// The fully resolved config as YAML (every key, defaults filled in). parse_config(dump) == cfg.
std::string dump_config(const ExperimentConfig& cfg);
// `config show --sources`: one line per key, "key: value  # who set it".
std::string dump_sources(const ResolvedConfig& r);
// True when a file, an option or the stored config set `key` (a leaf: "task.rng_streams"), false
// for this binary's default.
bool key_given(const ResolvedConfig& r, const std::string& key);
// "scenario env1 has air_water, water_air", for messages about named tests.
std::string test_names(const Scenario& s);

// The embedded default experiment (quickstart): the Table II env-1 air -> water Lee baseline.
extern const char* const kDefaultConfigYaml;
// The embedded quick agent experiment (`huauv train quick`): small DDPG, 30 episodes.
extern const char* const kQuickConfigYaml;

// What a key is to an experiment beyond its value. The schema (config/schema.hpp) tags its keys,
// and every command that must tell keys apart reads the tags rather than a list of its own. A
// key below a tagged section has the section's tags too.
enum KeyTag : unsigned {
  // How the arithmetic runs, not what it computes (compute.*): results are bit-identical for
  // every value. Read and checked, never dumped.
  kTagCompute = 1u << 0,
  // May change when a training resumes: its length (train.episodes) and its kept copies
  // (train.keep_checkpoints_every).
  kTagResumable = 1u << 1,
  // What is written beside the results, not the results: train.keep_checkpoints_every,
  // train.log_steps.
  kTagOutput = 1u << 2,
  // Names of poses, not poses: scenario.tests, scenario.test.
  kTagLabel = 1u << 3,
  // What differs between the replicates of one experiment in a report row: seed, the test's
  // poses (scenario.start, scenario.target, scenario.test) and eval.trials.
  kTagReplicate = 1u << 4,
  // Read by the Lee baseline only: lee.reference_speed (the agents' commands use the gains).
  kTagLeeOnly = 1u << 5,
  // Read by the learning agents only: agent.*, train.*, and task.rng_streams (the training's
  // goal sampler; evaluations fly fixed targets).
  kTagLearnerOnly = 1u << 6,
  // A policy's inputs and outputs (method, layer sizes, sensor fan, action scaling): a policy
  // file runs only where they are the ones it was trained with (docs/policy_format.md).
  kTagInterface = 1u << 7,
};

// The tags of a key path, with those of the sections above it; a path below a key (a named
// test's "scenario.tests.air_water.start") or unknown below a section has the tags of its
// longest known prefix; 0 for a path that is no key.
unsigned key_tags(const std::string& path);
// The key paths tagged any of `tags`, in schema order (a tagged section is one path, "compute").
std::vector<std::string> keys_tagged(unsigned tags);
// cfg with every key tagged any of `tags` set to zero: 0, false, an empty string or list.
ExperimentConfig zero_tagged(const ExperimentConfig& cfg, unsigned tags);

// One key of a resolved config: its path, tags and value as messages write it ("0.25",
// "[512, 512, 512]", "ddpg"). Lists and named tests are one value each.
struct KeyValue {
  std::string key;
  unsigned tags = 0;
  std::string value;
};
// Every key of cfg in schema order (compute included), the method's defaults filled in.
std::vector<KeyValue> key_values(const ExperimentConfig& cfg);
struct KeyDifference {
  std::string key, a, b;  // the values in a and b
};
// The keys, other than those tagged any of `ignore`, whose values differ between a and b.
std::vector<KeyDifference> config_differences(const ExperimentConfig& a, const ExperimentConfig& b, unsigned ignore);

// Checks the cross-field rules (rates, poses in the tank, shapes). Throws ConfigError.
void validate_config(const ExperimentConfig& cfg, const std::string& source);

}  // namespace huauv
