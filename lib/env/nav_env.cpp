#include "env/nav_env.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "common/rng_streams.hpp"
#include "config/config.hpp"
#include "config/geometry.hpp"

namespace huauv {

const char* collision_cause_name(CollisionCause c) {
  switch (c) {
    case CollisionCause::none: return "none";
    case CollisionCause::range: return "range";
    case CollisionCause::floor: return "floor";
    case CollisionCause::ceiling: return "ceiling";
    case CollisionCause::contact: return "contact";
  }
  return "?";
}

namespace {
double wrap_pi(double a) {
  a = std::fmod(a + M_PI, 2.0 * M_PI);
  if (a < 0) a += 2.0 * M_PI;
  return a - M_PI;
}
Vector3 to_vec(const Vec3d& v) { return {v[0], v[1], v[2]}; }
}  // namespace

int obs_dim(const TaskParams& t) { return kObsDim + (t.observe_depth ? 1 : 0) + (t.observe_velocity ? 3 : 0); }
int obs_velocity_index(const TaskParams& t) { return kObsDim + (t.observe_depth ? 1 : 0); }

void target_features(const Vector3& position, double yaw, const Vector3& target, float* out3) {
  const Vector3 d = target - position;
  const double horizontal = std::hypot(d.x(), d.y());
  out3[0] = static_cast<float>(wrap_pi(std::atan2(d.y(), d.x()) - yaw));
  out3[1] = static_cast<float>(std::atan2(d.z(), horizontal));
  out3[2] = static_cast<float>(d.norm());
}

TaskReward task_reward(const TaskParams& t, bool training, bool collision, const Vector3& before,
                       const Vector3& after, const Vector3& target) {
  TaskReward r;
  if (collision) {
    r.reward = t.reward_collide;
    return r;
  }
  if ((after - target).norm() < (training ? t.train_arrival_radius : t.arrival_radius)) {
    r.arrived = true;
    r.reward = t.reward_arrive;
    return r;
  }
  // Optional progress shaping (training only, off by default): k * (d_before - d_after).
  if (training && t.progress_reward > 0.0) r.reward += t.progress_reward * ((before - target).norm() - (after - target).norm());
  return r;
}

NavEnv::NavEnv(const ExperimentConfig& cfg)
    : cfg_(cfg),
      sim_(std::make_unique<Simulator>(cfg.scenario, cfg.sim, cfg.vehicle, cfg.medium, cfg.wind,
                                       cfg.current, cfg.sensor)),
      lee_(cfg.lee, cfg.vehicle) {
  control_steps_per_env_step_ = static_cast<int>(std::lround(cfg.task.step_duration / cfg.sim.control_dt));
  physics_steps_per_control_step_ = static_cast<int>(std::lround(cfg.sim.control_dt / cfg.sim.physics_dt));
  if (control_steps_per_env_step_ < 1 || physics_steps_per_control_step_ < 1)
    throw std::invalid_argument("NavEnv: step_duration >= control_dt >= physics_dt required");
  latency_control_steps_ = static_cast<int>(std::lround(cfg.task.action_latency / cfg.sim.control_dt));
  if (latency_control_steps_ < 0 || latency_control_steps_ >= control_steps_per_env_step_)
    throw std::invalid_argument("NavEnv: 0 <= action_latency < step_duration required");
  if (cfg.task.rng_streams != 1 && cfg.task.rng_streams != 2)
    throw std::invalid_argument("NavEnv: task.rng_streams must be 1 or 2");
}

void NavEnv::reset(const Vector3& start, double start_yaw, const Vector3& target, std::uint64_t seed) {
  sim_->reset(start, start_yaw, seed);
  ep_ = EpisodeState{};
  ep_.start = start;
  ep_.start_yaw = start_yaw;
  ep_.target = target;
  ep_.scan = sim_->range_scan();
  update_observation();
}

void NavEnv::reset_training(std::uint64_t seed, std::uint64_t episode_index) {
  const Scenario& s = cfg_.scenario;
  ep_ = EpisodeState{};
  ep_.training = true;
  ep_.episode_index = episode_index;
  if (cfg_.task.start_sampling == StartSampling::tank) {
    // The first leg crosses the surface: the start is in the medium the first target is not.
    goal_rng_.reseed(Rng::derive(seed, rng_stream::kTank));
    const bool first_water = (episode_index % 2) == 0;
    ep_.start = sample_tank_point(!first_water, {}, 0.0, goal_rng_);
    ep_.start_yaw = goal_rng_.uniform(-M_PI, M_PI);
  } else {
    // task.rng_streams 1 (runs made before 2): the wind's stream, so the first target was made of
    // the initial wind's numbers.
    goal_rng_.reseed(Rng::derive(seed, cfg_.task.rng_streams == 1 ? rng_stream::kGoalsV1 : rng_stream::kGoals));
    ep_.start = to_vec(s.start);
    ep_.start_yaw = s.start_yaw;
  }
  sim_->reset(ep_.start, ep_.start_yaw, seed);
  ep_.target = ep_.start;  // "previous target" for the first draw's clearance rule
  draw_training_target();
  ep_.scan = sim_->range_scan();
  update_observation();
}

Vector3 NavEnv::sample_goal(bool water, const Vector3& previous, Rng& rng) const {
  const TaskParams& t = cfg_.task;
  const Scenario& s = cfg_.scenario;
  const auto& zr = water ? t.goal_z_water : t.goal_z_air;
  // Rejection sampling (docs/model.md §5); bounded so a config with no admissible goal fails loudly.
  for (int attempt = 0; attempt < 100000; ++attempt) {
    const double x = rng.uniform(t.goal_x[0], t.goal_x[1]);
    const double y = rng.uniform(t.goal_y[0], t.goal_y[1]);
    const double z = rng.uniform(zr[0], zr[1]);
    if (std::fabs(x - s.start[0]) < t.goal_clear_start && std::fabs(y - s.start[1]) < t.goal_clear_start) continue;
    if (std::fabs(x - previous.x()) < t.goal_clear_previous && std::fabs(y - previous.y()) < t.goal_clear_previous)
      continue;
    bool near_riser = false;
    for (const Riser& r : s.risers)
      near_riser |= std::fabs(x - r.x) < t.goal_clear_riser && std::fabs(y - r.y) < t.goal_clear_riser;
    if (near_riser) continue;
    return {x, y, z};
  }
  throw std::runtime_error("goal sampler: no admissible target in task.goal_x/goal_y after 100000 draws");
}

Vector3 NavEnv::sample_tank_point(bool water, const std::vector<Vector3>& avoid, double clear, Rng& rng) const {
  const TaskParams& t = cfg_.task;
  const Scenario& s = cfg_.scenario;
  const auto& zr = water ? t.goal_z_water : t.goal_z_air;
  const double half = s.tank_half_width - t.tank_clearance;
  if (half <= 0.0) throw std::runtime_error("tank sampler: task.tank_clearance leaves no room inside the tank");
  const double band_lo = std::max(-half, half - t.tank_edge_band);
  for (int attempt = 0; attempt < 100000; ++attempt) {
    double x, y;
    // Only a config with an edge fraction draws the extra numbers, so 0 keeps every earlier run.
    if (t.tank_edge_fraction > 0.0 && rng.uniform(0.0, 1.0) < t.tank_edge_fraction) {
      const int wall = static_cast<int>(rng.uniform(0.0, 4.0));  // +x, +y, -x, -y
      const double along = rng.uniform(-half, half);
      const double depth = (wall < 2 ? 1.0 : -1.0) * rng.uniform(band_lo, half);  // centre towards the wall
      x = wall % 2 == 0 ? depth : along;
      y = wall % 2 == 0 ? along : depth;
    } else {
      x = rng.uniform(-half, half);
      y = rng.uniform(-half, half);
    }
    const double z = rng.uniform(zr[0], zr[1]);
    // The walls' clearance is the square drawn from (check_pose's near_wall rule).
    bool ok = true;
    for (const Riser& r : s.risers) ok &= clear_of_riser(r, x, y, z, t.tank_clearance);
    for (const Vector3& a : avoid) ok &= std::hypot(x - a.x(), y - a.y()) >= clear;
    if (ok) return {x, y, z};
  }
  throw std::runtime_error("tank sampler: no admissible point after 100000 draws (task.tank_clearance too large?)");
}

void NavEnv::draw_training_target() {
  const bool water = ((ep_.episode_index + static_cast<std::uint64_t>(ep_.targets_drawn)) % 2) == 0;
  if (cfg_.task.start_sampling == StartSampling::tank) {
    // The first draw's "previous target" is the start, so every leg is at least
    // goal_clear_previous long horizontally.
    ep_.target = sample_tank_point(water, {ep_.target}, cfg_.task.goal_clear_previous, goal_rng_);
  } else {
    ep_.target = sample_goal(water, ep_.target, goal_rng_);
  }
  ++ep_.targets_drawn;
}

void NavEnv::set_target(const Vector3& target) {
  ep_.target = target;
  update_observation();
}

double NavEnv::distance_to_target() const { return (sim_->state().position - ep_.target).norm(); }

void NavEnv::update_observation() {
  const VehicleState& st = sim_->state();
  const int n = std::min(ep_.scan.count, 20);
  for (int i = 0; i < 20; ++i) obs_[i] = i < n ? static_cast<float>(ep_.scan.range[i]) : 0.0f;
  for (int i = 0; i < 3; ++i) obs_[20 + i] = static_cast<float>(ep_.prev_action[i]);
  target_features(st.position, st.yaw(), ep_.target, obs_.data() + 23);
  if (cfg_.task.observe_depth) obs_[kObsDepth] = static_cast<float>(st.position.z());
  if (cfg_.task.observe_velocity) {
    const double c = std::cos(st.yaw()), sn = std::sin(st.yaw());
    const Vector3& v = st.linear_velocity;
    float* out = obs_.data() + obs_velocity_index(cfg_.task);
    out[0] = static_cast<float>(c * v.x() + sn * v.y());   // forward
    out[1] = static_cast<float>(-sn * v.x() + c * v.y());  // left
    out[2] = static_cast<float>(v.z());
  }
}

template <class RefFn>
StepResult NavEnv::advance(RefFn&& reference, const Eigen::Vector3d& action) {
  const TaskParams& t = cfg_.task;
  const Scenario& s = cfg_.scenario;
  StepResult r;
  const double dt = cfg_.sim.physics_dt;
  const double d_before = distance_to_target();
  for (int k = 0; k < control_steps_per_env_step_ && !r.collision; ++k) {
    const Vector4 omega = lee_.rotor_speeds(sim_->state(), reference(sim_->state()));
    for (int j = 0; j < physics_steps_per_control_step_; ++j) {
      sim_->step(omega);
      // Air or water by the local free surface (z = 0 without waves).
      if (sim_->state().medium() == Medium::air) ep_.t_air += dt;
      else ep_.t_under += dt;
    }
    // Geometric bounds and physical contact end the episode at once (docs/model.md §5).
    const double z = sim_->state().position.z();
    if (sim_->contact()) r.cause = CollisionCause::contact;
    else if (z < s.floor_z + t.floor_margin) r.cause = CollisionCause::floor;
    else if (z > s.ceiling_z) r.cause = CollisionCause::ceiling;
    r.collision = r.cause != CollisionCause::none;
  }
  // One scan per env step (5 Hz sensor, docs/model.md §3); a near return is a collision.
  ep_.scan = sim_->range_scan();
  if (!r.collision && ep_.scan.min() < t.collision_range) {
    r.collision = true;
    r.cause = CollisionCause::range;
  }
  ++ep_.step;
  ep_.prev_action = action;
  // The rule of task_reward, written out here as it always was: the episode return sums these
  // doubles, and the same arithmetic in another place may round differently (FMA contraction).
  if (r.collision) {
    r.reward = t.reward_collide;
  } else if (distance_to_target() < (ep_.training ? t.train_arrival_radius : t.arrival_radius)) {
    r.arrived = true;
    r.reward = t.reward_arrive;
    ++ep_.arrivals;
    if (ep_.training) {
      // Arrival does not end a training episode: a new target is drawn (docs/model.md §5).
      if (t.teleport_on_arrival) {
        sim_->reset(ep_.start, ep_.start_yaw, goal_rng_.next_u64());
        ep_.scan = sim_->range_scan();
      }
      draw_training_target();
    }
  }
  // Optional progress shaping (training only, off by default): k * (d_before - d_after).
  if (ep_.training && t.progress_reward > 0.0 && !r.collision && !r.arrived)
    r.reward += t.progress_reward * (d_before - distance_to_target());
  r.timeout = !r.collision && ep_.step >= t.max_steps;
  update_observation();
  return r;
}

StepResult NavEnv::step(const Eigen::Vector3d& action_in) {
  const Eigen::Vector3d action = action_in.cwiseMax(-1.0).cwiseMin(1.0);
  const TaskParams& t = cfg_.task;
  // The previous action acts for the first latency_control_steps_ control steps (latency).
  const Eigen::Vector3d previous = ep_.prev_action;
  int control_step = 0;
  return advance(
      [&](const VehicleState& st) {
        return velocity_command_reference(control_step++ < latency_control_steps_ ? previous : action, st, t);
      },
      action);
}

StepResult NavEnv::step_lee_baseline() {
  // trajectory_reference is the docs/model.md §4 step reference for reference_speed 0. It is evaluated
  // at the start of each control step, on the control-step clock.
  const double speed = cfg_.lee.reference_speed;
  int control_step = ep_.step * control_steps_per_env_step_;
  return advance(
      [&](const VehicleState&) {
        return trajectory_reference(ep_.start, ep_.target, speed, cfg_.sim.control_dt * control_step++);
      },
      Eigen::Vector3d::Zero());
}

YMirror::YMirror(const ExperimentConfig& cfg)
    : beams_(std::min(cfg.sensor.beams, 20)), velocity_(cfg.task.observe_velocity ? obs_velocity_index(cfg.task) : -1) {
  auto refuse = [](const std::string& why) {
    throw ConfigError("agent.mirror_augmentation: " + why + ", so the flight reflected in y is not a flight of this world");
  };
  const SensorParams& sp = cfg.sensor;
  // update_observation keeps the first 20 beams: all of them only when there are at most 20.
  if (sp.fov_min_deg != -sp.fov_max_deg || (sp.beams == 1 && sp.fov_min_deg != 0.0) || sp.beams > 20) {
    std::ostringstream o;
    o << "the sensor fan (" << sp.beams << " beams, " << sp.fov_min_deg << " to " << sp.fov_max_deg
      << " deg) is not symmetric about the body x axis, or has more than the 20 observed beams";
    refuse(o.str());
  }
  // The wind and current processes are isotropic in x-y only without a mean.
  if (cfg.wind.enabled && cfg.wind.mu != 0.0) refuse("wind.mu is not 0");
  if (cfg.current.model != CurrentModel::none && cfg.current.velocity[1] != 0.0) refuse("current.velocity has a y component");
  const Scenario& s = cfg.scenario;
  // Tank starts are drawn from a square centred on the tank axis, with a yaw uniform in
  // [-pi, pi): a distribution symmetric in y.
  if (cfg.task.start_sampling == StartSampling::fixed && (s.start[1] != 0.0 || s.start_yaw != 0.0))
    refuse("the training start pose is not on y = 0 facing +x");
  for (const Riser& r : s.risers) {
    bool twin = false;
    for (const Riser& q : s.risers)
      twin |= q.x == r.x && q.y == -r.y && q.radius == r.radius && q.z_min == r.z_min && q.z_max == r.z_max;
    if (!twin) {
      std::ostringstream o;
      o << "the riser at (" << r.x << ", " << r.y << ") has no mirror image at (" << r.x << ", " << -r.y << ")";
      refuse(o.str());
    }
  }
}

Observation YMirror::observation(const Observation& o) const {
  Observation m = o;
  for (int i = 0; i < beams_; ++i) m[i] = o[beams_ - 1 - i];
  // 0 - x, not -x: the mirror of a zero is +0, as the mirrored flight computes it (reset's
  // previous action), so reflected observations are bit-identical to the mirrored flight's.
  m[22] = 0.0f - o[22];  // previous action's yaw change
  m[23] = 0.0f - o[23];  // heading error to the target
  if (velocity_ >= 0) m[velocity_ + 1] = 0.0f - o[velocity_ + 1];  // left velocity
  return m;
}

std::array<float, kActDim> YMirror::action(const float* a) const { return {a[0], a[1], 0.0f - a[2]}; }

}  // namespace huauv
