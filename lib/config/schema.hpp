// The config schema: every key, its range or names, and its tags, in one field list per struct
// of params.hpp (which declares each key's type and default). The parser, the dumper, the
// unknown-key check, the key tags and the comparisons all walk these lists, so a key exists in
// exactly one place. Internal to lib/config; the public face is config.hpp.
#pragma once
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "config/config.hpp"
#include "config/params.hpp"

namespace huauv::config_detail {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A key's name and tags (KeyTag); a key below a tagged section has the section's tags too.
struct Key {
  Key(const char* n, unsigned t = 0) : name(n), tags(t) {}  // NOLINT: plain names convert
  std::string name;
  unsigned tags = 0;
};

// Allowed interval for a number. Every number must also be finite.
struct Range {
  double lo = -kInf, hi = kInf;
  bool lo_open = false, hi_open = false;
};
inline const Range any{};
inline const Range positive{0.0, kInf, true, false};
inline const Range nonneg{0.0, kInf, false, false};
inline const Range unit{0.0, 1.0, false, false};

template <class E>
struct EnumNames {
  std::vector<std::pair<const char*, E>> names;
};
inline const EnumNames<MediumProfile> kProfiles{{
#define HUAUV_MEDIUM_NAME(name) {#name, MediumProfile::name},
    HUAUV_MEDIUM_MODELS(HUAUV_MEDIUM_NAME)
#undef HUAUV_MEDIUM_NAME
}};
inline const EnumNames<CurrentModel> kCurrents{
    {{"none", CurrentModel::none}, {"constant", CurrentModel::constant}, {"ou", CurrentModel::ou}}};
inline const EnumNames<CriticLoss> kCriticLosses{{{"huber", CriticLoss::huber}, {"mse", CriticLoss::mse}}};
inline const EnumNames<AgentNoise> kNoises{{{"ou", AgentNoise::ou}, {"gaussian", AgentNoise::gaussian}}};
inline const EnumNames<Precision> kPrecisions{{{"fp32", Precision::fp32}, {"bf16", Precision::bf16}}};
inline const EnumNames<StartSampling> kStartSamplings{
    {{"fixed", StartSampling::fixed}, {"tank", StartSampling::tank}}};
inline const EnumNames<HerStrategy> kHerStrategies{{{"none", HerStrategy::none},
                                                    {"future", HerStrategy::future},
                                                    {"final", HerStrategy::final_goal},
                                                    {"episode", HerStrategy::episode}}};
// The one table of method names (config/names.hpp reads it).
inline const EnumNames<Method> kMethods{
    {{"lee", Method::lee}, {"ddpg", Method::ddpg}, {"sac", Method::sac}, {"td3", Method::td3}}};

// Keys added after the fact whose absence from a stored config (one written before the key
// existed) means another value than this binary's default: what the older binaries did.
struct StoredDefault {
  const char* path;
  const char* value;  // YAML text
  const char* why;
};
inline const std::vector<StoredDefault> kStoredDefaults{
    {"task.rng_streams", "1", "written before task.rng_streams: its run drew the old streams"},
};

// ---------------------------------------------------------------------------------------------
// Field lists. A visitor V has operator()(Key, field[, Range or EnumNames]), section(Key, struct),
// list(Key, vector of structs) and refuse(name, why) for a name that is no key.
template <class V>
void fields(V& v, Riser& r) {
  v("x", r.x);
  v("y", r.y);
  v("radius", r.radius, positive);
  v("z_min", r.z_min);
  v("z_max", r.z_max);
}
template <class V>
void fields(V& v, Rotor& r) {
  v("position", r.position);
  v("direction", r.direction, Range{-1, 1});
}
template <class V>
void fields(V& v, Scenario& s) {
  v("name", s.name);
  v("tank_half_width", s.tank_half_width, positive);
  v("wall_thickness", s.wall_thickness, positive);
  v("wall_z_min", s.wall_z_min);
  v("wall_z_max", s.wall_z_max);
  v("floor_z", s.floor_z);
  v("ceiling_z", s.ceiling_z);
  v.list("risers", s.risers);
  v({"start", kTagReplicate}, s.start);
  v("start_yaw", s.start_yaw, Range{-M_PI, M_PI});
  v({"target", kTagReplicate}, s.target);
  v({"tests", kTagLabel}, s.tests);
  v({"test", kTagLabel | kTagReplicate}, s.test);
}
template <class V>
void fields(V& v, SimParams& p) {
  v("physics_dt", p.physics_dt, Range{0.0, 0.01, true, false});
  v("control_dt", p.control_dt, Range{0.0, 0.01, true, false});
  v("gravity", p.gravity, positive);
}
template <class V>
void fields(V& v, VehicleParams& p) {
  v("mass", p.mass, positive);
  v("inertia", p.inertia, positive);
  v("collision_box", p.collision_box, positive);
  v.list("rotors", p.rotors);
  v("force_constant", p.force_constant, positive);
  v("moment_constant", p.moment_constant, nonneg);
  v("motor_time_constant_up", p.motor_time_constant_up, positive);
  v("motor_time_constant_down", p.motor_time_constant_down, positive);
  v("max_rotor_speed", p.max_rotor_speed, positive);
  v("rotor_drag_coefficient", p.rotor_drag_coefficient, nonneg);
  v("rolling_moment_coefficient", p.rolling_moment_coefficient, nonneg);
}
template <class V>
void fields(V& v, WavesParams& p) {
  v("amplitude", p.amplitude, nonneg);
  v("period", p.period, positive);
  v("direction", p.direction, Range{-M_PI, M_PI});
}
template <class V>
void fields(V& v, MediumParams& p) {
  v("profile", p.profile, kProfiles);
  v("fluid_density", p.fluid_density, positive);
  v("volume", p.volume, nonneg);
  v("box_height", p.box_height, positive);
  v("added_mass_linear", p.added_mass_linear, nonneg);
  v("added_mass_rotational", p.added_mass_rotational);
  v("linear_damping", p.linear_damping, nonneg);
  v("quadratic_damping", p.quadratic_damping, nonneg);
  v("accel_filter", p.accel_filter, Range{0.0, 1.0, false, true});
  v("water_thrust_factor", p.water_thrust_factor, nonneg);
  v("added_mass", p.added_mass);
  v("coriolis", p.coriolis);
  v("damping", p.damping);
  v("buoyancy", p.buoyancy);
  v.section("waves", p.waves);
}
template <class V>
void fields(V& v, WindParams& p) {
  v("enabled", p.enabled);
  v("theta", p.theta, Range{0.0, 1.0, false, false});
  v("mu", p.mu);
  v("sigma", p.sigma, nonneg);
  v("period", p.period, positive);
}
template <class V>
void fields(V& v, CurrentParams& p) {
  v("model", p.model, kCurrents);
  v("velocity", p.velocity);
  v("theta", p.theta, Range{0.0, 1.0, false, false});
  v("sigma", p.sigma, nonneg);
  v("period", p.period, positive);
}
template <class V>
void fields(V& v, SensorParams& p) {
  v({"beams", kTagInterface}, p.beams, Range{1, 64});
  v({"fov_min_deg", kTagInterface}, p.fov_min_deg, Range{-180, 180});
  v({"fov_max_deg", kTagInterface}, p.fov_max_deg, Range{-180, 180});
  v("mount_height", p.mount_height);
  v({"range_min", kTagInterface}, p.range_min, nonneg);
  v({"range_max", kTagInterface}, p.range_max, positive);
  v({"no_return", kTagInterface}, p.no_return);
  v("noise_std_air", p.noise_std_air, nonneg);
  v("noise_std_water", p.noise_std_water, nonneg);
  v({"range_max_water", kTagInterface}, p.range_max_water, positive);
}
template <class V>
void fields(V& v, LeeParams& p) {
  v("position_gain", p.position_gain, nonneg);
  v("velocity_gain", p.velocity_gain, nonneg);
  v("attitude_gain", p.attitude_gain, nonneg);
  v("angular_rate_gain", p.angular_rate_gain, nonneg);
  v("mass", p.mass, positive);
  v("gravity", p.gravity, positive);
  v({"reference_speed", kTagLeeOnly}, p.reference_speed, nonneg);
}
template <class V>
void fields(V& v, TaskParams& p) {
  v({"step_duration", kTagInterface}, p.step_duration, positive);
  v("max_steps", p.max_steps, Range{1, 1e7});
  v({"v_max", kTagInterface}, p.v_max, nonneg);
  v({"vz_max", kTagInterface}, p.vz_max, nonneg);
  v({"yaw_max", kTagInterface}, p.yaw_max, nonneg);
  v("arrival_radius", p.arrival_radius, positive);
  v("reward_arrive", p.reward_arrive);
  v("reward_collide", p.reward_collide);
  v("collision_range", p.collision_range, nonneg);
  v("floor_margin", p.floor_margin, nonneg);
  v("teleport_on_arrival", p.teleport_on_arrival);
  v("train_arrival_radius", p.train_arrival_radius, positive);
  v("progress_reward", p.progress_reward, nonneg);
  v("action_latency", p.action_latency, nonneg);
  v("goal_x", p.goal_x);
  v("goal_y", p.goal_y);
  v("goal_z_air", p.goal_z_air);
  v("goal_z_water", p.goal_z_water);
  v("goal_clear_start", p.goal_clear_start, nonneg);
  v("goal_clear_previous", p.goal_clear_previous, nonneg);
  v("goal_clear_riser", p.goal_clear_riser, nonneg);
  v("start_sampling", p.start_sampling, kStartSamplings);
  v("tank_clearance", p.tank_clearance, nonneg);
  v("tank_edge_fraction", p.tank_edge_fraction, unit);
  v("tank_edge_band", p.tank_edge_band, positive);
  v({"observe_depth", kTagInterface}, p.observe_depth);
  v({"observe_velocity", kTagInterface}, p.observe_velocity);
  v({"rng_streams", kTagLearnerOnly}, p.rng_streams, Range{1, 2});
}
template <class V>
void fields(V& v, HerParams& p) {
  v("strategy", p.strategy, kHerStrategies);
  v("k", p.k, Range{1, 64});
}
template <class V>
void fields(V& v, AgentParams& p) {
  v({"actor_hidden", kTagInterface}, p.actor_hidden, Range{1, 65536});
  v("critic_hidden", p.critic_hidden, Range{1, 65536});
  v("actor_lr", p.actor_lr, positive);
  v("critic_lr", p.critic_lr, positive);
  v("alpha_lr", p.alpha_lr, nonneg);
  v("lr_decay_to", p.lr_decay_to, Range{0.0, 1.0, true, false});
  v("gamma", p.gamma, unit);
  v("tau", p.tau, unit);
  v("batch_size", p.batch_size, Range{1, 1e6});
  v("buffer_size", p.buffer_size, Range{1, 1e8});
  v("warmup", p.warmup, nonneg);
  // Bounded: the training loop counts a fractional credit down by 1, which past 2^53 never ends.
  v("updates_per_step", p.updates_per_step, Range{0, 1000});
  v("arrival_repeats", p.arrival_repeats, Range{1, 100});
  v("mirror_augmentation", p.mirror_augmentation);
  v.section("her", p.her);
  v("grad_clip", p.grad_clip, nonneg);
  v("critic_loss", p.critic_loss, kCriticLosses);
  v("noise", p.noise, kNoises);
  v("noise_theta", p.noise_theta, nonneg);
  v("noise_sigma", p.noise_sigma, nonneg);
  v("noise_sigma_min", p.noise_sigma_min, nonneg);
  v("noise_decay", p.noise_decay, unit);
  v("init_alpha", p.init_alpha, positive);
  v("target_entropy", p.target_entropy);
  v("policy_delay", p.policy_delay, Range{1, 1000});
  v("target_noise", p.target_noise, nonneg);
  v("target_noise_clip", p.target_noise_clip, nonneg);
  v("precision", p.precision, kPrecisions);
}
template <class V>
void fields(V& v, TrainParams& p) {
  v({"episodes", kTagResumable}, p.episodes, Range{1, 1e8});
  v("eval_every", p.eval_every, Range{0, 1e8});
  v("checkpoint_every", p.checkpoint_every, Range{1, 1e8});
  v({"keep_checkpoints_every", kTagResumable | kTagOutput}, p.keep_checkpoints_every, Range{0, 1e8});
  // Output, but fixed for a run: the /steps table covers every episode or none.
  v({"log_steps", kTagOutput}, p.log_steps);
}
template <class V>
void fields(V& v, EvalParams& p) {
  v({"trials", kTagReplicate}, p.trials, Range{1, 1e7});
  v("explore", p.explore);
  v("noise_sigma", p.noise_sigma, Range{0, 10});
  v("continue_training", p.continue_training);
  v("restart_alpha", p.restart_alpha, Range{0, 1e3});
}
template <class V>
void fields(V& v, ComputeParams& p) {
  v("threads", p.threads, Range{1, 256});
  v("fill_cores", p.fill_cores, Range{0, 256});
  // The name for agent.precision: refused with where it is, since a compute key is no
  // part of the experiment's identity and precision changes the results.
  v.refuse("precision",
           "precision changes the results, so it is an experiment key, not a compute one: set agent.precision "
           "(fp32 or bf16)");
}
// The whole config: the scenario first (a name, a file or a mapping, composed in compose.cpp),
// then the rest in dump order.
template <class V>
void fields(V& v, ExperimentConfig& c) {
  v.section("scenario", c.scenario);
  v({"method", kTagInterface}, c.method, kMethods);
  v({"seed", kTagReplicate}, c.seed);
  v.section("sim", c.sim);
  v.section("vehicle", c.vehicle);
  v.section("medium", c.medium);
  v.section("wind", c.wind);
  v.section("current", c.current);
  v.section("sensor", c.sensor);
  v.section("lee", c.lee);
  v.section("task", c.task);
  v.section({"agent", kTagLearnerOnly}, c.agent);
  v.section({"train", kTagLearnerOnly}, c.train);
  v.section("eval", c.eval);
  // Read, never dumped: results do not depend on it (params.hpp, ComputeParams).
  v.section({"compute", kTagCompute}, c.compute);
}

// A visitor that ignores what it has no use for: derive and override.
struct NullVisitor {
  template <class T, class... A>
  void operator()(const Key&, T&, A&&...) {}
  template <class S>
  void section(const Key&, S&) {}
  template <class S>
  void list(const Key&, std::vector<S>&) {}
  void refuse(const char*, const char*) {}
};

}  // namespace huauv::config_detail
