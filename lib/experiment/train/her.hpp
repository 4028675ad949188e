// Hindsight Experience Replay (Andrychowicz et al. 2017, "future", "final" and "episode"
// strategies; SB3's HerReplayBuffer is a reference) for the training loop, applied at episode
// end through the transitions the trainer stores (docs/navigator.md explains the choice).
//
// What a target changes: the observation's target part obs[23..25] (target_features) and the
// reward (task_reward); the range scan and the previous action are the flight's. So each step
// keeps the vehicle's position and yaw before and after it, and a relabelled transition
// recomputes those parts for an achieved position of the same target segment (a training
// episode draws a new target at each arrival, so a segment ends at a real arrival).
//   - a collision stays terminal, with reward_collide, whatever the target;
//   - a relabelled arrival (within train_arrival_radius) gets reward_arrive, is pushed
//     arrival_repeats times, and is not terminal, as a real arrival: its next observation is
//     the flight's own, whose target the sampler drew, standing in for the draw that would follow;
//   - positions where the vehicle collided are never chosen as targets (no target of the
//     sampler lies within the collision range).
// The goals of episode e come from Rng::derive(episode seed, her stream), so a checkpoint, taken
// between episodes, holds everything relabelling needs, and resume stays bit-identical.
#pragma once
#include <optional>
#include <vector>

#include "common/rng.hpp"
#include "config/params.hpp"
#include "env/nav_env.hpp"
#include "rl/agent.hpp"

namespace huauv {

// One stored training step: the transition as the agent saw it, plus the poses that recomputing
// the target part needs.
struct HerStep {
  Observation s{}, s2{};
  std::array<float, kActDim> a{};
  Vector3 position = Vector3::Zero(), position_after = Vector3::Zero();
  double yaw = 0.0, yaw_after = 0.0;
  bool collision = false;
  bool arrived = false;  // a real arrival: the segment ends here
};

// A relabelled transition, as pushed.
struct HerTransition {
  Vector3 goal = Vector3::Zero();  // the achieved position that replaced the target
  Observation s{}, s2{};
  std::array<float, kActDim> a{};
  float r = 0.0f;
  bool arrived = false, terminal = false;
};

class HindsightRelabeller {
 public:
  explicit HindsightRelabeller(const ExperimentConfig& cfg);

  void begin_episode() { steps_.clear(); }
  // Before env.step: the observation and the vehicle's pose it was computed at.
  void record(const Observation& s, const float* a, const Vector3& position, double yaw);
  // After env.step: the next observation, the pose after the step (before any teleport; HER
  // refuses teleport_on_arrival), and its collision and arrival.
  void record_outcome(const Observation& s2, const Vector3& position_after, double yaw_after, bool collision,
                      bool arrived);

  // The relabelled transitions of the recorded episode, goals drawn from `rng`, in push order.
  std::vector<HerTransition> relabel(Rng& rng) const;
  // The transition of step i relabelled for `goal` (exposed for tests).
  HerTransition relabel_step(int i, const Vector3& goal) const;

  const std::vector<HerStep>& steps() const { return steps_; }

 private:
  TaskParams task_;
  HerParams her_;
  std::vector<HerStep> steps_;
};

// Stores `t` the way the training loop stores a real transition: arrival_repeats times for an
// arrival, and its y-mirror image too when `mirror` is set.
void store_relabelled(rl::Agent& agent, int arrival_repeats, const std::optional<YMirror>& mirror,
                      const HerTransition& t);

}  // namespace huauv
