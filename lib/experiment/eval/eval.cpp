#include "experiment/eval/eval.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "common/rng_streams.hpp"
#include "common/stats.hpp"
#include "config/config.hpp"
#include "experiment/log_tables.hpp"
#include "experiment/run_attrs.hpp"
#include "io/h5_output.hpp"

namespace huauv {

namespace {

template <int N>
std::array<double, N> arr(const Eigen::Matrix<double, N, 1>& v) {
  std::array<double, N> a;
  for (int i = 0; i < N; ++i) a[i] = v[i];
  return a;
}

}  // namespace

TrajectoryRow trajectory_row(int trial, int step, const NavEnv& env, const Eigen::Vector3d& action, double reward,
                             bool lee) {
  const VehicleState& s = env.vehicle();
  TrajectoryRow row;
  row.trial = trial;
  row.step = step;
  row.time = s.time;
  row.position = arr(s.position);
  row.orientation = {s.orientation.w(), s.orientation.x(), s.orientation.y(), s.orientation.z()};
  row.linear_velocity = arr(s.linear_velocity);
  row.angular_velocity = arr(s.angular_velocity);
  row.rotor_speed = arr(s.rotor_speed);
  row.action = lee ? std::array<double, 3>{NAN, NAN, NAN} : arr(action);
  std::copy_n(env.observation().begin(), kTrajectoryRanges, row.ranges.begin());
  row.medium = static_cast<std::uint8_t>(s.medium());
  row.distance = env.distance_to_target();
  row.reward = reward;
  return row;
}

TrialColumns trial_columns(int i, std::uint64_t seed, const TrialResult& r) {
  TrialColumns c;
  c.trial = i;
  c.seed = static_cast<std::int64_t>(seed);
  c.success = r.success;
  c.outcome = static_cast<int>(r.outcome);
  c.collision_cause = static_cast<int>(r.cause);
  c.t_air = r.t_air;
  c.t_under = r.t_under;
  c.steps = r.steps;
  c.final_distance = r.final_distance;
  return c;
}

TrialResult run_trial(NavEnv& env, const Vector3& start, double start_yaw, const Vector3& target, std::uint64_t seed,
                      const Policy& policy, const StepObserver& observer, const TransitionHook& on_transition) {
  env.reset(start, start_yaw, target, seed);
  if (observer) observer(env, 0, Eigen::Vector3d::Zero(), 0.0);
  TrialResult r;
  while (true) {
    StepResult sr;
    Eigen::Vector3d action = Eigen::Vector3d::Zero();
    if (policy) {
      const Observation s = env.observation();
      action = policy(s);
      sr = env.step(action);
      if (on_transition) on_transition(s, action, sr, env.observation());
    } else {
      sr = env.step_lee_baseline();
    }
    if (observer) observer(env, env.episode().step, action, sr.reward);
    if (sr.arrived) {
      r.outcome = Outcome::arrived;
      r.success = 1;
      break;
    }
    if (sr.collision) {
      r.outcome = Outcome::collision;
      r.cause = sr.cause;
      break;
    }
    if (sr.timeout) {
      r.outcome = Outcome::timeout;
      break;
    }
  }
  r.steps = env.episode().step;
  r.t_air = env.episode().t_air;
  r.t_under = env.episode().t_under;
  r.final_distance = env.distance_to_target();
  return r;
}

EvalSummary summarize(const std::vector<TrialResult>& res, int requested) {
  EvalSummary s;
  s.trials = static_cast<int>(res.size());
  s.requested = requested;
  std::vector<double> ta, tu, st;
  int ok = 0;
  for (const auto& r : res) {
    ta.push_back(r.t_air);
    tu.push_back(r.t_under);
    st.push_back(r.steps);
    ok += r.success;
    s.collisions += r.outcome == Outcome::collision;
    s.timeouts += r.outcome == Outcome::timeout;
  }
  s.success_pct = res.empty() ? 0.0 : 100.0 * ok / res.size();
  const MeanStd air = mean_std(ta, 0.0), under = mean_std(tu, 0.0);
  s.t_air_mean = air.mean;
  s.t_air_std = air.std;
  s.t_under_mean = under.mean;
  s.t_under_std = under.std;
  s.steps_mean = mean(st, 0.0);
  return s;
}

std::string EvalSummary::line() const {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "success %.1f %% (%d/%d)  t_air %.2f ± %.2f s  t_under %.2f ± %.2f s  mean steps %.1f  "
                "(collisions %d, time-outs %d)%s",
                success_pct, static_cast<int>(std::lround(success_pct * trials / 100.0)), trials, t_air_mean,
                t_air_std, t_under_mean, t_under_std, steps_mean, collisions, timeouts,
                interrupted ? "  [interrupted]" : "");
  return buf;
}

const char* policy_kind_name(PolicyKind k) {
  switch (k) {
    case PolicyKind::deterministic: return "deterministic";
    case PolicyKind::explore: return "explore";
    case PolicyKind::continued_training: return "continued_training";
  }
  return "?";
}

EvalSummary run_eval(const ExperimentConfig& cfg, const std::string& config_yaml, const EvalOptions& opt,
                     const Policy& policy, const std::atomic<bool>& stop,
                     const std::function<void(int, const TrialResult&)>& on_trial) {
  const Vector3 start = opt.start.value_or(Vector3(cfg.scenario.start[0], cfg.scenario.start[1], cfg.scenario.start[2]));
  const Vector3 target =
      opt.target.value_or(Vector3(cfg.scenario.target[0], cfg.scenario.target[1], cfg.scenario.target[2]));
  const bool lee = !policy;
  if (!lee && opt.policy_kind != PolicyKind::deterministic && !opt.begin_trial)
    throw std::invalid_argument(std::string("run_eval: policy_kind ") + policy_kind_name(opt.policy_kind) +
                                " needs begin_trial to seed its noise per trial");
  if (!lee && (opt.policy_kind == PolicyKind::continued_training) != static_cast<bool>(opt.on_transition))
    throw std::invalid_argument("run_eval: on_transition is given exactly when policy_kind is continued_training");

  std::optional<io::H5Output> file;
  std::optional<io::TableOf<EvalRow>> trials_t;
  std::optional<io::TableOf<TrajectoryRow>> traj_t;
  if (!opt.out.empty()) {
    file.emplace(io::H5Output::create(opt.out));
    write_run_attrs(*file, "eval", config_yaml, opt.seed, cfg);
    file->set_attr("/", "start", std::vector<double>{start.x(), start.y(), start.z()});
    file->set_attr("/", "target", std::vector<double>{target.x(), target.y(), target.z()});
    const Vec3d s3{start.x(), start.y(), start.z()}, t3{target.x(), target.y(), target.z()};
    if (!cfg.scenario.test.empty() && s3 == cfg.scenario.start && t3 == cfg.scenario.target)
      file->set_attr("/", "test", cfg.scenario.test);  // the named test flown (scenario.tests)
    file->set_attr("/", "trials_requested", opt.trials);
    write_policy_attrs(*file, opt.checkpoint, lee, opt.policy_kind);
    trials_t.emplace(*file, "/eval");
    if (opt.record_trajectories) traj_t.emplace(*file, "/trajectory");
  }

  const auto t0 = std::chrono::steady_clock::now();
  NavEnv env(cfg);
  std::vector<TrialResult> results;
  bool interrupted = false;
  for (int i = 0; i < opt.trials; ++i) {
    if (stop.load()) {
      interrupted = true;
      break;
    }
    const std::uint64_t seed = opt.seed + static_cast<std::uint64_t>(i);
    if (opt.begin_trial) opt.begin_trial(Rng::derive(seed, rng_stream::kPolicyNoise));
    StepObserver obs;
    if (traj_t || opt.on_step)
      obs = [&](const NavEnv& e, int step, const Eigen::Vector3d& a, double rew) {
        if (traj_t) traj_t->append(trajectory_row(i, step, e, a, rew, lee));
        if (opt.on_step) opt.on_step(i, e, step, a, rew);
      };
    const TrialResult r = run_trial(env, start, cfg.scenario.start_yaw, target, seed, policy, obs, opt.on_transition);
    results.push_back(r);
    if (trials_t) {
      const LearnerState ls = opt.learner_state ? opt.learner_state() : LearnerState{};
      EvalRow row;
      static_cast<TrialColumns&>(row) = trial_columns(i, seed, r);
      row.alpha = ls.alpha;
      row.updates = ls.updates;
      trials_t->append(row);
    }
    if (on_trial) on_trial(i, r);
  }
  EvalSummary s = summarize(results, opt.trials);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  s.interrupted = interrupted;
  if (file) {
    file->set_attr("/", "trials_completed", s.trials);
    file->set_attr("/", "success_pct", s.success_pct);
    file->set_attr("/", "wall_time_s", wall);  // provenance only, not reproducible
    file->commit(!interrupted);
  }
  return s;
}

}  // namespace huauv
