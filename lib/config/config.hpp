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
ExperimentConfig parse_stored_config(const std::string& yaml_text, const std::string& source);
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
// "scenario env1 has air_water, water_air", for messages about named tests.
std::string test_names(const Scenario& s);

// The embedded default experiment (quickstart): the Table II env-1 air -> water Lee baseline.
extern const char* const kDefaultConfigYaml;
// The embedded quick agent experiment (`huauv train quick`): small DDPG, 30 episodes.
extern const char* const kQuickConfigYaml;

const char* method_name(Method m);
const char* medium_profile_name(MediumProfile p);

// Checks the cross-field rules (rates, poses in the tank, shapes). Throws ConfigError.
void validate_config(const ExperimentConfig& cfg, const std::string& source);

}  // namespace huauv
