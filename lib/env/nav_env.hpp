// The navigation task of docs/model.md §5 as a reset/step environment: 26-float observation, sparse
// reward, collision/arrival/time-out rules, the training goal sampler, and per-step accounting
// of time in air and under water. One env step holds the action for task.step_duration (one
// 5 Hz scan, 0.2 s): Lee at 1/control_dt, physics at 1/physics_dt.
#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "common/rng.hpp"
#include "config/params.hpp"
#include "control/lee_controller.hpp"
#include "sim/simulator.hpp"

namespace huauv {

// The paper's observation (docs/model.md §5): 20 ranges, the previous action, the target part.
constexpr int kObsDim = 26;
// What task.observe_depth and task.observe_velocity append (docs/navigator.md): z, then the
// velocity in the yaw frame. An Observation holds the most; a run uses obs_dim(task) of it,
// and the floats past that stay 0.
constexpr int kObsDepth = 26;
constexpr int kMaxObsDim = 30;
constexpr int kActDim = 3;
using Observation = std::array<float, kMaxObsDim>;
// The observation's length for these task settings: kObsDim, + 1 for depth, + 3 for velocity.
int obs_dim(const TaskParams& t);
// Where the velocity's three floats start (after the depth where both are on).
int obs_velocity_index(const TaskParams& t);

enum class Outcome : int { arrived = 0, collision = 1, timeout = 2, running = -1 };
enum class CollisionCause : int { none = 0, range = 1, floor = 2, ceiling = 3, contact = 4 };
const char* collision_cause_name(CollisionCause c);

// The target part of the observation, obs[23..25] (docs/model.md §5): heading error (needs the
// yaw), elevation and distance from `position` to `target`. NavEnv and goal relabelling both
// compute it here, so a relabelled observation is the one NavEnv gives for that target.
void target_features(const Vector3& position, double yaw, const Vector3& target, float* out3);

// A step's reward and arrival for `target`, given whether the step collided and where it began
// and ended (docs/model.md §5): collision -> reward_collide; else within the radius (training or
// test) -> reward_arrive; else 0, plus the training-only progress term. The rule NavEnv::advance
// applies (there written out, so that its doubles keep their rounding), for goal relabelling.
struct TaskReward {
  double reward = 0.0;
  bool arrived = false;
};
TaskReward task_reward(const TaskParams& t, bool training, bool collision, const Vector3& before,
                       const Vector3& after, const Vector3& target);

struct StepResult {
  double reward = 0.0;
  bool arrived = false;     // reached the current target this step
  bool collision = false;   // episode ends
  bool timeout = false;     // max_steps reached
  CollisionCause cause = CollisionCause::none;
  bool done() const { return collision || timeout; }
};

// Mutable per-episode data (MuJoCo "data"); the Scenario/params are the immutable model.
struct EpisodeState {
  int step = 0;
  Vector3 start = Vector3::Zero();   // where this episode began (Lee baseline trajectory)
  double start_yaw = 0.0;
  Vector3 target = Vector3::Zero();
  Eigen::Vector3d prev_action = Eigen::Vector3d::Zero();
  double t_air = 0.0;       // simulated s above the local surface (z > 0 without waves)
  double t_under = 0.0;     // simulated s at or below it
  int arrivals = 0;
  int targets_drawn = 0;    // training goal sampler: alternates air/water targets
  bool training = false;
  std::uint64_t episode_index = 0;
  RangeScan scan;
};

class NavEnv {
 public:
  explicit NavEnv(const ExperimentConfig& cfg);

  // Test protocol: fixed start and target. `seed` drives wind, current and sensor noise.
  void reset(const Vector3& start, double start_yaw, const Vector3& target, std::uint64_t seed);
  // Training protocol: start pose of the scenario, random targets from the goal sampler
  // (first target in water on even episodes, in air on odd ones, then alternating).
  void reset_training(std::uint64_t seed, std::uint64_t episode_index);

  // Agent step: action in [-1,1]^3 through the velocity-command bridge (docs/model.md §4).
  StepResult step(const Eigen::Vector3d& action);
  // Lee baseline step: position reference at the target, yaw 0 (docs/model.md §4); with
  // lee.reference_speed > 0, a constant-speed straight trajectory from the start instead.
  StepResult step_lee_baseline();

  const Observation& observation() const { return obs_; }  // obs_dim() floats used
  int obs_dim() const { return huauv::obs_dim(cfg_.task); }
  const EpisodeState& episode() const { return ep_; }
  const VehicleState& vehicle() const { return sim_->state(); }
  double distance_to_target() const;
  const ExperimentConfig& config() const { return cfg_; }
  Simulator& simulator() { return *sim_; }

  // Replaces the current target and recomputes the observation (the vehicle stays as it is):
  // what NavEnv gives at this state for another target (goal relabelling's tests).
  void set_target(const Vector3& target);

  // Goal sampler (docs/model.md §5), exposed for tests: draws a target for the given medium.
  Vector3 sample_goal(bool water, const Vector3& previous, Rng& rng) const;
  // task.start_sampling: tank (docs/navigator.md): a point of the medium's height range whose
  // horizontal position keeps task.tank_clearance from the walls and from the surface of every
  // riser that spans its height, and `clear` (> 0) from each of `avoid` horizontally.
  Vector3 sample_tank_point(bool water, const std::vector<Vector3>& avoid, double clear, Rng& rng) const;

 private:
  template <class RefFn>
  StepResult advance(RefFn&& reference, const Eigen::Vector3d& action);
  void update_observation();
  void draw_training_target();

  ExperimentConfig cfg_;
  std::unique_ptr<Simulator> sim_;
  LeeController lee_;
  EpisodeState ep_;
  Observation obs_{};
  Rng goal_rng_;
  int control_steps_per_env_step_;
  int physics_steps_per_control_step_;
  int latency_control_steps_;  // task.action_latency in control steps
};

// The mirror image y -> -y of the task (docs/model.md §5; docs/mirror_augmentation.md). The
// tank, risers, start pose, rotor layout, sensor fan, Lee controller and medium are symmetric
// in y except the vehicle's two small chiral terms (tests/test_env_nav.cpp, mirror test), so
// the reflection of a transition is a transition of the mirrored flight:
//   beams 0..n-1 reversed (beam angle -> -angle: the fan is symmetric about the body x axis),
//   previous action and action: the yaw change [2] negated (speed and vertical speed kept),
//   heading error [23] negated, elevation [24] and distance [25] kept;
//   depth kept, and the velocity's left component negated (forward and up kept);
//   reward, arrival and collision unchanged (they depend on distances and z only).
class YMirror {
 public:
  // ConfigError naming agent.mirror_augmentation where the sensor fan, the risers or the start
  // pose are not symmetric in y (the reflection would not be a flight of this world).
  explicit YMirror(const ExperimentConfig& cfg);
  Observation observation(const Observation& o) const;
  std::array<float, kActDim> action(const float* a) const;

 private:
  int beams_;  // beams in the observation
  int velocity_ = -1;  // index of the velocity's forward component; -1 without it
};

}  // namespace huauv
