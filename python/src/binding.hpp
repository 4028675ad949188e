// Shared parts of the huauv Python module (docs/python.md): the config adapter, the Gymnasium
// episode bookkeeping around one NavEnv, and the worker pool of VecNavEnv.
#pragma once
#include <pybind11/pybind11.h>

#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "config/config.hpp"
#include "config/params.hpp"
#include "env/nav_env.hpp"

namespace huauv::py_binding {

namespace py = pybind11;

struct PyConfig {
  ExperimentConfig cfg;
  std::string source;  // file path, "<string>", "<dict>", "<default>" or "<quick>"
};

// The one place a Python config (path, YAML text or dict) becomes a validated ExperimentConfig,
// as the command line's load() does; ConfigError (a ValueError in Python) on bad input.
// `overrides` are applied after the config's own layers, as the command line's options are.
PyConfig load_experiment(const py::object& config, const std::vector<ConfigOverride>& overrides = {});

// Which reset an episode uses: the training protocol (start pose of the scenario, goal sampler,
// arrival draws a new target) or the Table II test protocol (fixed start and target, arrival ends
// the episode). docs/model.md §5.
enum class Protocol { train, test };
Protocol parse_protocol(const std::string& mode);

// One NavEnv with the Gymnasium episode bookkeeping. Episode k after seeding with S uses
// reset_training(derive(S, rng_stream::episode(k)), k) (= episode k of `huauv train --seed S`)
// in the train protocol, and reset(start, target, S + k) (= trial k of `huauv eval --seed S`) in
// the test one.
class EnvSlot {
 public:
  EnvSlot(const ExperimentConfig& cfg, Protocol protocol, std::uint64_t seed);

  void reset(std::optional<std::uint64_t> seed);
  struct Step {
    double reward = 0;
    bool terminated = false, truncated = false;
  };
  // `action` must be finite (checked by the caller); the env clips it to [-1,1]^3.
  Step step(const Eigen::Vector3d& action);

  NavEnv env;
  Protocol protocol;
  std::uint64_t seed;
  std::uint64_t next_episode = 0;  // index of the episode the next reset() starts
  bool started = false, over = false;
  Outcome outcome = Outcome::running;
  CollisionCause cause = CollisionCause::none;
  bool arrived = false;  // the last step reached a target
};

// Fixed worker threads; run() calls fn(i) for i in [0, n), thread t taking the contiguous block
// [t n / T, (t+1) n / T) (the calling thread is thread 0). The first exception is rethrown.
class WorkerPool {
 public:
  explicit WorkerPool(int threads);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;
  int threads() const { return threads_; }
  void run(int n, const std::function<void(int)>& fn);

 private:
  void block(int t);
  void loop(int t);
  int threads_;
  std::vector<std::thread> workers_;
  std::mutex mu_;
  std::condition_variable start_cv_, done_cv_;
  std::uint64_t generation_ = 0;
  int pending_ = 0;
  bool quit_ = false;
  int n_ = 0;
  const std::function<void(int)>* fn_ = nullptr;
  std::vector<std::exception_ptr> errors_;
};

void bind_vec_env(py::module_& m);
// huauv._core.rl (python/src/rl.cpp).
void bind_rl(py::module_& m);
Eigen::Vector3d checked_action(const py::handle& action, const char* who);

}  // namespace huauv::py_binding
