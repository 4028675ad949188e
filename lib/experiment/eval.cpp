#include "experiment/eval.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "config/config.hpp"
#include "experiment/version.hpp"
#include "io/h5_output.hpp"

namespace huauv {

namespace {

// Rng::derive stream of the policy noise of an evaluation trial (the simulator uses 101-103).
constexpr std::uint64_t kPolicyNoiseStream = 201;

using io::Column;
using io::DType;

const std::vector<Column>& eval_columns() {
  static const std::vector<Column> cols = {
      {"trial", DType::i32, 1, "", "trial index i"},
      {"seed", DType::i64, 1, "", "trial seed S + i"},
      {"success", DType::i32, 1, "", "1 if the target was reached"},
      {"outcome", DType::i32, 1, "", "0 arrived, 1 collision, 2 time-out"},
      {"collision_cause", DType::i32, 1, "", "0 none, 1 range < collision_range, 2 floor, 3 ceiling, 4 contact"},
      {"t_air", DType::f64, 1, "s", "simulated time with z > 0"},
      {"t_under", DType::f64, 1, "s", "simulated time with z <= 0"},
      {"steps", DType::i32, 1, "", "env steps (0.2 s each)"},
      {"final_distance", DType::f64, 1, "m", "distance to the target at the end"},
      {"alpha", DType::f64, 1, "", "SAC temperature after the trial (0 for DDPG, TD3 and lee)"},
      {"updates", DType::i64, 1, "", "network updates made during this evaluation so far (eval.continue_training)"},
  };
  return cols;
}

const std::vector<Column>& trajectory_columns() {
  static const std::vector<Column> cols = {
      {"trial", DType::i32, 1, "", "trial index"},
      {"step", DType::i32, 1, "", "0 = reset state, k = after env step k"},
      {"time", DType::f64, 1, "s", "simulated time"},
      {"position", DType::f64, 3, "m", "body origin, world ENU"},
      {"orientation", DType::f64, 4, "", "quaternion w, x, y, z (body FLU to world)"},
      {"linear_velocity", DType::f64, 3, "m/s", "world frame"},
      {"angular_velocity", DType::f64, 3, "rad/s", "body frame"},
      {"rotor_speed", DType::f64, 4, "rad/s", "actual rotor speeds"},
      {"action", DType::f64, 3, "", "agent action in [-1,1]^3 applied during this step (NaN for lee)"},
      {"ranges", DType::f32, 20, "m", "range scan after the step (20 = no return, 0 = closer than range_min)"},
      {"medium", DType::u8, 1, "", "0 air (z > 0), 1 water"},
      {"distance", DType::f64, 1, "m", "distance to the target"},
      {"reward", DType::f64, 1, "", "reward of this step"},
  };
  return cols;
}

void write_step(io::Table& t, int trial, int step, const NavEnv& env, const Eigen::Vector3d& action, double reward,
                bool lee) {
  const VehicleState& s = env.vehicle();
  t.put(0, trial);
  t.put(1, step);
  t.put(2, s.time);
  t.put(3, s.position.data(), 3);
  const double q[4] = {s.orientation.w(), s.orientation.x(), s.orientation.y(), s.orientation.z()};
  t.put(4, q, 4);
  t.put(5, s.linear_velocity.data(), 3);
  t.put(6, s.angular_velocity.data(), 3);
  t.put(7, s.rotor_speed.data(), 4);
  const double nan3[3] = {NAN, NAN, NAN};
  t.put(8, lee ? nan3 : action.data(), 3);
  t.put(9, env.observation().data(), 20);
  t.put(10, static_cast<int>(s.medium()));
  t.put(11, env.distance_to_target());
  t.put(12, reward);
  t.end_row();
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / v.size();
}
// Population std (numpy's default), as the paper's "mean ± std over 100 trials".
double stdev(const std::vector<double>& v) {
  if (v.empty()) return 0.0;
  const double m = mean(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / v.size());
}

}  // namespace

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
  s.t_air_mean = mean(ta);
  s.t_air_std = stdev(ta);
  s.t_under_mean = mean(tu);
  s.t_under_std = stdev(tu);
  s.steps_mean = mean(st);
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
  io::Table* trials_t = nullptr;
  io::Table* traj_t = nullptr;
  if (!opt.out.empty()) {
    file.emplace(io::H5Output::create(opt.out));
    file->set_attr("/", "config", config_yaml);
    file->set_attr("/", "seed", opt.seed);
    file->set_attr("/", "version", version_string());
    file->set_attr("/", "git_commit", git_commit());
    file->set_attr("/", "kind", "eval");
    file->set_attr("/", "method", method_name(cfg.method));
    file->set_attr("/", "scenario", cfg.scenario.name);
    file->set_attr("/", "start", std::vector<double>{start.x(), start.y(), start.z()});
    file->set_attr("/", "target", std::vector<double>{target.x(), target.y(), target.z()});
    const Vec3d s3{start.x(), start.y(), start.z()}, t3{target.x(), target.y(), target.z()};
    if (!cfg.scenario.test.empty() && s3 == cfg.scenario.start && t3 == cfg.scenario.target)
      file->set_attr("/", "test", cfg.scenario.test);  // the named test flown (scenario.tests)
    file->set_attr("/", "trials_requested", opt.trials);
    file->set_attr("/", "checkpoint", opt.checkpoint);
    file->set_attr("/", "policy", std::string(lee ? "lee" : policy_kind_name(opt.policy_kind)));
    trials_t = &file->table("/eval", eval_columns());
    if (opt.record_trajectories) traj_t = &file->table("/trajectory", trajectory_columns());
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
    if (opt.begin_trial) opt.begin_trial(Rng::derive(seed, kPolicyNoiseStream));
    StepObserver obs;
    if (traj_t)
      obs = [&](const NavEnv& e, int step, const Eigen::Vector3d& a, double rew) { write_step(*traj_t, i, step, e, a, rew, lee); };
    const TrialResult r = run_trial(env, start, cfg.scenario.start_yaw, target, seed, policy, obs, opt.on_transition);
    results.push_back(r);
    if (trials_t) {
      io::Table& t = *trials_t;
      t.put(0, i);
      t.put(1, static_cast<std::int64_t>(seed));
      t.put(2, r.success);
      t.put(3, static_cast<int>(r.outcome));
      t.put(4, static_cast<int>(r.cause));
      t.put(5, r.t_air);
      t.put(6, r.t_under);
      t.put(7, r.steps);
      t.put(8, r.final_distance);
      const LearnerState ls = opt.learner_state ? opt.learner_state() : LearnerState{};
      t.put(9, ls.alpha);
      t.put(10, ls.updates);
      t.end_row();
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
