// The HDF5 tables huauv writes, one row struct per table with its column list (name, unit,
// doc, in file order). docs/hdf5_schema.md documents them; io/h5_schema.hpp explains the
// pattern. Changing a name, type, unit, doc or the order here changes the files.
#pragma once
#include <array>
#include <cstdint>

#include "io/h5_schema.hpp"

namespace huauv {

// One trial's outcome: the leading columns of /eval, and of /trials of `eval --grid` after its
// pair index.
struct TrialColumns {
  std::int32_t trial = 0;
  std::int64_t seed = 0;
  std::int32_t success = 0;
  std::int32_t outcome = 0;
  std::int32_t collision_cause = 0;
  double t_air = 0, t_under = 0;
  std::int32_t steps = 0;
  double final_distance = 0;
};
template <class V>
void trial_fields(V& v, const TrialColumns& r) {
  v("trial", r.trial, "", "trial index i");
  v("seed", r.seed, "", "trial seed S + i");
  v("success", r.success, "", "1 if the target was reached");
  v("outcome", r.outcome, "", "0 arrived, 1 collision, 2 time-out");
  v("collision_cause", r.collision_cause, "", "0 none, 1 range < collision_range, 2 floor, 3 ceiling, 4 contact");
  v("t_air", r.t_air, "s", "simulated time with z > 0");
  v("t_under", r.t_under, "s", "simulated time with z <= 0");
  v("steps", r.steps, "", "env steps (0.2 s each)");
  v("final_distance", r.final_distance, "m", "distance to the target at the end");
}

// /eval of `huauv eval`: one row per trial.
struct EvalRow : TrialColumns {
  double alpha = 0;
  std::int64_t updates = 0;
};
template <class V>
void fields(V& v, const EvalRow& r) {
  trial_fields(v, r);
  v("alpha", r.alpha, "", "SAC temperature after the trial (0 for DDPG, TD3 and lee)");
  v("updates", r.updates, "", "network updates made during this evaluation so far (eval.continue_training)");
}

// The range scan is the first 20 observation entries (docs/model.md §3).
constexpr int kTrajectoryRanges = 20;

// /trajectory of `huauv eval`: the reset state and every env step of every trial.
struct TrajectoryRow {
  std::int32_t trial = 0;
  std::int32_t step = 0;
  double time = 0;
  std::array<double, 3> position{};
  std::array<double, 4> orientation{};
  std::array<double, 3> linear_velocity{};
  std::array<double, 3> angular_velocity{};
  std::array<double, 4> rotor_speed{};
  std::array<double, 3> action{};
  std::array<float, kTrajectoryRanges> ranges{};
  std::uint8_t medium = 0;
  double distance = 0;
  double reward = 0;
};
template <class V>
void fields(V& v, const TrajectoryRow& r) {
  v("trial", r.trial, "", "trial index");
  v("step", r.step, "", "0 = reset state, k = after env step k");
  v("time", r.time, "s", "simulated time");
  v("position", r.position, "m", "body origin, world ENU");
  v("orientation", r.orientation, "", "quaternion w, x, y, z (body FLU to world)");
  v("linear_velocity", r.linear_velocity, "m/s", "world frame");
  v("angular_velocity", r.angular_velocity, "rad/s", "body frame");
  v("rotor_speed", r.rotor_speed, "rad/s", "actual rotor speeds");
  v("action", r.action, "", "agent action in [-1,1]^3 applied during this step (NaN for lee)");
  v("ranges", r.ranges, "m", "range scan after the step (20 = no return, 0 = closer than range_min)");
  v("medium", r.medium, "", "0 air (z > 0), 1 water");
  v("distance", r.distance, "m", "distance to the target");
  v("reward", r.reward, "", "reward of this step");
}

// /pairs of `huauv eval --grid`: one row per start/target pair flown (experiment/eval/eval_grid.hpp).
struct GridPairRow {
  std::int32_t pair = 0;
  std::int32_t direction = 0;
  std::array<double, 2> cell{};
  std::array<double, 3> start{}, target{};
  std::uint8_t start_medium = 0, target_medium = 0;
  std::int32_t source = 0;
  std::int32_t riser = -1;
  std::int32_t riser_side = -1;
  std::int32_t test = -1;
  std::int32_t trials = 0, successes = 0;
  double success_fraction = 0;
  std::int32_t solved = 0;
};
template <class V>
void fields(V& v, const GridPairRow& r) {
  v("pair", r.pair, "", "pair index (its trials in /trials have this pair)");
  v("direction", r.direction, "", "0 air_water (start in air, target under water), 1 water_air");
  v("cell", r.cell, "m", "x, y of the map cell: the end of the pair that the grid varies");
  v("start", r.start, "m", "start position, world ENU");
  v("target", r.target, "m", "target position, world ENU");
  v("start_medium", r.start_medium, "", "0 air (z > 0), 1 water");
  v("target_medium", r.target_medium, "", "0 air (z > 0), 1 water");
  v("source", r.source, "", "0 lattice, 1 riser side, 2 a named test's pose (off the lattice)");
  v("riser", r.riser, "", "riser index for a riser-side cell, else -1");
  v("riser_side", r.riser_side, "", "0 near, 1 far, 2 left, 3 right of the riser seen from the air pose; -1 none");
  v("test", r.test, "", "index in the `tests` attribute of the named test with exactly these poses, else -1");
  v("trials", r.trials, "", "trials flown (fewer than trials_per_pair only in an interrupted file)");
  v("successes", r.successes, "", "trials that arrived");
  v("success_fraction", r.success_fraction, "", "successes / trials");
  v("solved", r.solved, "", "1 if every one of trials_per_pair trials arrived");
}

// /trials of `huauv eval --grid`: one row per trial of every pair, pairs one after another;
// trial i of every pair has seed S + i, as in Table II.
struct GridTrialRow : TrialColumns {
  std::int32_t pair = 0;
  double min_distance = 0;
  double min_range = 0;
};
template <class V>
void fields(V& v, const GridTrialRow& r) {
  v("pair", r.pair, "", "pair index in /pairs");
  trial_fields(v, r);
  v("min_distance", r.min_distance, "m", "closest approach to the target during the trial");
  v("min_range", r.min_range, "m", "smallest range reading of the trial (0 = closer than range_min)");
}

// /episodes of `huauv train`: one row per episode (also handed to the progress callback).
struct EpisodeRecord {
  int episode = 0;
  double ret = 0;
  int steps = 0;
  int arrivals = 0;
  int collision = 0;
  int eval = 0;
  std::int64_t env_steps = 0;  // cumulative, training episodes only
  std::int64_t updates = 0;    // cumulative
  double wall_time = 0;        // cumulative s (not reproducible)
  double alpha = 0, mean_q = 0, critic_loss = 0;
  double t_air = 0, t_under = 0;
  int cause = 0;
};
template <class V>
void fields(V& v, const EpisodeRecord& r) {
  v("episode", r.episode, "", "episode index (0-based)");
  v("return", r.ret, "", "sum of rewards");
  v("steps", r.steps, "", "env steps in the episode");
  v("arrivals", r.arrivals, "", "targets reached");
  v("collision", r.collision, "", "1 if the episode ended in a collision");
  v("collision_cause", r.cause, "", "0 none, 1 range, 2 floor, 3 ceiling, 4 contact");
  v("eval", r.eval, "", "1 for a deterministic evaluation episode (no noise, no updates, not stored)");
  v("env_steps", r.env_steps, "", "cumulative training env steps");
  v("updates", r.updates, "", "cumulative gradient updates");
  v("wall_time", r.wall_time, "s", "cumulative wall-clock time (not reproducible)");
  v("alpha", r.alpha, "", "SAC temperature at episode end (0 for DDPG/TD3)");
  v("mean_q", r.mean_q, "", "mean Q of the updates in this episode");
  v("critic_loss", r.critic_loss, "", "mean critic loss of the updates in this episode");
  v("t_air", r.t_air, "s", "simulated time with z > 0");
  v("t_under", r.t_under, "s", "simulated time with z <= 0");
}

// /steps of `huauv train` with train.log_steps: every env step of every episode.
struct StepRow {
  std::int32_t episode = 0;
  std::int32_t step = 0;
  std::array<double, 3> position{};
  std::array<float, 3> action{};
  std::array<double, 3> target{};
  double reward = 0;
};
template <class V>
void fields(V& v, const StepRow& r) {
  v("episode", r.episode, "", "episode index");
  v("step", r.step, "", "env step within the episode (1-based)");
  v("position", r.position, "m", "body origin after the step");
  v("action", r.action, "", "action applied");
  v("target", r.target, "m", "current target");
  v("reward", r.reward, "", "reward");
}

}  // namespace huauv
