// Reference for tests/python/test_same_numbers.py: drives huauv::NavEnv directly with a fixed
// action sequence and writes every observation and reward, so the Python binding can be checked
// bit for bit against the C++ env.
//   nav_env_trace CONFIG MODE(train|test) SEED ACTIONS.f64 OUT.bin
// ACTIONS.f64: K x 3 little-endian doubles. OUT.bin: one record per reset and per step:
// float32 obs[26], float64 reward, int8 terminated, int8 truncated, int8 is_reset (packed).
// Episode k after seed S: reset_training(derive(S, rng_stream::episode(k)), k) as `huauv train`, or trial k
// of `huauv eval` (seed S + k); a finished episode is followed by the next one's reset.
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "common/rng_streams.hpp"
#include "config/config.hpp"
#include "env/nav_env.hpp"

using namespace huauv;

namespace {
void put(std::ofstream& f, const Observation& o, int dim, double reward, bool term, bool trunc, bool is_reset) {
  f.write(reinterpret_cast<const char*>(o.data()), sizeof(float) * dim);
  f.write(reinterpret_cast<const char*>(&reward), sizeof reward);
  const char flags[3] = {static_cast<char>(term), static_cast<char>(trunc), static_cast<char>(is_reset)};
  f.write(flags, 3);
}
}  // namespace

int main(int argc, char** argv) {
  if (argc != 6) {
    std::cerr << "usage: nav_env_trace CONFIG MODE SEED ACTIONS.f64 OUT.bin\n";
    return 2;
  }
  const ExperimentConfig cfg = load_config(argv[1]);
  const bool train = std::string(argv[2]) == "train";
  const std::uint64_t seed = std::stoull(argv[3]);
  std::vector<double> actions;
  {
    std::ifstream in2(argv[4], std::ios::binary | std::ios::ate);
    const auto bytes = static_cast<std::size_t>(in2.tellg());
    actions.resize(bytes / sizeof(double));
    in2.seekg(0);
    in2.read(reinterpret_cast<char*>(actions.data()), static_cast<std::streamsize>(bytes));
  }
  std::ofstream out(argv[5], std::ios::binary);
  NavEnv env(cfg);
  std::uint64_t k = 0;
  const auto reset = [&] {
    const Vector3 start(cfg.scenario.start[0], cfg.scenario.start[1], cfg.scenario.start[2]);
    const Vector3 target(cfg.scenario.target[0], cfg.scenario.target[1], cfg.scenario.target[2]);
    if (train) env.reset_training(Rng::derive(seed, rng_stream::episode(k)), k);
    else env.reset(start, cfg.scenario.start_yaw, target, seed + k);
    ++k;
    put(out, env.observation(), env.obs_dim(), 0.0, false, false, true);
  };
  reset();
  for (std::size_t i = 0; i + 2 < actions.size(); i += 3) {
    const StepResult r = env.step(Eigen::Vector3d(actions[i], actions[i + 1], actions[i + 2]));
    const bool term = r.collision || (!train && r.arrived);
    const bool trunc = !term && r.timeout;
    put(out, env.observation(), env.obs_dim(), r.reward, term, trunc, false);
    if (term || trunc) reset();
  }
  return 0;
}
