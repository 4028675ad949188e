// Config composition, parsing, dumping and validation. A config is resolved in three stages:
//   1. compose: the file, its `base:` files (depth first, in order) and the command-line
//      overrides are merged into one YAML tree; every key remembers the file (or option) that
//      set it last (Origin), for messages and `config show --sources`;
//   2. parse: one field list per struct (`fields(v, s)`) drives the parser, the dumper and the
//      unknown-key check, so a key exists in exactly one place;
//   3. resolve: the keys a config leaves to the method (agent.tau, agent.critic_loss) and the
//      scenario's named test are filled in, and the cross-field rules are checked.
#include "config/config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

namespace huauv {

const char* const kDefaultConfigYaml =
    "# huauv embedded default: Lee baseline, env 1, air -> water (docs/model.md §5 Table II), on the default\n"
    "# 0.25 m/s trajectory reference (lee.reference_speed 0, the docs/model.md §4 step, overshoots the floor)\n"
    "scenario: env1\n"
    "method: lee\n";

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
const EnumNames<CriticLoss> kCriticLosses{{{"huber", CriticLoss::huber}, {"mse", CriticLoss::mse}}};
const EnumNames<AgentNoise> kNoises{{{"ou", AgentNoise::ou}, {"gaussian", AgentNoise::gaussian}}};
const EnumNames<Precision> kPrecisions{{{"fp32", Precision::fp32}, {"bf16", Precision::bf16}}};
const EnumNames<StartSampling> kStartSamplings{{{"fixed", StartSampling::fixed}, {"tank", StartSampling::tank}}};
const EnumNames<HerStrategy> kHerStrategies{{{"none", HerStrategy::none},
                                             {"future", HerStrategy::future},
                                             {"final", HerStrategy::final_goal},
                                             {"episode", HerStrategy::episode}}};
const EnumNames<Method> kMethods{{{"lee", Method::lee},
                                  {"ddpg", Method::ddpg},
                                  {"sac", Method::sac},
                                  {"td3", Method::td3}}};

// For messages: whole numbers as integers (1e8 as 100000000), others as the shortest text that
// reads back to x (4.9, not 4.9000000000000004).
std::string fmt_num(double x) {
  char buf[64];
  if (std::isfinite(x) && x == std::trunc(x) && std::fabs(x) < 1e15) {
    std::snprintf(buf, sizeof buf, "%.0f", x);
    return buf;
  }
  const auto res = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, res.ptr);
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
// Where each key of the composed tree came from.
struct Origin {
  std::string chain;  // "a.yaml includes b.yaml", "--set agent.tau=abc", "default (scenario env1)"
  std::string file;   // the last link of the chain: the file or option that set the key
  YAML::Mark mark;    // of the key in that file (null for options and defaults)
  int seq = 0;        // layers applied later have larger numbers
  bool lines = true;  // false for options and defaults: no file positions to name
};
using Origins = std::map<std::string, Origin>;

// "a.b[2].c" -> "a.b" ... : the key path of the nearest map entry, for Origin lookup.
const Origin* find_origin(const Origins& o, std::string key) {
  const auto br = key.find('[');
  if (br != std::string::npos) key.resize(br);
  while (!key.empty()) {
    const auto it = o.find(key);
    if (it != o.end()) return &it->second;
    const auto dot = key.rfind('.');
    if (dot == std::string::npos) break;
    key.resize(dot);
  }
  return nullptr;
}

// "file:line:col: key" for a message, from the key's origin (or `fallback` when it has none).
std::string locate(const Origins* o, const std::string& fallback, const std::string& key, const YAML::Mark& node_mark) {
  const Origin* org = o ? find_origin(*o, key) : nullptr;
  std::ostringstream s;
  if (!org) {
    s << fallback;
    if (node_mark.line >= 0) s << ":" << (node_mark.line + 1) << ":" << (node_mark.column + 1);
  } else {
    s << org->chain;
    const YAML::Mark& m = node_mark.line >= 0 ? node_mark : org->mark;
    if (org->lines && m.line >= 0) s << ":" << (m.line + 1) << ":" << (m.column + 1);
  }
  s << ": " << key;
  return s.str();
}

struct ParseContext {
  std::string source;              // the top-level file, for keys without an origin
  const Origins* origins = nullptr;
  bool legacy = false;             // a stored config of an older binary: accept its sentinels
};

// ---------------------------------------------------------------------------------------------
// Parser visitor: reads fields from a YAML map, records which keys it consumed.
class Parser {
 public:
  Parser(YAML::Node node, std::string prefix, const ParseContext& ctx)
      : node_(std::move(node)), prefix_(std::move(prefix)), ctx_(ctx) {}

  [[noreturn]] void fail(const YAML::Mark& m, const std::string& key, const std::string& msg) const {
    throw ConfigError(locate(ctx_.origins, ctx_.source, key, m) + ": " + msg);
  }

  std::string full(const std::string& key) const { return prefix_.empty() ? key : prefix_ + "." + key; }

  // Returns the value node for key, or an invalid node if absent. Marks the key consumed.
  YAML::Node take(const std::string& key) {
    known_.push_back(key);
    if (!node_ || !node_.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    for (auto it = node_.begin(); it != node_.end(); ++it) {
      if (it->first.Scalar() == key) return it->second;
    }
    return YAML::Node(YAML::NodeType::Undefined);
  }

  double number(const YAML::Node& n, const std::string& key, const Range& r, const std::string& hint = "") const {
    if (!n.IsScalar()) fail(n.Mark(), key, std::string("expected a number, got a ") + kind(n));
    double x;
    try {
      x = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(n.Mark(), key, "expected a number, got '" + n.Scalar() + "'");
    }
    if (!std::isfinite(x)) fail(n.Mark(), key, "must be finite, got '" + n.Scalar() + "'");
    if (!in_range(x, r)) fail(n.Mark(), key, "must be " + range_text(r) + ", got " + n.Scalar() + hint);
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
  // A key whose default depends on the method (agent.tau): left unset when absent. Older
  // binaries wrote -1 for "the method's default"; a stored config of theirs still reads.
  void operator()(const std::string& key, std::optional<double>& x, const Range& r) {
    const YAML::Node n = take(key);
    if (!n) return;
    if (ctx_.legacy && n.IsScalar()) {
      try {
        if (n.as<double>() < 0) return;
      } catch (const YAML::Exception&) {
      }
    }
    x = number(n, full(key), r, " (leave " + full(key) + " out for the method's default)");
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
      if (s.empty() || s.size() > 20 || s.find_first_not_of("0123456789") != std::string::npos)
        throw std::invalid_argument("");
      x = std::stoull(s);
    } catch (const std::exception&) {
      fail(n.Mark(), full(key), "expected a non-negative integer below 2^64, got '" + n.Scalar() + "'");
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
  void operator()(const std::string& key, std::string& x) {
    const YAML::Node n = take(key);
    if (!n) return;
    if (n.IsNull()) {
      x.clear();
      return;
    }
    if (!n.IsScalar()) fail(n.Mark(), full(key), std::string("expected a string, got a ") + kind(n));
    x = n.Scalar();
  }
  template <class E>
  E enum_value(const YAML::Node& n, const std::string& key, const EnumNames<E>& names, const std::string& hint = "") const {
    if (!n.IsScalar()) fail(n.Mark(), key, std::string("expected a string, got a ") + kind(n));
    std::string opts;
    for (const auto& [name, val] : names.names) {
      if (n.Scalar() == name) return val;
      opts += (opts.empty() ? "" : ", ") + std::string(name);
    }
    fail(n.Mark(), key, "must be one of " + opts + ", got '" + n.Scalar() + "'" + hint);
  }
  template <class E>
  void operator()(const std::string& key, E& x, const EnumNames<E>& names) {
    const YAML::Node n = take(key);
    if (n) x = enum_value(n, full(key), names);
  }
  // A mode whose default depends on the method (agent.critic_loss); older binaries wrote `auto`.
  template <class E>
  void operator()(const std::string& key, std::optional<E>& x, const EnumNames<E>& names) {
    const YAML::Node n = take(key);
    if (!n) return;
    if (ctx_.legacy && n.IsScalar() && n.Scalar() == "auto") return;
    x = enum_value(n, full(key), names, " (leave " + full(key) + " out for the method's default)");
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
  // Named tests: a mapping of name -> {start, target}.
  void operator()(const std::string& key, std::vector<ScenarioTest>& v) {
    const YAML::Node n = take(key);
    if (!n) return;
    if (!n.IsMap()) fail(n.Mark(), full(key), std::string("expected a mapping of test names, got a ") + kind(n));
    v.clear();
    for (auto it = n.begin(); it != n.end(); ++it) {
      ScenarioTest t;
      t.name = it->first.Scalar();
      const std::string k = full(key) + "." + t.name;
      if (!it->second.IsMap()) fail(it->second.Mark(), k, "expected a mapping with start and target");
      Parser sub(it->second, k, ctx_);
      const YAML::Node s = sub.take("start"), g = sub.take("target");
      if (!s || !g) fail(it->first.Mark(), k, "needs both start and target");
      sub("start", t.start);
      sub("target", t.target);
      sub.check_unknown();
      v.push_back(t);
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

  const ParseContext& ctx() const { return ctx_; }

 private:
  YAML::Node node_;
  std::string prefix_;
  const ParseContext& ctx_;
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
  void operator()(const std::string& key, std::string& x) {
    e_ << YAML::Key << key << YAML::Value;
    if (x.empty()) e_ << YAML::SingleQuoted << "";
    else e_ << x;
  }
  // Optional keys are resolved before dumping (dump_config); an unset one is left out.
  void operator()(const std::string& key, std::optional<double>& x, const Range& = any) {
    if (x) (*this)(key, *x);
  }
  template <class E>
  void operator()(const std::string& key, E& x, const EnumNames<E>& names) {
    for (const auto& [name, val] : names.names)
      if (val == x) e_ << YAML::Key << key << YAML::Value << name;
  }
  template <class E>
  void operator()(const std::string& key, std::optional<E>& x, const EnumNames<E>& names) {
    if (x) (*this)(key, *x, names);
  }
  void operator()(const std::string& key, std::vector<ScenarioTest>& v) {
    e_ << YAML::Key << key << YAML::Value << YAML::BeginMap;
    for (auto& t : v) {
      e_ << YAML::Key << t.name << YAML::Value << YAML::Flow << YAML::BeginMap;
      (*this)("start", t.start);
      (*this)("target", t.target);
      e_ << YAML::EndMap;
    }
    e_ << YAML::EndMap;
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
  v("tests", s.tests);
  v("test", s.test);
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
  v("start_sampling", p.start_sampling, kStartSamplings);
  v("tank_clearance", p.tank_clearance, nonneg);
}
template <class V>
void fields(V& v, HerParams& p) {
  v("strategy", p.strategy, kHerStrategies);
  v("k", p.k, Range{1, 64});
}
template <class V>
void fields(V& v, AgentParams& p) {
  v("actor_hidden", p.actor_hidden, Range{1, 65536});
  v("critic_hidden", p.critic_hidden, Range{1, 65536});
  v("actor_lr", p.actor_lr, positive);
  v("critic_lr", p.critic_lr, positive);
  v("alpha_lr", p.alpha_lr, nonneg);
  v("gamma", p.gamma, unit);
  v("tau", p.tau, unit);
  v("batch_size", p.batch_size, Range{1, 1e6});
  v("buffer_size", p.buffer_size, Range{1, 1e8});
  v("warmup", p.warmup, nonneg);
  v("updates_per_step", p.updates_per_step, nonneg);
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
template <class V>
void fields(V& v, ComputeParams& p) {
  v("threads", p.threads, Range{1, 256});
  v("fill_cores", p.fill_cores, Range{0, 256});
  // The name for agent.precision: refused with where it is, since a compute key is no
  // part of the experiment's identity and precision changes the results.
  if constexpr (std::is_same_v<V, Parser>)
    if (const YAML::Node n = v.take("precision"))
      v.fail(n.Mark(), v.full("precision"),
             "precision changes the results, so it is an experiment key, not a compute one: set agent.precision "
             "(fp32 or bf16)");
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
  // Read, never written: results do not depend on it (params.hpp, ComputeParams).
  if constexpr (std::is_same_v<V, Parser>) v.section("compute", c.compute);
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
  Parser sub(n, full(key), ctx_);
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
    Parser sub(n[i], full(key) + "[" + std::to_string(i) + "]", ctx_);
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

// YAML 1.2 requires the keys of a mapping to be unique; yaml-cpp keeps both entries and the
// merge would silently take the last, so a repeated key (a typo, mostly) is refused.
void refuse_duplicate_keys(const YAML::Node& n, const std::string& source, const std::string& prefix) {
  const auto place = [&](const YAML::Mark& m) {
    return source + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
  };
  if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i) refuse_duplicate_keys(n[i], source, prefix + "[" + std::to_string(i) + "]");
  } else if (n.IsMap()) {
    std::map<std::string, YAML::Mark> seen;
    for (auto it = n.begin(); it != n.end(); ++it) {
      if (!it->first.IsScalar()) continue;  // reported as a bad key where the key is read
      const std::string k = it->first.Scalar();
      const std::string path = prefix.empty() ? k : prefix + "." + k;
      const auto [first, fresh] = seen.emplace(k, it->first.Mark());
      if (!fresh)
        throw ConfigError(place(it->first.Mark()) + ": " + path + ": duplicate key, already given at " +
                          place(first->second) + " (YAML keys must be unique; remove one)");
      refuse_duplicate_keys(it->second, source, path);
    }
  }
}

YAML::Node load_yaml(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    std::ostringstream o;
    o << source << ":" << (e.mark.line + 1) << ":" << (e.mark.column + 1) << ": YAML syntax error: " << e.msg;
    throw ConfigError(o.str());
  }
  refuse_duplicate_keys(root, source, "");
  return root;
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

// ---------------------------------------------------------------------------------------------
// Composition: files, their bases and the overrides merged into one tree.

// Old flat configs/ names -> their replacements (docs/configs.md), for the not-found message.
const std::pair<const char*, const char*> kMovedConfigs[] = {
    {"env1.yaml", "configs/scenarios/env1.yaml"},
    {"env2.yaml", "configs/scenarios/env2.yaml"},
    {"ddpg_small_env1.yaml", "configs/experiments/table2/ddpg_env1.yaml"},
    {"ddpg_small_env2.yaml", "configs/experiments/table2/ddpg_env2.yaml"},
    {"sac_r025_huber_env1.yaml", "configs/experiments/table2/sac_env1.yaml"},
    {"sac_r025_huber_env2.yaml", "configs/experiments/table2/sac_env2.yaml"},
    {"lee_env1_air_water.yaml", "configs/experiments/table2/lee_env1_air_water.yaml"},
    {"lee_env1_water_air.yaml", "configs/experiments/table2/lee_env1_water_air.yaml"},
    {"lee_env2_air_water.yaml", "configs/experiments/table2/lee_env2_air_water.yaml"},
    {"lee_env2_water_air.yaml", "configs/experiments/table2/lee_env2_water_air.yaml"},
    {"ddpg_code_env1.yaml", "configs/experiments/table2/code/ddpg_env1.yaml"},
    {"ddpg_code_env2.yaml", "configs/experiments/table2/code/ddpg_env2.yaml"},
    {"sac_code_env1.yaml", "configs/experiments/table2/code/sac_env1.yaml"},
    {"sac_code_env2.yaml", "configs/experiments/table2/code/sac_env2.yaml"},
    {"ddpg_env1.yaml", "configs/experiments/table2/paper/ddpg_env1.yaml"},
    {"ddpg_env2.yaml", "configs/experiments/table2/paper/ddpg_env2.yaml"},
    {"sac_env1.yaml", "configs/experiments/table2/paper/sac_env1.yaml"},
    {"sac_env2.yaml", "configs/experiments/table2/paper/sac_env2.yaml"},
    {"sac_r025_env1.yaml", "configs/experiments/ablations/sac_mse_env1.yaml"},
    {"sac_r025_env2.yaml", "configs/experiments/ablations/sac_mse_env2.yaml"},
    {"sac_r025_alpha005_env2.yaml", "configs/experiments/ablations/sac_mse_alpha005_env2.yaml"},
    {"sac_r025_sparse_env1.yaml", "configs/experiments/ablations/sac_mse_sparse_env1.yaml"},
    {"sac_r025_sparse_env2.yaml", "configs/experiments/ablations/sac_mse_sparse_env2.yaml"},
    {"ddpg_small_r025_env2.yaml", "configs/experiments/ablations/ddpg_r025_env2.yaml"},
    {"ddpg_small_sparse_env2.yaml", "configs/experiments/ablations/ddpg_sparse_env2.yaml"},
};

std::string moved_hint(const std::filesystem::path& p) {
  if (p.parent_path().filename() != "configs") return "";
  const std::string name = p.filename().string();
  for (const auto& [old_name, now] : kMovedConfigs)
    if (name == old_name)
      return "; configs/ was reorganised by purpose: configs/" + name + " is now " + now + " (docs/configs.md)";
  return "; configs/ was reorganised into scenarios/, agents/ and experiments/ (docs/configs.md maps old paths to new)";
}

}  // namespace

namespace detail {
// configs/scenarios/env1.yaml and env2.yaml, compiled in (lib/config/builtin_scenarios.cpp.in).
extern const char* const kScenarioEnv1Yaml;
extern const char* const kScenarioEnv2Yaml;
}  // namespace detail

namespace {

struct Tree {
  YAML::Node root{YAML::NodeType::Map};
  Origins origins;
  int seq = 0;
};

// A file (or option) being merged: its chain for messages and its directory for relative paths.
struct Where {
  std::string chain, file;
  std::filesystem::path dir;
  bool has_lines = true;
};

std::string join_chain(const std::string& chain, const std::string& next) {
  return chain.empty() ? next : chain + " includes " + next;
}

std::string at(const Where& w, const YAML::Mark& m) {
  std::string s = w.chain;
  if (w.has_lines && m.line >= 0) s += ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
  return s;
}

// Drops the origins of `path` and of every key below it (a replaced value).
void erase_below(Origins& o, const std::string& path) {
  for (auto it = o.lower_bound(path); it != o.end() && it->first.compare(0, path.size(), path) == 0;) {
    const char next = it->first.size() > path.size() ? it->first[path.size()] : '\0';
    if (next == '\0' || next == '.') it = o.erase(it);
    else ++it;
  }
}

bool has_map(const YAML::Node& n, const std::string& key) {
  const YAML::Node& c = n;
  return c[key] && c[key].IsMap();
}

void merge_map(Tree& t, YAML::Node dst, const YAML::Node& src, const std::string& prefix, const Where& w, int seq,
               bool skip_base);

// Expands a scenario reference (env1, env2 or a scenario file, itself possibly with a `base:`)
// into dst, a fresh mapping at "scenario".
void expand_scenario(Tree& t, YAML::Node dst, const YAML::Node& ref, const Where& w, int depth) {
  if (!ref.IsScalar()) throw ConfigError(at(w, ref.Mark()) + ": scenario: expected env1, env2, a scenario file, or a mapping");
  if (depth > 8) throw ConfigError(at(w, ref.Mark()) + ": scenario: scenario files include each other too deeply");
  const std::string name = ref.Scalar();
  std::string text, label;
  std::filesystem::path dir = w.dir;
  const bool builtin = name == "env1" || name == "env2";
  if (builtin) {
    text = name == "env1" ? detail::kScenarioEnv1Yaml : detail::kScenarioEnv2Yaml;
    label = "configs/scenarios/" + name + ".yaml (built in)";
  } else {
    std::filesystem::path p(name);
    if (p.is_relative()) p = w.dir / p;
    p = p.lexically_normal();
    std::error_code ec;
    if (!std::filesystem::exists(p, ec))
      throw ConfigError(at(w, ref.Mark()) + ": scenario: '" + name +
                        "' is not env1, env2 or an existing scenario file (looked for " + p.string() + ")" + moved_hint(p));
    text = read_file(p.string(), "scenario file");
    label = p.string();
    dir = p.parent_path();
  }
  if (blank(text)) throw ConfigError(label + ": scenario file is empty");
  const YAML::Node root = load_yaml(text, label);
  const Where sw{join_chain(w.chain, label), label, dir, true};
  if (!root.IsMap()) throw ConfigError(at(sw, root.Mark()) + ": expected a mapping of scenario keys");
  if (root["base"]) expand_scenario(t, dst, root["base"], sw, depth + 1);
  merge_map(t, dst, root, "scenario", sw, ++t.seq, true);
  if (!root["name"]) {  // a scenario file is named after itself
    dst["name"] = std::filesystem::path(label).stem().string();
    t.origins["scenario.name"] = Origin{sw.chain, sw.file, YAML::Mark::null_mark(), t.seq};
  }
}

// Merges src into dst: nested mappings key by key, any other value replaces. `scenario:` is
// special at the top level: a reference (a name, a file, or a mapping with `base:`) replaces
// the whole scenario, a mapping without `base:` changes the inherited one key by key.
void merge_map(Tree& t, YAML::Node dst, const YAML::Node& src, const std::string& prefix, const Where& w, int seq,
               bool skip_base) {
  for (auto it = src.begin(); it != src.end(); ++it) {
    const std::string k = it->first.Scalar();
    if (skip_base && k == "base") continue;
    const YAML::Node v = it->second;  // a handle: `it->` yields a temporary
    const std::string path = prefix.empty() ? k : prefix + "." + k;
    const Origin org{w.chain, w.file, w.has_lines ? it->first.Mark() : YAML::Mark::null_mark(), seq, w.has_lines};
    if (path == "scenario" && (v.IsScalar() || (v.IsMap() && v["base"]))) {
      erase_below(t.origins, path);
      dst[k] = YAML::Node(YAML::NodeType::Map);
      t.origins[path] = org;
      expand_scenario(t, dst[k], v.IsScalar() ? v : v["base"], w, 0);
      if (v.IsMap()) merge_map(t, dst[k], v, path, w, ++t.seq, true);
      continue;
    }
    if (v.IsMap()) {
      if (!has_map(dst, k)) {
        erase_below(t.origins, path);
        dst[k] = YAML::Node(YAML::NodeType::Map);
      }
      t.origins[path] = org;
      merge_map(t, dst[k], v, path, w, seq, false);
    } else {
      erase_below(t.origins, path);
      dst[k] = v;
      t.origins[path] = org;
    }
  }
}

// Reads a file's `base:` files (depth first, in order), then the file's own keys over them.
void compose_text(Tree& t, const std::string& text, const Where& w, std::vector<std::filesystem::path>& stack) {
  if (blank(text))
    throw ConfigError(w.chain + ": config file is empty (the smallest config is `scenario: env1` and `method: lee`)");
  const YAML::Node root = load_yaml(text, w.file);
  if (!root.IsMap())
    throw ConfigError(w.chain + ":" + std::to_string(root.Mark().line + 1) + ": expected a mapping of keys at the top level");
  if (const YAML::Node b = root["base"]) {
    std::vector<YAML::Node> items;
    if (b.IsScalar()) items.push_back(b);
    else if (b.IsSequence()) for (const auto& x : b) items.push_back(x);
    else throw ConfigError(at(w, b.Mark()) + ": base: expected a file or a list of files");
    for (const YAML::Node& item : items) {
      if (!item.IsScalar()) throw ConfigError(at(w, item.Mark()) + ": base: expected a file name, got a list or mapping");
      std::filesystem::path p(item.Scalar());
      if (p.is_relative()) p = w.dir / p;
      p = p.lexically_normal();
      std::error_code ec;
      if (!std::filesystem::exists(p, ec) || std::filesystem::is_directory(p, ec))
        throw ConfigError(at(w, item.Mark()) + ": base: '" + item.Scalar() + "' not found (looked for " + p.string() + ")" +
                          moved_hint(p));
      const auto canon = std::filesystem::weakly_canonical(p, ec);
      if (std::find(stack.begin(), stack.end(), canon) != stack.end())
        throw ConfigError(at(w, item.Mark()) + ": base: cycle: " + p.string() + " is already being read (" +
                          join_chain(w.chain, p.string()) + ")");
      stack.push_back(canon);
      compose_text(t, read_file(p.string(), "config file"), Where{join_chain(w.chain, p.string()), p.string(), p.parent_path(), true},
                   stack);
      stack.pop_back();
    }
  }
  merge_map(t, t.root, root, "", w, ++t.seq, true);
}

// Every tree starts with the default scenario, env 1, which a config replaces or changes.
Tree start_tree() {
  Tree t;
  t.root["scenario"] = YAML::Node(YAML::NodeType::Map);
  const Where w{"", "", ".", true};
  expand_scenario(t, t.root["scenario"], YAML::Node("env1"), w, 0);
  for (auto& [k, o] : t.origins) o.file += ", the default scenario", o.chain += ", the default scenario";
  return t;
}

void apply_override(Tree& t, const ConfigOverride& o) {
  YAML::Node value;
  try {
    value = YAML::Load(o.value);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(o.option + ": " + o.key + ": cannot read the value as YAML: " + e.msg);
  }
  // KEY.PATH=VALUE as the nested mapping {KEY: {PATH: VALUE}}.
  std::vector<std::string> parts;
  std::stringstream ss(o.key);
  for (std::string p; std::getline(ss, p, '.');) parts.push_back(p);
  YAML::Node nested = value;
  for (auto it = parts.rbegin(); it != parts.rend(); ++it) {
    YAML::Node m(YAML::NodeType::Map);
    m[*it] = nested;
    nested = m;
  }
  merge_map(t, t.root, nested, "", Where{o.option, o.option, ".", false}, ++t.seq, false);
}

// ---------------------------------------------------------------------------------------------
// Resolution and validation.

void validate_impl(const ExperimentConfig& c, const ParseContext& ctx) {
  auto fail = [&](const std::string& key, const std::string& msg) {
    throw ConfigError(locate(ctx.origins, ctx.source, key, YAML::Mark::null_mark()) + ": " + msg);
  };
  const Scenario& s = c.scenario;
  // Rates (docs/model.md §3-§4): physics divides control, control divides the env step.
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
  if (c.agent.her.strategy != HerStrategy::none && c.task.teleport_on_arrival)
    fail("agent.her.strategy",
         "cannot relabel with task.teleport_on_arrival: the flight after a teleport is not the flight to another target");
  if (c.task.start_sampling == StartSampling::tank && c.task.tank_clearance < c.task.collision_range)
    fail("task.tank_clearance", "must be at least task.collision_range (" + fmt_num(c.task.collision_range) +
                                    "), or a sampled start would be a collision at its first scan");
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
  for (const ScenarioTest& t : s.tests) {
    check_point("scenario.tests." + t.name + ".start", t.start);
    check_point("scenario.tests." + t.name + ".target", t.target);
  }
}

std::string test_names_impl(const Scenario& s) {
  if (s.tests.empty()) return "scenario " + s.name + " has no named tests";
  std::string names;
  for (const ScenarioTest& t : s.tests) names += (names.empty() ? "" : ", ") + t.name;
  return "scenario " + s.name + " has " + names;
}

// A named test sets start and target unless a later layer set them itself; the resolved `test`
// names the test whose poses start and target are (or is empty).
void resolve_test(Scenario& s, const ParseContext& ctx) {
  const Origins& o = *ctx.origins;
  auto seq_of = [&](const std::string& k) {
    const auto it = o.find(k);
    return it == o.end() ? -1 : it->second.seq;
  };
  auto fail = [&](const std::string& key, const std::string& msg) {
    throw ConfigError(locate(ctx.origins, ctx.source, key, YAML::Mark::null_mark()) + ": " + msg);
  };
  const int st = seq_of("scenario.test"), ss = seq_of("scenario.start"), sg = seq_of("scenario.target");
  bool start_set = ss >= 0, target_set = sg >= 0;
  if (!s.test.empty()) {
    const auto it = std::find_if(s.tests.begin(), s.tests.end(), [&](const ScenarioTest& t) { return t.name == s.test; });
    if (it == s.tests.end()) fail("scenario.test", "unknown test '" + s.test + "'; " + test_names_impl(s));
    if (ss < st) s.start = it->start, start_set = true;
    if (sg < st) s.target = it->target, target_set = true;
  }
  if (!start_set || !target_set)
    fail(start_set ? "scenario.target" : "scenario.start",
         "not set; give scenario.start and scenario.target, or scenario.test naming one of scenario.tests");
  std::string matched;
  for (const ScenarioTest& t : s.tests)
    if (t.start == s.start && t.target == s.target && (matched.empty() || t.name == s.test)) matched = t.name;
  s.test = matched;
}

void resolve_agent(ExperimentConfig& c) {
  if (!c.agent.tau) c.agent.tau = default_tau(c.method);
  if (!c.agent.critic_loss) c.agent.critic_loss = default_critic_loss(c.method);
}

ExperimentConfig resolve_tree(const Tree& t, const std::string& source, bool legacy) {
  const ParseContext ctx{source, &t.origins, legacy};
  ExperimentConfig c;
  c.scenario = Scenario{};
  Parser p(t.root, "", ctx);
  p.section("scenario", c.scenario);
  top_fields(p, c);
  p.check_unknown();
  resolve_agent(c);
  resolve_test(c.scenario, ctx);
  validate_impl(c, ctx);
  return c;
}

std::string leaf_text(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar().empty() ? "''" : n.Scalar();
  YAML::Node flow = YAML::Clone(n);
  flow.SetStyle(YAML::EmitterStyle::Flow);
  YAML::Emitter e;
  e << flow;
  return e.c_str();
}

// Who set each key of the resolved config: a file, an option, or the default.
void collect_sources(const YAML::Node& n, const std::string& prefix, const ExperimentConfig& c, const Origins& o,
                     std::vector<std::pair<std::string, std::string>>& out) {
  for (auto it = n.begin(); it != n.end(); ++it) {
    const std::string path = prefix.empty() ? it->first.Scalar() : prefix + "." + it->first.Scalar();
    if (it->second.IsMap()) {
      collect_sources(it->second, path, c, o, out);
      continue;
    }
    std::string who;
    const auto f = o.find(path);
    const auto test = o.find("scenario.test");
    if (f != o.end()) who = f->second.file;
    else if (path == "agent.tau" || path == "agent.critic_loss") who = std::string("default for method ") + method_name(c.method);
    else if ((path == "scenario.start" || path == "scenario.target") && test != o.end())
      who = "scenario.test (" + test->second.file + ")";
    else if (path == "scenario.test" && !c.scenario.test.empty()) who = "the test whose start and target these are";
    else who = "default";
    out.emplace_back(path + ": " + leaf_text(it->second), who);
  }
}

Scenario builtin_scenario(const std::string& name) {
  Tree t;
  t.root["scenario"] = YAML::Node(YAML::NodeType::Map);
  expand_scenario(t, t.root["scenario"], YAML::Node(name), Where{"", "", ".", true}, 0);
  const ParseContext ctx{"<" + name + ">", &t.origins, false};
  Scenario s;
  Parser p(t.root, "", ctx);
  p.section("scenario", s);
  resolve_test(s, ctx);
  return s;
}

}  // namespace

std::string test_names(const Scenario& s) { return test_names_impl(s); }

Scenario scenario_env1() {
  static const Scenario s = builtin_scenario("env1");
  return s;
}
Scenario scenario_env2() {
  static const Scenario s = builtin_scenario("env2");
  return s;
}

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

ConfigOverride parse_set_option(const std::string& arg) {
  const std::string option = "--set " + arg;
  const auto eq = arg.find('=');
  if (eq == std::string::npos)
    throw ConfigError(option + ": expected KEY.PATH=VALUE (for example --set agent.tau=0.005)");
  const std::string key = arg.substr(0, eq);
  std::stringstream ss(key);
  int parts = 0;
  for (std::string p; std::getline(ss, p, '.'); ++parts)
    if (p.empty() || p.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") != std::string::npos)
      throw ConfigError(option + ": '" + key + "' is not a key path (names of lowercase letters, digits and _, joined by '.')");
  if (parts == 0 || key.back() == '.')
    throw ConfigError(option + ": '" + key + "' is not a key path (names of lowercase letters, digits and _, joined by '.')");
  return ConfigOverride{option, key, arg.substr(eq + 1)};
}

namespace {
struct KeyNames {
  std::set<std::string> keys;
  template <class T, class... A>
  void operator()(const std::string& k, T&, A&&...) { keys.insert(k); }
  template <class S>
  void list(const std::string& k, std::vector<S>&) { keys.insert(k); }
};

// True when a file's top level holds scenario keys only (configs/scenarios/*.yaml: name, tests,
// risers, ...; `base:` then names a scenario). No experiment key is a scenario key, so such a
// file would otherwise fail on its first key.
bool scenario_document(const std::string& text, const std::string& source) {
  if (blank(text)) return false;
  const YAML::Node root = load_yaml(text, source);
  if (!root.IsMap() || root.size() == 0) return false;
  KeyNames names;
  Scenario s;
  scenario_fields(names, s);
  bool any = false;
  for (auto it = root.begin(); it != root.end(); ++it) {
    if (!it->first.IsScalar()) return false;
    const std::string k = it->first.Scalar();
    if (k == "base") continue;
    if (!names.keys.count(k)) return false;
    any = true;
  }
  return any;
}
}  // namespace

ResolvedConfig resolve_config(const std::string& config, const std::vector<ConfigOverride>& overrides) {
  Tree t = start_tree();
  ResolvedConfig r;
  if (config == "default" || config == "quick") {
    r.source = "<" + config + ">";
    std::vector<std::filesystem::path> stack;
    compose_text(t, config == "default" ? kDefaultConfigYaml : kQuickConfigYaml, Where{r.source, r.source, ".", true}, stack);
  } else {
    const std::filesystem::path p(config);
    std::error_code ec;
    if (!std::filesystem::exists(p, ec)) throw ConfigError(config + ": config file not found" + moved_hint(p));
    r.source = config;
    const std::string text = read_file(config, "config file");
    const std::string dir = p.parent_path().string();
    if (scenario_document(text, config)) {
      // A scenario file given as the config: the experiment `scenario: FILE`, all else default.
      const Where w{"", "", ".", true};
      erase_below(t.origins, "scenario");
      t.origins["scenario"] = Origin{config, config, YAML::Mark::null_mark(), ++t.seq};
      t.root["scenario"] = YAML::Node(YAML::NodeType::Map);
      expand_scenario(t, t.root["scenario"], YAML::Node(config), w, 0);
    } else {
      std::vector<std::filesystem::path> stack{std::filesystem::weakly_canonical(p, ec)};
      compose_text(t, text, Where{config, config, dir.empty() ? "." : dir, true}, stack);
    }
  }
  for (const ConfigOverride& o : overrides) apply_override(t, o);
  r.cfg = resolve_tree(t, r.source, false);
  const YAML::Node dumped = YAML::Load(dump_config(r.cfg));
  collect_sources(dumped, "", r.cfg, t.origins, r.sources);
  return r;
}

ExperimentConfig parse_config(const std::string& text, const std::string& source, const std::string& base_dir) {
  return parse_config(text, source, base_dir, {});
}

ExperimentConfig parse_config(const std::string& text, const std::string& source, const std::string& base_dir,
                              const std::vector<ConfigOverride>& overrides) {
  Tree t = start_tree();
  std::vector<std::filesystem::path> stack;
  compose_text(t, text, Where{source, source, base_dir, true}, stack);
  for (const ConfigOverride& o : overrides) apply_override(t, o);
  return resolve_tree(t, source, false);
}

// A config stored before scenarios had named tests has no scenario.tests, and the tree would keep
// the default scenario's (env 1's) whatever the stored scenario: `--test` on an old env-2 run
// would fly env 1's pairs. Such a scenario gets the tests of the built-in scenario of its name
// (same riser count), or none.
namespace {
void restore_stored_tests(Tree& t, const std::string& text, const std::string& source) {
  const YAML::Node stored = load_yaml(text, source);
  if (!stored.IsMap() || !stored["scenario"] || !stored["scenario"].IsMap() || stored["scenario"]["tests"]) return;
  YAML::Node scen = t.root["scenario"];
  scen.remove("tests");
  erase_below(t.origins, "scenario.tests");
  const YAML::Node name = stored["scenario"]["name"];
  const std::string n = name && name.IsScalar() ? name.Scalar() : "";
  if (n != "env1" && n != "env2") return;
  const Scenario builtin = builtin_scenario(n);
  const YAML::Node risers = scen["risers"];
  if ((risers && risers.IsSequence() ? risers.size() : 0) != builtin.risers.size()) return;
  const auto point = [](const Vec3d& p) {
    YAML::Node seq(YAML::NodeType::Sequence);
    for (double x : p) seq.push_back(shortest(x));
    return seq;
  };
  YAML::Node tests(YAML::NodeType::Map);
  for (const ScenarioTest& st : builtin.tests) {
    tests[st.name]["start"] = point(st.start);
    tests[st.name]["target"] = point(st.target);
  }
  scen["tests"] = tests;
  t.origins["scenario.tests"] =
      Origin{source + ", named tests of the built-in " + n, source, YAML::Mark::null_mark(), 0, false};
}
}  // namespace

ExperimentConfig parse_stored_config(const std::string& text, const std::string& source) {
  Tree t = start_tree();
  std::vector<std::filesystem::path> stack;
  compose_text(t, text, Where{source, source, ".", true}, stack);
  restore_stored_tests(t, text, source);
  return resolve_tree(t, source, true);
}

ResolvedConfig resolve_stored_config(const std::string& text, const std::string& source,
                                     const std::vector<ConfigOverride>& overrides) {
  Tree t = start_tree();
  std::vector<std::filesystem::path> stack;
  compose_text(t, text, Where{source, source, ".", true}, stack);
  restore_stored_tests(t, text, source);
  for (const ConfigOverride& o : overrides) apply_override(t, o);
  ResolvedConfig r;
  r.source = source;
  r.cfg = resolve_tree(t, source, true);
  const YAML::Node dumped = YAML::Load(dump_config(r.cfg));
  collect_sources(dumped, "", r.cfg, t.origins, r.sources);
  return r;
}

ResolvedConfig resolve_stored_file(const std::string& path, const std::vector<ConfigOverride>& overrides) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw ConfigError(path + ": config file not found");
  return resolve_stored_config(read_file(path, "config file"), path, overrides);
}

ExperimentConfig load_config(const std::string& path) { return resolve_config(path).cfg; }

void validate_config(const ExperimentConfig& cfg, const std::string& source) {
  ExperimentConfig c = cfg;
  resolve_agent(c);
  validate_impl(c, ParseContext{source, nullptr, false});
}

std::string dump_config(const ExperimentConfig& cfg_in) {
  ExperimentConfig c = cfg_in;
  resolve_agent(c);  // a config built in code may leave the method's defaults unset
  YAML::Emitter e;
  e << YAML::BeginMap;
  Dumper d(e);
  d.section("scenario", c.scenario);
  top_fields(d, c);
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

std::string dump_sources(const ResolvedConfig& r) {
  std::size_t w = 0;
  for (const auto& [kv, who] : r.sources) w = std::max(w, kv.size());
  w = std::min<std::size_t>(w, 60);
  std::string out;
  for (const auto& [kv, who] : r.sources) {
    out += kv;
    out += std::string(kv.size() < w ? w - kv.size() : 0, ' ') + "  # " + who + "\n";
  }
  return out;
}

}  // namespace huauv
