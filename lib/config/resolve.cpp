#include "config/resolve.hpp"

#include <algorithm>
#include <cmath>

#include "config/geometry.hpp"
#include "config/text.hpp"

namespace huauv {
namespace config_detail {

namespace {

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
    if (const PoseCheck f = check_pose(s, p)) fail(key, f.text);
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

}  // namespace

void resolve_agent(ExperimentConfig& c) {
  if (!c.agent.tau) c.agent.tau = default_tau(c.method);
  if (!c.agent.critic_loss) c.agent.critic_loss = default_critic_loss(c.method);
}

ExperimentConfig resolve_tree(const Tree& t, const std::string& source, bool legacy) {
  const ParseContext ctx{source, &t.origins, legacy};
  ExperimentConfig c;
  c.scenario = Scenario{};
  Parser p(t.root, "", ctx);
  fields(p, c);
  p.check_unknown();
  resolve_agent(c);
  resolve_test(c.scenario, ctx);
  validate_impl(c, ctx);
  return c;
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

}  // namespace config_detail

std::string test_names(const Scenario& s) { return config_detail::test_names_impl(s); }

Scenario scenario_env1() {
  static const Scenario s = config_detail::builtin_scenario("env1");
  return s;
}
Scenario scenario_env2() {
  static const Scenario s = config_detail::builtin_scenario("env2");
  return s;
}

void validate_config(const ExperimentConfig& cfg, const std::string& source) {
  ExperimentConfig c = cfg;
  config_detail::resolve_agent(c);
  config_detail::validate_impl(c, config_detail::ParseContext{source, nullptr, false});
}

}  // namespace huauv
