// huauv._core.VecNavEnv: N environments stepped on worker threads, NumPy in and out, with
// same-step auto-reset (docs/python.md). Each NavEnv owns its ODE world and threading
// implementation, and Simulator allocates ODE's per-thread data on first use from a thread, so
// any env may be stepped from any worker; envs share nothing, so results do not depend on the
// thread count.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <time.h>

#include <algorithm>
#include <chrono>
#include <memory>

#include "binding.hpp"

namespace huauv::py_binding {

WorkerPool::WorkerPool(int threads) : threads_(std::max(1, threads)), errors_(threads_) {
  for (int t = 1; t < threads_; ++t) workers_.emplace_back([this, t] { loop(t); });
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard<std::mutex> lk(mu_);
    quit_ = true;
    ++generation_;
  }
  start_cv_.notify_all();
  for (auto& w : workers_) w.join();
}

void WorkerPool::block(int t) {
  try {
    const int lo = static_cast<int>(static_cast<long long>(t) * n_ / threads_);
    const int hi = static_cast<int>(static_cast<long long>(t + 1) * n_ / threads_);
    for (int i = lo; i < hi; ++i) (*fn_)(i);
  } catch (...) {
    errors_[t] = std::current_exception();
  }
}

void WorkerPool::loop(int t) {
  std::uint64_t seen = 0;
  std::unique_lock<std::mutex> lk(mu_);
  while (true) {
    start_cv_.wait(lk, [&] { return generation_ != seen; });
    seen = generation_;
    if (quit_) return;
    lk.unlock();
    block(t);
    lk.lock();
    if (--pending_ == 0) done_cv_.notify_one();
  }
}

void WorkerPool::run(int n, const std::function<void(int)>& fn) {
  {
    std::lock_guard<std::mutex> lk(mu_);
    fn_ = &fn;
    n_ = n;
    pending_ = threads_ - 1;
    std::fill(errors_.begin(), errors_.end(), nullptr);
    ++generation_;
  }
  start_cv_.notify_all();
  block(0);
  {
    std::unique_lock<std::mutex> lk(mu_);
    done_cv_.wait(lk, [&] { return pending_ == 0; });
  }
  for (auto& e : errors_)
    if (e) std::rethrow_exception(e);
}

namespace {

double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Time spent stepping inside pool runs, for the overhead measurement of examples/bench_vec.py: with
// one thread the calling thread does all the stepping, so its CPU time in here against its CPU
// time in the whole Python loop is the binding's share, untouched by other processes' load.
class KernelClock {
 public:
  explicit KernelClock(double& wall, double& cpu)
      : wall_(wall), cpu_(cpu), w0_(std::chrono::steady_clock::now()), c0_(thread_cpu_seconds()) {}
  ~KernelClock() {
    wall_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - w0_).count();
    cpu_ += thread_cpu_seconds() - c0_;
  }
  KernelClock(const KernelClock&) = delete;
  KernelClock& operator=(const KernelClock&) = delete;

 private:
  double& wall_;
  double& cpu_;
  std::chrono::steady_clock::time_point w0_;
  double c0_;
};

// Per-env info columns (the state after the action, before any auto-reset).
struct InfoArrays {
  explicit InfoArrays(py::ssize_t n)
      : t_air(n), t_under(n), min_range(n), distance(n), medium(n), outcome(n), cause(n), arrived(n), arrivals(n),
        step(n), episode(n) {}
  py::array_t<double> t_air, t_under, min_range, distance;
  py::array_t<std::int8_t> medium, outcome, cause;
  py::array_t<bool> arrived;
  py::array_t<std::int32_t> arrivals, step;
  py::array_t<std::int64_t> episode;
  struct Ptrs {
    double *t_air, *t_under, *min_range, *distance;
    std::int8_t *medium, *outcome, *cause;
    bool* arrived;
    std::int32_t *arrivals, *step;
    std::int64_t* episode;
    void put(int i, const EnvSlot& e) const {
      const EpisodeState& ep = e.env.episode();
      t_air[i] = ep.t_air;
      t_under[i] = ep.t_under;
      min_range[i] = ep.scan.min();
      distance[i] = e.env.distance_to_target();
      medium[i] = static_cast<std::int8_t>(e.env.vehicle().medium());
      outcome[i] = static_cast<std::int8_t>(e.outcome);
      cause[i] = static_cast<std::int8_t>(e.cause);
      arrived[i] = e.arrived;
      arrivals[i] = ep.arrivals;
      step[i] = ep.step;
      episode[i] = static_cast<std::int64_t>(e.next_episode) - 1;
    }
  };
  Ptrs ptrs() {
    return {t_air.mutable_data(),   t_under.mutable_data(), min_range.mutable_data(), distance.mutable_data(),
            medium.mutable_data(),  outcome.mutable_data(), cause.mutable_data(),     arrived.mutable_data(),
            arrivals.mutable_data(), step.mutable_data(),   episode.mutable_data()};
  }
  void into(py::dict& d) const {
    d["t_air"] = t_air;
    d["t_under"] = t_under;
    d["min_range"] = min_range;
    d["distance"] = distance;
    d["medium"] = medium;
    d["outcome"] = outcome;
    d["collision_cause"] = cause;
    d["arrived"] = arrived;
    d["arrivals"] = arrivals;
    d["step"] = step;
    d["episode"] = episode;
  }
};

class PyVecNavEnv {
 public:
  PyVecNavEnv(int n, const py::object& config, std::optional<std::uint64_t> seed, std::optional<int> threads,
              const std::string& mode)
      : loaded_(load_experiment(config)) {
    if (n < 1) throw py::value_error("VecNavEnv: n must be >= 1");
    const int t = threads.value_or(std::min<int>(n, std::max(1u, std::thread::hardware_concurrency())));
    if (t < 1) throw py::value_error("VecNavEnv: threads must be >= 1");
    const Protocol p = parse_protocol(mode);
    const std::uint64_t s = seed.value_or(loaded_.cfg.seed);
    // Env i is NavEnv(config, seed=S + i), as gymnasium's vector envs seed their copies.
    for (int i = 0; i < n; ++i) envs_.push_back(std::make_unique<EnvSlot>(loaded_.cfg, p, s + i));
    pool_ = std::make_unique<WorkerPool>(std::min(t, n));
    mode_ = mode;
  }

  py::tuple reset(std::optional<std::uint64_t> seed, const py::object& options) {
    if (!options.is_none() && options.cast<py::dict>().size() != 0)
      throw py::value_error("VecNavEnv.reset: options takes no keys");
    const auto n = static_cast<py::ssize_t>(envs_.size());
    const int dim = obs_dim(loaded_.cfg.task);
    py::array_t<float> obs({n, static_cast<py::ssize_t>(dim)});
    InfoArrays info(n);
    float* o = obs.mutable_data();
    const auto ip = info.ptrs();
    {
      py::gil_scoped_release nogil;
      pool_->run(static_cast<int>(n), [&](int i) {
        EnvSlot& e = *envs_[i];
        e.reset(seed ? std::optional<std::uint64_t>(*seed + i) : std::nullopt);
        const Observation& ob = e.env.observation();
        std::copy_n(ob.begin(), dim, o + static_cast<std::size_t>(i) * dim);
        ip.put(i, e);
      });
    }
    py::dict d;
    info.into(d);
    return py::make_tuple(obs, d);
  }

  py::tuple step(const py::handle& actions_in) {
    const auto n = static_cast<py::ssize_t>(envs_.size());
    for (const auto& e : envs_)
      if (!e->started) throw std::runtime_error("VecNavEnv.step: call reset() first");
    const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(actions_in);
    if (!a) throw py::type_error("VecNavEnv.step: actions must be an array of shape (n, 3)");
    if (a.ndim() != 2 || a.shape(0) != n || a.shape(1) != kActDim)
      throw py::value_error("VecNavEnv.step: actions must have shape (" + std::to_string(n) + ", 3)");
    const double* ad = a.data();
    // Check every action before stepping any env, so that a bad batch changes nothing.
    for (py::ssize_t k = 0; k < n * kActDim; ++k)
      if (!std::isfinite(ad[k]))
        throw py::value_error("VecNavEnv.step: actions must be finite; env " + std::to_string(k / kActDim) +
                              " has a non-finite entry");

    const int dim = obs_dim(loaded_.cfg.task);
    py::array_t<float> obs({n, static_cast<py::ssize_t>(dim)});
    py::array_t<float> final_obs({n, static_cast<py::ssize_t>(dim)});
    py::array_t<double> reward(n);
    py::array_t<bool> terminated(n), truncated(n);
    InfoArrays info(n);
    float* o = obs.mutable_data();
    float* fo = final_obs.mutable_data();
    double* r = reward.mutable_data();
    bool* te = terminated.mutable_data();
    bool* tr = truncated.mutable_data();
    const auto ip = info.ptrs();
    std::fill(fo, fo + n * dim, 0.0f);
    {
      py::gil_scoped_release nogil;
      const KernelClock clock(kernel_wall_, kernel_cpu_);
      pool_->run(static_cast<int>(n), [&](int i) {
        EnvSlot& e = *envs_[i];
        const double* ai = ad + static_cast<std::size_t>(i) * kActDim;
        const EnvSlot::Step s = e.step(Eigen::Vector3d(ai[0], ai[1], ai[2]));
        r[i] = s.reward;
        te[i] = s.terminated;
        tr[i] = s.truncated;
        ip.put(i, e);
        float* oi = o + static_cast<std::size_t>(i) * dim;
        if (e.over) {
          // Same-step auto-reset: the final observation goes to info, the returned one starts
          // the env's next episode.
          const Observation& last = e.env.observation();
          std::copy_n(last.begin(), dim, fo + static_cast<std::size_t>(i) * dim);
          e.reset(std::nullopt);
        }
        const Observation& ob = e.env.observation();
        std::copy_n(ob.begin(), dim, oi);
      });
    }
    py::array_t<bool> done(n);
    for (py::ssize_t i = 0; i < n; ++i) done.mutable_at(i) = te[i] || tr[i];
    py::dict d;
    info.into(d);
    d["final_obs"] = final_obs;
    d["_final_obs"] = done;
    return py::make_tuple(obs, reward, terminated, truncated, d);
  }

  int num_envs() const { return static_cast<int>(envs_.size()); }
  int threads() const { return pool_->threads(); }
  const std::string& mode() const { return mode_; }
  const ExperimentConfig& cfg() const { return loaded_.cfg; }
  py::dict kernel_time() const {
    py::dict d;
    d["wall_s"] = kernel_wall_;
    d["thread_cpu_s"] = kernel_cpu_;
    return d;
  }

 private:
  double kernel_wall_ = 0.0, kernel_cpu_ = 0.0;  // in step()'s pool runs, cumulative
  PyConfig loaded_;
  std::vector<std::unique_ptr<EnvSlot>> envs_;
  std::unique_ptr<WorkerPool> pool_;
  std::string mode_;
};

}  // namespace

void bind_vec_env(py::module_& m) {
  py::class_<PyVecNavEnv>(m, "VecNavEnv", py::dynamic_attr())
      .def(py::init<int, const py::object&, std::optional<std::uint64_t>, std::optional<int>, const std::string&>(),
           py::arg("n"), py::arg("config"), py::kw_only(), py::arg("seed") = py::none(),
           py::arg("threads") = py::none(), py::arg("mode") = "train")
      .def("reset", &PyVecNavEnv::reset, py::kw_only(), py::arg("seed") = py::none(),
           py::arg("options") = py::none())
      .def("step", &PyVecNavEnv::step, py::arg("actions"))
      .def_property_readonly("num_envs", &PyVecNavEnv::num_envs)
      // Cumulative time inside step()'s C++ stepping: wall seconds, and the calling thread's CPU
      // seconds (all of the stepping when threads == 1). For overhead measurements.
      .def_property_readonly("kernel_time", &PyVecNavEnv::kernel_time)
      .def_property_readonly("threads", &PyVecNavEnv::threads)
      .def_property_readonly("mode", &PyVecNavEnv::mode)
      .def_property_readonly("max_steps", [](const PyVecNavEnv& e) { return e.cfg().task.max_steps; })
      .def_property_readonly("no_return", [](const PyVecNavEnv& e) { return e.cfg().sensor.no_return; })
      .def_property_readonly("observe_depth", [](const PyVecNavEnv& e) { return e.cfg().task.observe_depth; })
      .def_property_readonly("observe_velocity", [](const PyVecNavEnv& e) { return e.cfg().task.observe_velocity; })
      .def_property_readonly("obs_dim", [](const PyVecNavEnv& e) { return obs_dim(e.cfg().task); });
}

}  // namespace huauv::py_binding
