// Policy file (docs/policy_format.md): a trained agent's deterministic policy on its own, for
// shipping (models/) and for `huauv eval --policy`. A frame (common/framing.hpp) "HUAUVPOL",
// version kPolicyFormat, as the checkpoint; the payload holds the method, the training's
// resolved config, provenance, the observation/action interface and the actor's float32
// weights exactly as in the checkpoint. No critics, optimisers, replay buffer or noise.
#pragma once
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "common/framing.hpp"
#include "config/config.hpp"
#include "rl/policy.hpp"

namespace huauv {

constexpr std::uint32_t kPolicyFormat = 1;
extern const FrameFormat kPolicyFrame;

struct PolicyProvenance {
  std::uint64_t train_seed = 0;
  int episodes = 0;            // training episodes completed at the checkpoint
  std::string train_version;   // version_string() of the binary that wrote the checkpoint
  std::string export_version;  // version_string() of the binary that exported it
  std::string source;          // the checkpoint, as RUN/checkpoint.bin (never an absolute path)
  double alpha = 0.0;          // SAC temperature at the checkpoint (the /eval alpha column; 0 otherwise)
};

struct PolicyFile {
  std::string config_yaml;  // the training's resolved config (dump_config)
  PolicyProvenance provenance;
  rl::DeterministicPolicy policy;
};

void save_policy_file(const std::string& path, const PolicyFile& p);
// The file's bytes (save_policy_file writes them).
std::vector<std::uint8_t> policy_file_bytes(const PolicyFile& p);
// Throws FormatError naming `path`: missing, not a policy file, another format version,
// truncated or corrupt, an interface this binary does not have, or a network that does not
// have the shape the embedded config's agent builds.
PolicyFile load_policy_file(const std::string& path);
// The same from the file's bytes; `path` names it in messages.
PolicyFile load_policy_bytes(const std::vector<std::uint8_t>& bytes, const std::string& path);

// The policy of CHECKPOINT with its run's resolved config (`config_path`, default the
// config.yaml of the checkpoint's run directory: beside it, or one level up for
// checkpoints/epNNNNN.bin). FormatError for a bad checkpoint, ConfigError when the config is
// not the one the checkpoint was trained with.
PolicyFile policy_from_checkpoint(const std::string& checkpoint, const std::string& config_path = {});

// The config keys that change a policy's inputs or outputs (network, observation layout and
// scaling, action scaling); every other key is a test condition a policy may be evaluated under.
const std::vector<std::string>& policy_interface_keys();
// Throws ConfigError naming the first interface key where `cfg` (from `source`) and the policy's
// config differ, and UsageError for eval.explore / eval.continue_training (a policy file holds
// the deterministic policy only).
void check_policy_config(const PolicyFile& p, const std::string& policy_path, const ExperimentConfig& cfg,
                         const std::string& source);

// `huauv eval --policy FILE` without CONFIG: the policy's embedded config with the command
// line's overrides, the trial seed defaulting to 0 (not the training seed).
ResolvedConfig resolve_policy_config(const std::string& policy_path, const std::vector<ConfigOverride>& overrides);

// `huauv export-policy CHECKPOINT --out FILE [--config CONFIG]`; prints a one-line summary.
int run_export_policy_command(const std::string& checkpoint, const std::string& config_path, const std::string& out,
                              std::ostream& os);

}  // namespace huauv
