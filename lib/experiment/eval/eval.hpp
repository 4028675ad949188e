// Table II protocol (docs/model.md §5): N trials from a fixed start to a fixed target; trial i gets seed
// S + i and ends at arrival, collision or max_steps. Results and per-step trajectories go to
// an HDF5 file (schema in docs/hdf5_schema.md).
#pragma once
#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "env/nav_env.hpp"
#include "experiment/log_tables.hpp"

namespace huauv {

// Policy: observation -> action in [-1,1]^3, deterministic or (with EvalOptions::begin_trial
// seeding its noise) sampled. Empty = the Lee baseline.
using Policy = std::function<Eigen::Vector3d(const Observation&)>;

// The learner after a trial, for the /eval columns `alpha` and `updates`.
struct LearnerState {
  double alpha = 0;          // SAC temperature (0 for DDPG, TD3 and lee)
  std::int64_t updates = 0;  // network updates made during this evaluation so far
};

// What the caller's policy is, for the file's `policy` attribute: deterministic (docs/model.md §5),
// explore (eval.explore) or continued_training (eval.continue_training).
enum class PolicyKind { deterministic, explore, continued_training };
const char* policy_kind_name(PolicyKind k);

// Called after reset (step 0, zero action, zero reward) and after every env step.
using StepObserver = std::function<void(const NavEnv&, int step, const Eigen::Vector3d& action, double reward)>;

struct EvalOptions {
  int trials = 100;
  std::uint64_t seed = 0;
  std::string out;                     // HDF5 path; empty = no file
  std::optional<Vector3> start, target;  // override the scenario's test pair
  bool record_trajectories = true;
  std::string checkpoint;              // provenance only (the caller builds the policy)
  // run_eval writes "lee" for an empty policy and refuses a kind that contradicts the policy.
  PolicyKind policy_kind = PolicyKind::deterministic;
  // Called before trial i with the trial's policy-noise seed (derived from S + i), so that a
  // stochastic policy gives each trial its own reproducible stream, independent of trial order.
  std::function<void(std::uint64_t)> begin_trial;
  // Called after every env step of an agent's trial with the transition (s, a, result, s'),
  // for a policy that keeps learning during the test (eval.continue_training).
  std::function<void(const Observation&, const Eigen::Vector3d&, const StepResult&, const Observation&)> on_transition;
  // Read after every trial (empty: zeros).
  std::function<LearnerState()> learner_state;
  // Sees every step of trial `trial` as StepObserver does (read only: the results do not depend on it).
  std::function<void(int trial, const NavEnv&, int step, const Eigen::Vector3d& action, double reward)> on_step;
};

struct TrialResult {
  int success = 0;
  Outcome outcome = Outcome::timeout;
  CollisionCause cause = CollisionCause::none;
  double t_air = 0, t_under = 0, final_distance = 0;
  int steps = 0;
};

struct EvalSummary {
  int trials = 0;        // completed
  int requested = 0;
  bool interrupted = false;
  double success_pct = 0;
  double t_air_mean = 0, t_air_std = 0, t_under_mean = 0, t_under_std = 0, steps_mean = 0;
  int collisions = 0, timeouts = 0;
  std::string line() const;  // the one-line summary `huauv eval` prints
};

using TransitionHook = decltype(EvalOptions::on_transition);

// Runs one trial; `observer` (optional) sees every step, `on_transition` (optional) every
// agent transition.
// The outcome columns of trial i, flown with `seed` (log_tables.hpp).
TrialColumns trial_columns(int i, std::uint64_t seed, const TrialResult& r);

// The /trajectory row of `env` at `step` of `trial` (the action NaN for lee), as run_eval records it.
TrajectoryRow trajectory_row(int trial, int step, const NavEnv& env, const Eigen::Vector3d& action, double reward,
                             bool lee);

TrialResult run_trial(NavEnv& env, const Vector3& start, double start_yaw, const Vector3& target,
                      std::uint64_t seed, const Policy& policy, const StepObserver& observer = {},
                      const TransitionHook& on_transition = {});

EvalSummary summarize(const std::vector<TrialResult>& r, int requested);

// The whole evaluation. `stop` is polled between trials (SIGINT/SIGTERM); an interrupted run
// still writes every completed trial and marks the file incomplete. `config_yaml` is stored
// as the file's `config` attribute.
EvalSummary run_eval(const ExperimentConfig& cfg, const std::string& config_yaml, const EvalOptions& opt,
                     const Policy& policy, const std::atomic<bool>& stop,
                     const std::function<void(int, const TrialResult&)>& on_trial = {});

}  // namespace huauv
