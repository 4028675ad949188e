// Config parsing, dumping and validation. One field list per struct (`fields(v, s)`) drives the
// parser, the dumper and the unknown-key check, so a key exists in exactly one place.
#include "config/config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

namespace huauv {

const char* const kDefaultConfigYaml =
    "# huauv embedded default: Lee baseline, env 1, air -> water (SPEC §5 Table II), on a 0.25 m/s\n"
    "# trajectory reference (the SPEC §4 step reference, reference_speed 0, overshoots the floor)\n"
    "scenario: env1\n"
    "method: lee\n"
    "lee: {reference_speed: 0.25}\n";

const char* const kQuickConfigYaml =
    "# huauv embedded quick experiment: a small DDPG agent on env 1 (minutes on a laptop)\n"
    "scenario: env1\n"
    "method: ddpg\n"
    "agent: {actor_hidden: [64, 64], critic_hidden: [64, 64], actor_lr: 1.0e-3, critic_lr: 1.0e-3, tau: 0.005,\n"
    "        batch_size: 64, buffer_size: 20000, warmup: 256}\n"
    "task: {train_arrival_radius: 0.5, progress_reward: 10.0}\n"
    "train: {episodes: 30, checkpoint_every: 10}\n"
    "eval: {trials: 20}\n";

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Allowed interval for a number. Every number must also be finite.
struct Range {
  double lo = -kInf, hi = kInf;
  bool lo_open = false, hi_open = false;
};
const Range any{};
const Range positive{0.0, kInf, true, false};
const Range nonneg{0.0, kInf, false, false};
const Range unit{0.0, 1.0, false, false};
const Range unit_open{0.0, 1.0, true, true};

template <class E>
struct EnumNames {
  std::vector<std::pair<const char*, E>> names;
};
const EnumNames<MediumProfile> kProfiles{{
#define HUAUV_MEDIUM_NAME(name) {#name, MediumProfile::name},
    HUAUV_MEDIUM_MODELS(HUAUV_MEDIUM_NAME)
#undef HUAUV_MEDIUM_NAME
}};
const EnumNames<CurrentModel> kCurrents{{{"none", CurrentModel::none},
                                         {"constant", CurrentModel::constant},
                                         {"ou", CurrentModel::ou}}};
const EnumNames<Method> kMethods{{{"lee", Method::lee},
                                  {"ddpg", Method::ddpg},
                                  {"sac", Method::sac},
                                  {"td3", Method::td3}}};

std::string fmt_num(double x) {
  std::ostringstream o;
  o.precision(17);
  o << x;
  return o.str();
}

// Shortest text that reads back to the same double (so dumps round-trip bit-exactly).
std::string shortest(double x) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, x);
  std::string s(buf, res.ptr);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // keep it a float in YAML
  return s;
}

std::string range_text(const Range& r) {
  std::string s;
  if (r.lo > -kInf && r.hi < kInf)
    return std::string(r.lo_open ? "in (" : "in [") + fmt_num(r.lo) + ", " + fmt_num(r.hi) +
           (r.hi_open ? ")" : "]");
  if (r.lo > -kInf) return std::string(r.lo_open ? "> " : ">= ") + fmt_num(r.lo);
  if (r.hi < kInf) return std::string(r.hi_open ? "< " : "<= ") + fmt_num(r.hi);
  return "finite";
}

bool in_range(double x, const Range& r) {
  if (!std::isfinite(x)) return false;
  if (r.lo_open ? !(x > r.lo) : !(x >= r.lo)) return false;
  if (r.hi_open ? !(x < r.hi) : !(x <= r.hi)) return false;
  return true;
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> d(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) d[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t prev = d[0];
    d[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t cur = d[j];
      d[j] = std::min({d[j] + 1, d[j - 1] + 1, prev + (a[i - 1] == b[j - 1] ? 0 : 1)});
      prev = cur;
    }
  }
  return d[b.size()];
}

// ---------------------------------------------------------------------------------------------
// Parser visitor: reads fields from a YAML map, records which keys it consumed.
class Parser {
 public:
  Parser(YAML::Node node, std::string prefix, const std::string& source,
         std::map<std::string, YAML::Mark>* marks)
      : node_(std::move(node)), prefix_(std::move(prefix)), source_(source), marks_(marks) {}

  [[noreturn]] void fail(const YAML::Mark& m, const std::string& key, const std::string& msg) const {
    std::ostringstream o;
    o << source_;
    if (m.line >= 0) o << ":" << (m.line + 1) << ":" << (m.column + 1);
    o << ": " << key << ": " << msg;
    throw ConfigError(o.str());
  }

  std::string full(const std::string& key) const { return prefix_.empty() ? key : prefix_ + "." + key; }

  // Returns the value node for key, or an invalid node if absent. Marks the key consumed.
  YAML::Node take(const std::string& key) {
    known_.push_back(key);
    if (!node_ || !node_.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    for (auto it = node_.begin(); it != node_.end(); ++it) {
      if (it->first.Scalar() == key) {
        if (marks_) (*marks_)[full(key)] = it->first.Mark();
        return it->second;
      }
    }
    return YAML::Node(YAML::NodeType::Undefined);
  }

  double number(const YAML::Node& n, const std::string& key, const Range& r) const {
    if (!n.IsScalar()) fail(n.Mark(), key, std::string("expected a number, got a ") + kind(n));
    double x;
    try {
      x = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(n.Mark(), key, "expected a number, got '" + n.Scalar() + "'");
    }
    if (!std::isfinite(x)) fail(n.Mark(), key, "must be finite, got '" + n.Scalar() + "'");
    if (!in_range(x, r)) fail(n.Mark(), key, "must be " + range_text(r) + ", got " + n.Scalar());
    return x;
  }

  static const char* kind(const YAML::Node& n) {
    switch (n.Type()) {
      case YAML::NodeType::Sequence: return "list";
      case YAML::NodeType::Map: return "mapping";
      case YAML::NodeType::Null: return "null value";
      default: return "scalar";
    }
  }

  void operator()(const std::string& key, double& x, const Range& r = any) {
    const YAML::Node n = take(key);
    if (n) x = number(n, full(key), r);
  }
  void operator()(const std::string& key, int& x, const Range& r = any) {
    const YAML::Node n = take(key);
    if (!n) return;
    const double d = number(n, full(key), r);
    if (d != std::floor(d) || std::fabs(d) > 2e9) fail(n.Mark(), full(key), "expected an integer, got " + n.Scalar());
    x = static_cast<int>(d);
  }
  void operator()(const std::string& key, std::uint64_t& x, const Range& = any) {
    const YAML::Node n = take(key);
    if (!n) return;
    if (!n.IsScalar()) fail(n.Mark(), full(key), std::string("expected an integer, got a ") + kind(n));
    try {
      const std::string s = n.Scalar();
      if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos) throw std::invalid_argument("");
      x = std::stoull(s);
    } catch (const std::exception&) {
      fail(n.Mark(), full(key), "expected a non-negative integer, got '" + n.Scalar() + "'");
    }
  }
  void operator()(const std::string& key, bool& x, const Range& = any) {
    const YAML::Node n = take(key);
    if (!n) return;
    try {
      if (!n.IsScalar()) throw YAML::Exception(n.Mark(), "");
      x = n.as<bool>();
    } catch (const YAML::Exception&) {
      fail(n.Mark(), full(key), "expected true or false, got '" + (n.IsScalar() ? n.Scalar() : std::string(kind(n))) + "'");
    }
  }
  void operator()(const std::string& key, std::string& x, const std::vector<std::string>& allowed = {}) {
    const YAML::Node n = take(key);
    if (!n) return;
    if (!n.IsScalar()) fail(n.Mark(), full(key), std::string("expected a string, got a ") + kind(n));
    if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), n.Scalar()) == allowed.end()) {
      std::string opts;
      for (const auto& a : allowed) opts += (opts.empty() ? "" : ", ") + a;
      fail(n.Mark(), full(key), "must be one of " + opts + ", got '" + n.Scalar() + "'");
    }
    x = n.Scalar();
  }
  template <class E>
  void operator()(const std::string& key, E& x, const EnumNames<E>& names) {
    const YAML::Node n = take(key);
    if (!n) return;
    if (!n.IsScalar()) fail(n.Mark(), full(key), std::string("expected a string, got a ") + kind(n));
    std::string opts;
    for (const auto& [name, val] : names.names) {
      if (n.Scalar() == name) {
        x = val;
        return;
      }
      opts += (opts.empty() ? "" : ", ") + std::string(name);
    }
    fail(n.Mark(), full(key), "must be one of " + opts + ", got '" + n.Scalar() + "'");
  }
  template <std::size_t N>
  void operator()(const std::string& key, std::array<double, N>& x, const Range& r = any) {
    const YAML::Node n = take(key);
    if (!n) return;
    if (!n.IsSequence() || n.size() != N)
      fail(n.Mark(), full(key), "expected a list of " + std::to_string(N) + " numbers");
    for (std::size_t i = 0; i < N; ++i) x[i] = number(n[i], full(key) + "[" + std::to_string(i) + "]", r);
  }
  void operator()(const std::string& key, std::vector<int>& x, const Range& r = any) {
    const YAML::Node n = take(key);
    if (!n) return;
    if (!n.IsSequence() || n.size() == 0) fail(n.Mark(), full(key), "expected a non-empty list of integers");
    x.clear();
    for (std::size_t i = 0; i < n.size(); ++i) {
      const double d = number(n[i], full(key) + "[" + std::to_string(i) + "]", r);
      if (d != std::floor(d)) fail(n[i].Mark(), full(key), "expected integers");
      x.push_back(static_cast<int>(d));
    }
  }
  // A nested struct.
  template <class S>
  void section(const std::string& key, S& s);
  // A list of structs.
  template <class S>
  void list(const std::string& key, std::vector<S>& v);

  // After visiting: every key of the map must have been consumed.
  void check_unknown() const {
    if (!node_) return;
    if (!node_.IsMap()) fail(node_.Mark(), prefix_.empty() ? "(top level)" : prefix_, std::string("expected a mapping, got a ") + kind(node_));
    for (auto it = node_.begin(); it != node_.end(); ++it) {
      const std::string k = it->first.Scalar();
      if (std::find(known_.begin(), known_.end(), k) != known_.end()) continue;
      std::string best;
      std::size_t best_d = 3;
      for (const auto& c : known_) {
        const std::size_t d = edit_distance(k, c);
        if (d < best_d) best_d = d, best = c;
      }
      std::string msg = "unknown key";
      if (!best.empty()) msg += " (did you mean '" + best + "'?)";
      else {
        msg += "; known keys:";
        for (const auto& c : known_) msg += " " + c;
      }
      fail(it->first.Mark(), full(k), msg);
    }
  }

  const std::string& source() const { return source_; }
  std::map<std::string, YAML::Mark>* marks() const { return marks_; }
  const std::string& prefix() const { return prefix_; }

 private:
  YAML::Node node_;
  std::string prefix_;
  const std::string& source_;
  std::map<std::string, YAML::Mark>* marks_;
  std::vector<std::string> known_;
};

// ---------------------------------------------------------------------------------------------
// Dumper visitor: writes every field.
class Dumper {
 public:
  explicit Dumper(YAML::Emitter& e) : e_(e) {}
  void operator()(const std::string& key, double& x, const Range& = any) { e_ << YAML::Key << key << YAML::Value << shortest(x); }
  void operator()(const std::string& key, int& x, const Range& = any) { e_ << YAML::Key << key << YAML::Value << x; }
  void operator()(const std::string& key, std::uint64_t& x, const Range& = any) { e_ << YAML::Key << key << YAML::Value << x; }
  void operator()(const std::string& key, bool& x, const Range& = any) { e_ << YAML::Key << key << YAML::Value << x; }
  void operator()(const std::string& key, std::string& x, const std::vector<std::string>& = {}) {
    e_ << YAML::Key << key << YAML::Value << x;
  }
  template <class E>
  void operator()(const std::string& key, E& x, const EnumNames<E>& names) {
    for (const auto& [name, val] : names.names)
      if (val == x) e_ << YAML::Key << key << YAML::Value << name;
  }
  template <std::size_t N>
  void operator()(const std::string& key, std::array<double, N>& x, const Range& = any) {
    e_ << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (double v : x) e_ << shortest(v);
    e_ << YAML::EndSeq;
  }
  void operator()(const std::string& key, std::vector<int>& x, const Range& = any) {
    e_ << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (int v : x) e_ << v;
    e_ << YAML::EndSeq;
  }
  template <class S>
  void section(const std::string& key, S& s);
  template <class S>
  void list(const std::string& key, std::vector<S>& v);

 private:
  YAML::Emitter& e_;
};

// ---------------------------------------------------------------------------------------------
// Field lists: the single source of key names and ranges.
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
void scenario_fields(V& v, Scenario& s) {
  v("name", s.name);
  v("tank_half_width", s.tank_half_width, positive);
  v("wall_thickness", s.wall_thickness, positive);
  v("wall_z_min", s.wall_z_min);
  v("wall_z_max", s.wall_z_max);
  v("floor_z", s.floor_z);
  v("ceiling_z", s.ceiling_z);
  v.list("risers", s.risers);
  v("start", s.start);
  v("start_yaw", s.start_yaw, Range{-M_PI, M_PI});
  v("target", s.target);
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
void fields(V& v, WavesParams& p) {
  v("amplitude", p.amplitude, nonneg);
  v("period", p.period, positive);
  v("direction", p.direction, Range{-M_PI, M_PI});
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
  v("beams", p.beams, Range{1, 64});
  v("fov_min_deg", p.fov_min_deg, Range{-180, 180});
  v("fov_max_deg", p.fov_max_deg, Range{-180, 180});
  v("mount_height", p.mount_height);
  v("range_min", p.range_min, nonneg);
  v("range_max", p.range_max, positive);
  v("no_return", p.no_return);
  v("noise_std_air", p.noise_std_air, nonneg);
  v("noise_std_water", p.noise_std_water, nonneg);
  v("range_max_water", p.range_max_water, positive);
}
template <class V>
void fields(V& v, LeeParams& p) {
  v("position_gain", p.position_gain, nonneg);
  v("velocity_gain", p.velocity_gain, nonneg);
  v("attitude_gain", p.attitude_gain, nonneg);
  v("angular_rate_gain", p.angular_rate_gain, nonneg);
  v("mass", p.mass, positive);
  v("gravity", p.gravity, positive);
  v("reference_speed", p.reference_speed, nonneg);
}
template <class V>
void fields(V& v, TaskParams& p) {
  v("step_duration", p.step_duration, positive);
  v("max_steps", p.max_steps, Range{1, 1e7});
  v("v_max", p.v_max, nonneg);
  v("vz_max", p.vz_max, nonneg);
  v("yaw_max", p.yaw_max, nonneg);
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
}
template <class V>
void fields(V& v, AgentParams& p) {
  v("actor_hidden", p.actor_hidden, Range{1, 65536});
  v("critic_hidden", p.critic_hidden, Range{1, 65536});
  v("actor_lr", p.actor_lr, positive);
  v("critic_lr", p.critic_lr, positive);
  v("alpha_lr", p.alpha_lr, nonneg);
  v("gamma", p.gamma, unit);
  v("tau", p.tau, Range{-1.0, 1.0});
  v("batch_size", p.batch_size, Range{1, 1e6});
  v("buffer_size", p.buffer_size, Range{1, 1e8});
  v("warmup", p.warmup, nonneg);
  v("updates_per_step", p.updates_per_step, nonneg);
  v("arrival_repeats", p.arrival_repeats, Range{1, 100});
  v("mirror_augmentation", p.mirror_augmentation);
  v("grad_clip", p.grad_clip, nonneg);
  v("critic_loss", p.critic_loss, std::vector<std::string>{"auto", "huber", "mse"});
  v("noise", p.noise, std::vector<std::string>{"ou", "gaussian"});
  v("noise_theta", p.noise_theta, nonneg);
  v("noise_sigma", p.noise_sigma, nonneg);
  v("noise_sigma_min", p.noise_sigma_min, nonneg);
  v("noise_decay", p.noise_decay, unit);
  v("init_alpha", p.init_alpha, positive);
  v("target_entropy", p.target_entropy);
  v("policy_delay", p.policy_delay, Range{1, 1000});
  v("target_noise", p.target_noise, nonneg);
  v("target_noise_clip", p.target_noise_clip, nonneg);
}
template <class V>
void fields(V& v, TrainParams& p) {
  v("episodes", p.episodes, Range{1, 1e8});
  v("eval_every", p.eval_every, Range{0, 1e8});
  v("checkpoint_every", p.checkpoint_every, Range{1, 1e8});
  v("keep_checkpoints_every", p.keep_checkpoints_every, Range{0, 1e8});
  v("log_steps", p.log_steps);
}
template <class V>
void fields(V& v, EvalParams& p) {
  v("trials", p.trials, Range{1, 1e7});
  v("explore", p.explore);
  v("noise_sigma", p.noise_sigma, Range{0, 10});
  v("continue_training", p.continue_training);
  v("restart_alpha", p.restart_alpha, Range{0, 1e3});
}
// Top level, except `scenario`, which is handled separately (name or mapping with overrides).
template <class V>
void top_fields(V& v, ExperimentConfig& c) {
  v("method", c.method, kMethods);
  v("seed", c.seed);
  v.section("sim", c.sim);
  v.section("vehicle", c.vehicle);
  v.section("medium", c.medium);
  v.section("wind", c.wind);
  v.section("current", c.current);
  v.section("sensor", c.sensor);
  v.section("lee", c.lee);
  v.section("task", c.task);
  v.section("agent", c.agent);
  v.section("train", c.train);
  v.section("eval", c.eval);
}

template <class S>
void visit_struct(Parser& p, S& s) {
  if constexpr (std::is_same_v<S, Scenario>) scenario_fields(p, s);
  else fields(p, s);
}
template <class S>
void visit_struct(Dumper& d, S& s) {
  if constexpr (std::is_same_v<S, Scenario>) scenario_fields(d, s);
  else fields(d, s);
}

template <class S>
void Parser::section(const std::string& key, S& s) {
  const YAML::Node n = take(key);
  if (!n) return;
  if (!n.IsMap()) fail(n.Mark(), full(key), std::string("expected a mapping, got a ") + kind(n));
  Parser sub(n, full(key), source_, marks_);
  visit_struct(sub, s);
  sub.check_unknown();
}
template <class S>
void Parser::list(const std::string& key, std::vector<S>& v) {
  const YAML::Node n = take(key);
  if (!n) return;
  if (!n.IsSequence()) fail(n.Mark(), full(key), std::string("expected a list, got a ") + kind(n));
  v.clear();
  for (std::size_t i = 0; i < n.size(); ++i) {
    S s{};
    if constexpr (std::is_same_v<S, Riser>) s = Riser{};
    Parser sub(n[i], full(key) + "[" + std::to_string(i) + "]", source_, marks_);
    if (!n[i].IsMap()) sub.fail(n[i].Mark(), full(key) + "[" + std::to_string(i) + "]", "expected a mapping");
    visit_struct(sub, s);
    sub.check_unknown();
    v.push_back(s);
  }
}
template <class S>
void Dumper::section(const std::string& key, S& s) {
  e_ << YAML::Key << key << YAML::Value << YAML::BeginMap;
  visit_struct(*this, s);
  e_ << YAML::EndMap;
}
template <class S>
void Dumper::list(const std::string& key, std::vector<S>& v) {
  e_ << YAML::Key << key << YAML::Value << YAML::BeginSeq;
  for (auto& s : v) {
    e_ << YAML::Flow << YAML::BeginMap;
    visit_struct(*this, s);
    e_ << YAML::EndMap;
  }
  e_ << YAML::EndSeq;
}

YAML::Node load_yaml(const std::string& text, const std::string& source) {
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    std::ostringstream o;
    o << source << ":" << (e.mark.line + 1) << ":" << (e.mark.column + 1) << ": YAML syntax error: " << e.msg;
    throw ConfigError(o.str());
  }
}

std::string read_file(const std::string& path, const std::string& what) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw ConfigError(path + ": " + what + " not found");
  if (std::filesystem::is_directory(path, ec)) throw ConfigError(path + ": is a directory, expected a YAML " + what);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path + ": cannot open " + what);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool blank(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    const auto p = line.find_first_not_of(" \t\r");
    if (p != std::string::npos && line[p] != '#') return false;
  }
  return true;
}

// Resolves `scenario:` — a name (env1, env2), a scenario file, or a mapping {base: ..., overrides}.
Scenario resolve_scenario(const YAML::Node& n, const std::string& source, const std::string& base_dir,
                          std::map<std::string, YAML::Mark>* marks, int depth);

Scenario named_scenario(const YAML::Node& name_node, const std::string& source, const std::string& base_dir,
                        int depth) {
  const std::string name = name_node.Scalar();
  if (name == "env1") return scenario_env1();
  if (name == "env2") return scenario_env2();
  if (depth > 8) throw ConfigError(source + ": scenario files include each other too deeply");
  std::filesystem::path p(name);
  if (p.is_relative()) p = std::filesystem::path(base_dir) / p;
  std::error_code ec;
  if (!std::filesystem::exists(p, ec)) {
    std::ostringstream o;
    o << source << ":" << (name_node.Mark().line + 1) << ":" << (name_node.Mark().column + 1)
      << ": scenario: '" << name << "' is not env1, env2 or an existing scenario file (looked for " << p.string() << ")";
    throw ConfigError(o.str());
  }
  const std::string text = read_file(p.string(), "scenario file");
  if (blank(text)) throw ConfigError(p.string() + ": scenario file is empty");
  const YAML::Node root = load_yaml(text, p.string());
  Scenario s = resolve_scenario(root, p.string(), p.parent_path().string(), nullptr, depth + 1);
  if (!root.IsMap() || !root["name"]) s.name = p.stem().string();
  return s;
}

Scenario resolve_scenario(const YAML::Node& n, const std::string& source, const std::string& base_dir,
                          std::map<std::string, YAML::Mark>* marks, int depth) {
  Parser top(YAML::Node(), "", source, marks);
  if (!n) return scenario_env1();
  if (n.IsScalar()) return named_scenario(n, source, base_dir, depth);
  if (!n.IsMap()) top.fail(n.Mark(), "scenario", "expected env1, env2, a scenario file, or a mapping");
  Parser p(n, "scenario", source, marks);
  Scenario s = scenario_env1();
  std::string base;
  const YAML::Node b = p.take("base");
  if (b) {
    if (!b.IsScalar()) p.fail(b.Mark(), "scenario.base", "expected env1, env2 or a scenario file");
    s = named_scenario(b, source, base_dir, depth);
  }
  scenario_fields(p, s);
  p.check_unknown();
  return s;
}

std::string mark_prefix(const std::string& source, const std::map<std::string, YAML::Mark>& marks,
                        const std::string& key) {
  auto it = marks.find(key);
  if (it == marks.end()) return source + ": " + key;
  return source + ":" + std::to_string(it->second.line + 1) + ":" + std::to_string(it->second.column + 1) + ": " + key;
}

void validate_impl(const ExperimentConfig& c, const std::string& source,
                   const std::map<std::string, YAML::Mark>& marks) {
  auto fail = [&](const std::string& key, const std::string& msg) {
    throw ConfigError(mark_prefix(source, marks, key) + ": " + msg);
  };
  const Scenario& s = c.scenario;
  // Rates (SPEC §3-§4): physics divides control, control divides the env step.
  const double ratio_pc = c.sim.control_dt / c.sim.physics_dt;
  if (std::fabs(ratio_pc - std::round(ratio_pc)) > 1e-9 || std::round(ratio_pc) < 1)
    fail("sim.physics_dt", "must divide sim.control_dt (" + fmt_num(c.sim.control_dt) + ")");
  const double ratio_ce = c.task.step_duration / c.sim.control_dt;
  if (std::fabs(ratio_ce - std::round(ratio_ce)) > 1e-9 || std::round(ratio_ce) < 1)
    fail("task.step_duration", "must be a whole number of sim.control_dt (" + fmt_num(c.sim.control_dt) + ")");
  const double ratio_lc = c.task.action_latency / c.sim.control_dt;
  if (std::fabs(ratio_lc - std::round(ratio_lc)) > 1e-9)
    fail("task.action_latency", "must be a whole number of sim.control_dt (" + fmt_num(c.sim.control_dt) + ")");
  if (c.task.action_latency >= c.task.step_duration)
    fail("task.action_latency", "must be below task.step_duration (" + fmt_num(c.task.step_duration) + ")");
  if (c.vehicle.rotors.size() != 4) fail("vehicle.rotors", "the Lee allocation needs exactly 4 rotors");
  if (c.sensor.fov_max_deg <= c.sensor.fov_min_deg) fail("sensor.fov_max_deg", "must exceed sensor.fov_min_deg");
  if (c.sensor.range_max <= c.sensor.range_min) fail("sensor.range_max", "must exceed sensor.range_min");
  if (s.floor_z >= s.ceiling_z) fail("scenario.floor_z", "must be below scenario.ceiling_z");
  if (s.wall_z_min >= s.wall_z_max) fail("scenario.wall_z_min", "must be below scenario.wall_z_max");
  for (const char* k : {"goal_x", "goal_y", "goal_z_air", "goal_z_water"}) {
    const auto& r = std::string(k) == "goal_x" ? c.task.goal_x
                    : std::string(k) == "goal_y" ? c.task.goal_y
                    : std::string(k) == "goal_z_air" ? c.task.goal_z_air : c.task.goal_z_water;
    if (r[0] > r[1]) fail(std::string("task.") + k, "lower bound exceeds upper bound");
  }
  if (c.agent.batch_size > c.agent.buffer_size) fail("agent.batch_size", "must not exceed agent.buffer_size");
  if (c.eval.explore && c.method == Method::lee)
    fail("eval.explore", "method lee has no exploration; set it for ddpg, sac or td3 only");
  if (c.eval.continue_training && c.method == Method::lee)
    fail("eval.continue_training", "method lee has no networks to train; set it for ddpg, sac or td3 only");
  if (c.eval.continue_training && c.eval.explore)
    fail("eval.continue_training",
         "already explores in 9 of every 10 trials (as the authors' scripts); leave eval.explore false");
  // Poses: inside the tank interior, between floor and ceiling, outside every riser.
  auto check_point = [&](const std::string& key, const Vec3d& p) {
    const double w = s.tank_half_width;
    if (std::fabs(p[0]) >= w || std::fabs(p[1]) >= w)
      fail(key, "(" + fmt_num(p[0]) + ", " + fmt_num(p[1]) + ", " + fmt_num(p[2]) + ") is outside the tank (|x|, |y| < " + fmt_num(w) + ")");
    if (p[2] <= s.floor_z || p[2] >= s.ceiling_z)
      fail(key, "z = " + fmt_num(p[2]) + " is outside the tank (floor " + fmt_num(s.floor_z) + ", ceiling " + fmt_num(s.ceiling_z) + ")");
    for (std::size_t i = 0; i < s.risers.size(); ++i) {
      const Riser& r = s.risers[i];
      const double d = std::hypot(p[0] - r.x, p[1] - r.y);
      if (d <= r.radius && p[2] >= r.z_min && p[2] <= r.z_max)
        fail(key, "(" + fmt_num(p[0]) + ", " + fmt_num(p[1]) + ", " + fmt_num(p[2]) + ") is inside riser " + std::to_string(i) +
                      " at (" + fmt_num(r.x) + ", " + fmt_num(r.y) + "), radius " + fmt_num(r.radius));
    }
  };
  check_point("scenario.start", s.start);
  check_point("scenario.target", s.target);
}

}  // namespace

const char* method_name(Method m) {
  for (const auto& [name, val] : kMethods.names)
    if (val == m) return name;
  return "?";
}
const char* medium_profile_name(MediumProfile p) {
  for (const auto& [name, val] : kProfiles.names)
    if (val == p) return name;
  return "?";
}

ExperimentConfig parse_config(const std::string& text, const std::string& source, const std::string& base_dir) {
  if (blank(text)) throw ConfigError(source + ": config file is empty (the smallest config is `scenario: env1` and `method: lee`)");
  const YAML::Node root = load_yaml(text, source);
  if (!root.IsMap()) throw ConfigError(source + ":" + std::to_string(root.Mark().line + 1) + ": expected a mapping of keys at the top level");
  std::map<std::string, YAML::Mark> marks;
  ExperimentConfig c;
  Parser p(root, "", source, &marks);
  c.scenario = resolve_scenario(p.take("scenario"), source, base_dir, &marks, 0);
  top_fields(p, c);
  p.check_unknown();
  validate_impl(c, source, marks);
  return c;
}

ExperimentConfig load_config(const std::string& path) {
  const std::string text = read_file(path, "config file");
  const std::string dir = std::filesystem::path(path).parent_path().string();
  return parse_config(text, path, dir.empty() ? "." : dir);
}

void validate_config(const ExperimentConfig& cfg, const std::string& source) { validate_impl(cfg, source, {}); }

std::string dump_config(const ExperimentConfig& cfg_in) {
  ExperimentConfig c = cfg_in;
  YAML::Emitter e;
  e << YAML::BeginMap;
  Dumper d(e);
  d.section("scenario", c.scenario);
  top_fields(d, c);
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

}  // namespace huauv
