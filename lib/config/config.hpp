// YAML experiment specs -> typed ExperimentConfig. Every key is optional and defaults to
// SPEC.md; unknown keys, wrong types, non-finite or out-of-range numbers, and start/target
// poses outside the tank or inside a riser are rejected with "file:line:col: key: reason".
#pragma once
#include <stdexcept>
#include <string>

#include "config/params.hpp"

namespace huauv {

struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Reads and validates a YAML file. Throws ConfigError naming the file, key and line.
ExperimentConfig load_config(const std::string& path);
// Same, from text; `source` names it in messages, `base_dir` resolves scenario file paths.
ExperimentConfig parse_config(const std::string& yaml_text, const std::string& source,
                              const std::string& base_dir = ".");
// The fully resolved config as YAML (every key, defaults filled in). parse_config(dump) == cfg.
std::string dump_config(const ExperimentConfig& cfg);

// The embedded default experiment (quickstart): the Table II env-1 air -> water Lee baseline.
extern const char* const kDefaultConfigYaml;
// The embedded quick agent experiment (`huauv train quick`): small DDPG, 30 episodes.
extern const char* const kQuickConfigYaml;

const char* method_name(Method m);
const char* medium_profile_name(MediumProfile p);

// Checks the cross-field rules (rates, poses in the tank, shapes). Throws ConfigError.
void validate_config(const ExperimentConfig& cfg, const std::string& source);

}  // namespace huauv
