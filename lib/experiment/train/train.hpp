// The docs/model.md §5 training protocol for DDPG, SAC and TD3: start pose, goal sampler, arrival ->
// new target, collision or max_steps -> episode end, every eval_every-th episode a
// deterministic evaluation episode (no noise, no updates, not stored).
//
// Output directory:
//   config.yaml        the resolved config (and git commit in a comment)
//   train.h5           /episodes table (+ /steps when train.log_steps), see docs/hdf5_schema.md
//   checkpoint.bin     everything needed to continue bit-exactly (atomic replace)
// Resume: the checkpoint's episode counter E is authoritative; rows past E in train.h5 are
// truncated and regenerated, so N + resume + N == 2N bit for bit (wall_time aside).
#pragma once
#include <atomic>
#include <functional>
#include <string>

#include "config/params.hpp"
#include "experiment/log_tables.hpp"  // EpisodeRecord

namespace huauv {

struct TrainOptions {
  int episodes = 1000;       // total episodes of the run (not "more")
  std::uint64_t seed = 0;
  std::string out_dir = "run";
  bool resume = false;
  std::string config_yaml;   // resolved config text, stored in outputs
  // task.rng_streams was set by the config or an option. If not, a resume takes the checkpoint's
  // (1 for one made before the key), so an old run goes on with its streams; if so, a resume of
  // another value is refused as any other config change.
  bool rng_streams_given = false;
  // Polled before each episode: a count >= 1 sets the update threads from then on (results are
  // the same for every count). Empty: compute.threads for the whole run.
  std::function<int()> threads_now;
};

struct TrainProgress {
  int episode = 0, episodes = 0;
  double avg_return = 0;    // moving average over the last 100 episodes
  double env_steps_per_s = 0, updates_per_s = 0, eta_s = 0;
  const EpisodeRecord* last = nullptr;
};

struct TrainResult {
  int episodes_done = 0;
  bool interrupted = false;
  std::string checkpoint;
};

// Resume check. `stored` is the config identity in a checkpoint, `cfg` this run's config: they
// match when everything but train.episodes is equal. An identity written by an older binary,
// which lacks keys added since, matches when those keys are at their defaults here.
bool resume_config_matches(const std::string& stored, const ExperimentConfig& cfg);
// "" when they match, else the differing keys with both values (experiment/train/config_diff.hpp).
std::string resume_config_difference(const std::string& stored, const ExperimentConfig& cfg);
// The task.rng_streams a checkpoint's identity was trained with (1 for an identity written before
// the key), or 0 where this binary cannot read the identity.
int trained_rng_streams(const std::string& stored);

// agent.lr_decay_to's learning-rate factor for training episode `episode` (0-based) of
// `episodes`: 1 at the first, falling linearly to decay_to after the last.
double lr_schedule_scale(double decay_to, int episode, int episodes);

TrainResult run_training(const ExperimentConfig& cfg, const TrainOptions& opt, const std::atomic<bool>& stop,
                         const std::function<void(const TrainProgress&)>& progress = {});

// DIR/checkpoint.bin (format: experiment/train/checkpoint.hpp).
std::string checkpoint_path(const std::string& out_dir);
// OUT/checkpoints/epNNNNN.bin: a copy of checkpoint.bin as saved after `episode` episodes
// (train.keep_checkpoints_every).
std::string kept_checkpoint_path(const std::string& out_dir, int episode);

}  // namespace huauv
