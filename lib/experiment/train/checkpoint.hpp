// Training checkpoint file: a frame (common/framing.hpp) "HUAUVCKP", version 1.
// The payload holds the config identity (resolved YAML without the run length), the training
// loop counters and the agent's full state (weights, targets, optimisers, replay, noise, RNGs).
// Written to <path>.tmp, fsync'ed and renamed, so a kill leaves the previous checkpoint intact.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "common/framing.hpp"
#include "rl/agent.hpp"

namespace huauv {

extern const FrameFormat kCheckpointFrame;

// Loop state that is not part of the agent.
struct TrainLoopState {
  int episode = 0;               // episodes completed
  std::int64_t env_steps = 0;    // training env steps
  std::int64_t updates = 0;
  double update_credit = 0.0;    // fractional updates_per_step carried across steps
  double wall_time = 0.0;
  std::int64_t step_rows = 0;    // rows of /steps at the checkpoint (train.log_steps)
};

struct CheckpointHeader {
  std::string config_identity;
  std::string version;
};

void save_checkpoint(const std::string& path, const std::string& config_identity, const rl::Agent& agent,
                     const TrainLoopState& loop);
// Throws FormatError (corrupt, truncated, wrong shape) or std::runtime_error (missing file).
CheckpointHeader load_checkpoint(const std::string& path, rl::Agent& agent, TrainLoopState& loop);
// The same from the file's bytes; `path` names it in messages. Throws FormatError only.
CheckpointHeader load_checkpoint_bytes(const std::vector<std::uint8_t>& bytes, const std::string& path, rl::Agent& agent,
                                       TrainLoopState& loop);
// For `huauv eval --checkpoint`: the agent part (and the header).
CheckpointHeader load_agent_from_checkpoint(const std::string& path, rl::Agent& agent);

}  // namespace huauv
