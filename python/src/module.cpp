// huauv._core: the navigation task of docs/model.md §5 in the Gymnasium conventions
// (docs/python.md). The pure-Python package huauv adds the spaces and the gymnasium wrapper.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <atomic>
#include <cmath>

#include "binding.hpp"
#include "common/rng_streams.hpp"
#include "config/config.hpp"
#include "experiment/eval/eval.hpp"
#include "experiment/version.hpp"

namespace huauv::py_binding {

namespace {

const char* outcome_name(Outcome o) {
  switch (o) {
    case Outcome::arrived: return "arrived";
    case Outcome::collision: return "collision";
    case Outcome::timeout: return "timeout";
    case Outcome::running: return "running";
  }
  return "?";
}

// The observation's first `dim` floats (obs_dim(task): the paper's 26, or more with
// task.observe_depth / observe_velocity).
py::array_t<float> obs_array(const Observation& o, int dim) {
  py::array_t<float> a(dim);
  std::copy_n(o.begin(), dim, a.mutable_data());
  return a;
}

Vector3 to_vec(const Vec3d& v) { return {v[0], v[1], v[2]}; }

std::string shape_str(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += std::to_string(a.shape(i)) + (a.ndim() == 1 || i + 1 < a.ndim() ? "," : "");
  return s + ")";
}

}  // namespace

Protocol parse_protocol(const std::string& mode) {
  if (mode == "train") return Protocol::train;
  if (mode == "test") return Protocol::test;
  throw py::value_error("mode must be 'train' or 'test', not '" + mode + "'");
}

Eigen::Vector3d checked_action(const py::handle& action, const char* who) {
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(action);
  if (!a) throw py::type_error(std::string(who) + ": action must be an array of 3 numbers");
  if (a.ndim() != 1 || a.shape(0) != kActDim)
    throw py::value_error(std::string(who) + ": action must have shape (3,), got shape " + shape_str(a));
  const Eigen::Vector3d v(a.data()[0], a.data()[1], a.data()[2]);
  if (!v.allFinite())
    throw py::value_error(std::string(who) + ": action must be finite, got [" + std::to_string(v[0]) + ", " +
                          std::to_string(v[1]) + ", " + std::to_string(v[2]) + "]");
  return v;
}

EnvSlot::EnvSlot(const ExperimentConfig& cfg, Protocol p, std::uint64_t s) : env(cfg), protocol(p), seed(s) {}

void EnvSlot::reset(std::optional<std::uint64_t> new_seed) {
  if (new_seed) {
    seed = *new_seed;
    next_episode = 0;
  }
  const std::uint64_t k = next_episode++;
  const ExperimentConfig& cfg = env.config();
  if (protocol == Protocol::train)
    env.reset_training(Rng::derive(seed, rng_stream::episode(k)), k);
  else
    env.reset(to_vec(cfg.scenario.start), cfg.scenario.start_yaw, to_vec(cfg.scenario.target), seed + k);
  started = true;
  over = false;
  outcome = Outcome::running;
  cause = CollisionCause::none;
  arrived = false;
}

EnvSlot::Step EnvSlot::step(const Eigen::Vector3d& action) {
  const StepResult r = env.step(action);
  Step s;
  s.reward = r.reward;
  arrived = r.arrived;
  cause = r.cause;
  // Gymnasium: terminated = a terminal state of the task (collision; arrival in the test
  // protocol, as run_trial ends a trial); truncated = the max_steps time limit.
  if (r.collision) outcome = Outcome::collision;
  else if (r.arrived && protocol == Protocol::test) outcome = Outcome::arrived;
  else if (r.timeout) outcome = Outcome::timeout;
  s.terminated = outcome == Outcome::collision || outcome == Outcome::arrived;
  s.truncated = outcome == Outcome::timeout;
  over = s.terminated || s.truncated;
  return s;
}

namespace {

py::dict slot_info(const EnvSlot& e) {
  const EpisodeState& ep = e.env.episode();
  py::dict d;
  d["medium"] = e.env.vehicle().medium() == Medium::air ? "air" : "water";
  d["t_air"] = ep.t_air;
  d["t_under"] = ep.t_under;
  d["outcome"] = outcome_name(e.outcome);
  d["collision_cause"] = collision_cause_name(e.cause);
  d["min_range"] = ep.scan.min();
  d["distance"] = e.env.distance_to_target();
  d["arrived"] = e.arrived;
  d["arrivals"] = ep.arrivals;
  d["step"] = ep.step;
  d["episode"] = e.next_episode - 1;
  const Vector3& t = ep.target;
  d["target"] = py::array_t<double>(3, t.data());
  return d;
}

// The single environment; huauv.NavEnv subclasses it in Python and adds the spaces.
class PyNavEnv {
 public:
  PyNavEnv(const py::object& config, std::optional<std::uint64_t> seed, const std::string& mode)
      : loaded_(load_experiment(config)),
        slot_(loaded_.cfg, parse_protocol(mode), seed.value_or(loaded_.cfg.seed)) {}

  py::tuple reset(std::optional<std::uint64_t> seed, const py::object& options) {
    if (!options.is_none()) {
      const py::dict o = options.cast<py::dict>();
      if (o.size() != 0)
        throw py::value_error("NavEnv.reset: options takes no keys (the protocol is the constructor's mode)");
    }
    slot_.reset(seed);
    return py::make_tuple(obs_array(slot_.env.observation(), slot_.env.obs_dim()), slot_info(slot_));
  }

  py::tuple step(const py::handle& action) {
    if (!slot_.started) throw std::runtime_error("NavEnv.step: call reset() first");
    if (slot_.over)
      throw std::runtime_error("NavEnv.step: the episode is over (terminated or truncated); call reset()");
    const EnvSlot::Step s = slot_.step(checked_action(action, "NavEnv.step"));
    return py::make_tuple(obs_array(slot_.env.observation(), slot_.env.obs_dim()), s.reward, s.terminated, s.truncated, slot_info(slot_));
  }

  const ExperimentConfig& cfg() const { return loaded_.cfg; }
  const std::string& source() const { return loaded_.source; }
  std::string mode() const { return slot_.protocol == Protocol::train ? "train" : "test"; }
  py::dict state() const {
    const VehicleState& s = slot_.env.vehicle();
    py::dict d;
    d["time"] = s.time;
    d["position"] = py::array_t<double>(3, s.position.data());
    const double q[4] = {s.orientation.w(), s.orientation.x(), s.orientation.y(), s.orientation.z()};
    d["orientation"] = py::array_t<double>(4, q);
    d["linear_velocity"] = py::array_t<double>(3, s.linear_velocity.data());
    d["angular_velocity"] = py::array_t<double>(3, s.angular_velocity.data());
    d["rotor_speed"] = py::array_t<double>(4, s.rotor_speed.data());
    d["wind"] = py::array_t<double>(2, s.wind.data());
    d["current"] = py::array_t<double>(3, s.current.data());
    return d;
  }

 private:
  PyConfig loaded_;
  EnvSlot slot_;
};

// huauv.evaluate: `huauv eval`'s path (validate the overridden poses, dump_config, run_eval)
// with a Python callable (or the Lee baseline) as the policy.
py::dict evaluate(const py::object& policy, const py::object& config, std::optional<int> trials,
                  std::optional<std::uint64_t> seed, const py::object& out, std::optional<std::array<double, 3>> start,
                  std::optional<std::array<double, 3>> target, bool record_trajectories) {
  // start and target are config overrides, as `huauv eval --start/--target` makes them: the
  // config resolution checks them and names the test they are, if any.
  std::vector<ConfigOverride> ov;
  const auto point = [&](const char* name, const std::optional<std::array<double, 3>>& p, const char* key) {
    if (!p) return;
    char v[96];
    std::snprintf(v, sizeof v, "[%.17g, %.17g, %.17g]", (*p)[0], (*p)[1], (*p)[2]);
    ov.push_back({std::string(name) + "=" + v, key, v});
  };
  point("start", start, "scenario.start");
  point("target", target, "scenario.target");
  const PyConfig c = load_experiment(config, ov);
  ExperimentConfig checked = c.cfg;
  EvalOptions opt;
  opt.trials = trials.value_or(c.cfg.eval.trials);
  if (opt.trials < 1) throw py::value_error("evaluate: trials must be >= 1");
  opt.seed = seed.value_or(c.cfg.seed);
  checked.seed = opt.seed;  // as `huauv eval`: the config records the seed and trial count that ran
  checked.eval.trials = opt.trials;
  if (!out.is_none()) opt.out = py::module_::import("os").attr("fspath")(out).cast<std::string>();
  opt.record_trajectories = record_trajectories;

  Policy fn;
  const bool lee = policy.is_none() || (py::isinstance<py::str>(policy) && policy.cast<std::string>() == "lee");
  if (!lee) {
    if (!PyCallable_Check(policy.ptr())) throw py::type_error("evaluate: policy must be a callable, None or 'lee'");
    fn = [policy, dim = obs_dim(checked.task)](const Observation& o) {
      return checked_action(policy(obs_array(o, dim)), "evaluate: policy");
    };
  }
  std::atomic<bool> stop{false};
  std::vector<TrialResult> results;
  const EvalSummary s = run_eval(checked, dump_config(checked), opt, fn, stop, [&](int, const TrialResult& r) {
    results.push_back(r);
    if (PyErr_CheckSignals() != 0) stop = true;  // Ctrl-C: write the completed trials, then raise
  });
  if (PyErr_Occurred()) throw py::error_already_set();

  const auto n = static_cast<py::ssize_t>(results.size());
  py::array_t<int> success(n), outcome(n), cause(n), steps(n);
  py::array_t<double> t_air(n), t_under(n), final_distance(n);
  for (py::ssize_t i = 0; i < n; ++i) {
    const TrialResult& r = results[i];
    success.mutable_at(i) = r.success;
    outcome.mutable_at(i) = static_cast<int>(r.outcome);
    cause.mutable_at(i) = static_cast<int>(r.cause);
    steps.mutable_at(i) = r.steps;
    t_air.mutable_at(i) = r.t_air;
    t_under.mutable_at(i) = r.t_under;
    final_distance.mutable_at(i) = r.final_distance;
  }
  py::dict per_trial;
  per_trial["success"] = success;
  per_trial["outcome"] = outcome;
  per_trial["collision_cause"] = cause;
  per_trial["steps"] = steps;
  per_trial["t_air"] = t_air;
  per_trial["t_under"] = t_under;
  per_trial["final_distance"] = final_distance;
  py::dict d;
  d["trials"] = s.trials;
  d["requested"] = s.requested;
  d["interrupted"] = s.interrupted;
  d["success_pct"] = s.success_pct;
  d["t_air_mean"] = s.t_air_mean;
  d["t_air_std"] = s.t_air_std;
  d["t_under_mean"] = s.t_under_mean;
  d["t_under_std"] = s.t_under_std;
  d["steps_mean"] = s.steps_mean;
  d["collisions"] = s.collisions;
  d["timeouts"] = s.timeouts;
  d["line"] = s.line();
  d["per_trial"] = per_trial;
  return d;
}

}  // namespace

}  // namespace huauv::py_binding

PYBIND11_MODULE(_core, m) {
  using namespace huauv;
  using namespace huauv::py_binding;
  m.doc() = "huauv simulator core (see docs/python.md)";
  py::register_exception<ConfigError>(m, "ConfigError", PyExc_ValueError);
  m.attr("OBS_DIM") = kObsDim;
  m.attr("ACT_DIM") = kActDim;
  // huauv.__version__ "0.1.0", huauv.version "0.1.0 (commit ...)" as `huauv --version` prints it.
  m.attr("version") = version_string();
  m.attr("__version__") = version_string().substr(0, version_string().find(' '));

  py::class_<PyNavEnv>(m, "NavEnv", py::dynamic_attr())
      .def(py::init<const py::object&, std::optional<std::uint64_t>, const std::string&>(), py::arg("config"),
           py::kw_only(), py::arg("seed") = py::none(), py::arg("mode") = "train")
      .def("reset", &PyNavEnv::reset, py::kw_only(), py::arg("seed") = py::none(), py::arg("options") = py::none())
      .def("step", &PyNavEnv::step, py::arg("action"))
      .def_property_readonly("mode", &PyNavEnv::mode)
      .def_property_readonly("source", &PyNavEnv::source)
      .def_property_readonly("config_yaml", [](const PyNavEnv& e) { return dump_config(e.cfg()); })
      .def_property_readonly("max_steps", [](const PyNavEnv& e) { return e.cfg().task.max_steps; })
      .def_property_readonly("step_duration", [](const PyNavEnv& e) { return e.cfg().task.step_duration; })
      .def_property_readonly("no_return", [](const PyNavEnv& e) { return e.cfg().sensor.no_return; })
      .def_property_readonly("observe_depth", [](const PyNavEnv& e) { return e.cfg().task.observe_depth; })
      .def_property_readonly("observe_velocity", [](const PyNavEnv& e) { return e.cfg().task.observe_velocity; })
      .def_property_readonly("obs_dim", [](const PyNavEnv& e) { return obs_dim(e.cfg().task); })
      .def_property_readonly("vehicle_state", &PyNavEnv::state);

  // The observation's length for these keys (NavEnv.obs_dim is that of its config).
  m.def(
      "obs_dim",
      [](bool observe_depth, bool observe_velocity) {
        TaskParams t;
        t.observe_depth = observe_depth;
        t.observe_velocity = observe_velocity;
        return obs_dim(t);
      },
      py::arg("observe_depth") = false, py::arg("observe_velocity") = false);

  m.def("evaluate", &evaluate, py::arg("policy"), py::arg("config"), py::kw_only(), py::arg("trials") = py::none(),
        py::arg("seed") = py::none(), py::arg("out") = py::none(), py::arg("start") = py::none(),
        py::arg("target") = py::none(), py::arg("record_trajectories") = true);

  bind_vec_env(m);
  bind_rl(m);
}
