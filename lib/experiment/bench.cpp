// `huauv bench`: update cost of DDPG, SAC and TD3 for the config's networks and batch, the
// analytic GFLOP per update against a same-run GEMM roofline, batch-1 actor inference, and
// env steps/s (physics + controller + sensor, one thread) with a random policy.
#include <chrono>
#include <cstdio>
#include <vector>

#include "common/rng.hpp"
#include "config/config.hpp"
#include "env/nav_env.hpp"
#include "experiment/commands.hpp"
#include "rl/agent.hpp"
#include "rl/flops.hpp"
#include "rl/gemm.hpp"

namespace huauv {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Repeats f until `seconds` have passed (at least `min_reps` times); returns seconds per call.
template <class F>
double time_per_call(double seconds, int min_reps, F&& f) {
  f();  // warm-up
  int reps = 0;
  const auto t0 = Clock::now();
  while (reps < min_reps || since(t0) < seconds) {
    f();
    ++reps;
  }
  return since(t0) / reps;
}

struct MethodBench {
  const char* name;
  double update_ms = 0, gflop = 0, gflops = 0, ratio = 0;
};

}  // namespace

int run_bench_command(const LoadedConfig& c, double seconds, bool json, std::ostream& out) {
  const ExperimentConfig& cfg = c.cfg;
  Rng rng(1);

  // Roofline: the same GEMM kernel the networks use, 512x512 by 512x256, float.
  const int M = 512, K = 512, N = 256;
  std::vector<float> A(M * K), B(K * N), C(M * N);
  for (auto& x : A) x = static_cast<float>(rng.uniform(-1, 1));
  for (auto& x : B) x = static_cast<float>(rng.uniform(-1, 1));
  rl::GemmScratch scratch;
  scratch.set_threads(cfg.compute.threads);
  const double gemm_s = time_per_call(seconds * 0.5, 20, [&] {
    rl::gemm(rl::Op::N, rl::Op::N, M, N, K, A.data(), M, B.data(), K, C.data(), M, false, scratch);
  });
  const double gemm_gflops = 2.0 * M * N * K / gemm_s * 1e-9;

  // Updates: a buffer filled with random transitions, warm-up passed.
  std::vector<MethodBench> methods = {{"ddpg"}, {"sac"}, {"td3"}};
  const Method ms[] = {Method::ddpg, Method::sac, Method::td3};
  double infer_us = 0;
  for (int i = 0; i < 3; ++i) {
    AgentParams p = cfg.agent;
    auto agent = rl::make_agent(ms[i], p, kObsDim, kActDim, 7);
    agent->set_threads(cfg.compute.threads);
    std::vector<float> s(kObsDim), s2(kObsDim), a(kActDim);
    const int fill = std::max(p.warmup + 1, p.batch_size) + 16;
    for (int k = 0; k < fill; ++k) {
      for (auto& x : s) x = static_cast<float>(rng.uniform(-1, 1));
      for (auto& x : s2) x = static_cast<float>(rng.uniform(-1, 1));
      for (auto& x : a) x = static_cast<float>(rng.uniform(-1, 1));
      agent->store(s.data(), a.data(), static_cast<float>(rng.uniform(-1, 1)), s2.data(), rng.uniform() < 0.05);
    }
    const double per = time_per_call(seconds, 5, [&] { agent->update(); });
    MethodBench& mb = methods[i];
    mb.update_ms = per * 1e3;
    mb.gflop = rl::update_flops(ms[i], p, kObsDim, kActDim) * 1e-9;
    mb.gflops = mb.gflop / per;
    mb.ratio = mb.gflops / gemm_gflops;
    if (ms[i] == cfg.method || (cfg.method == Method::lee && ms[i] == Method::ddpg)) {
      float act[kActDim];
      infer_us = time_per_call(seconds * 0.2, 100, [&] { agent->act(s.data(), act, false); }) * 1e6;
    }
  }

  // Env steps/s with a uniformly random policy, one thread, restarting on episode end.
  NavEnv env(cfg);
  const Vector3 start(cfg.scenario.start[0], cfg.scenario.start[1], cfg.scenario.start[2]);
  const Vector3 target(cfg.scenario.target[0], cfg.scenario.target[1], cfg.scenario.target[2]);
  std::uint64_t seed = 0;
  env.reset(start, cfg.scenario.start_yaw, target, seed);
  long steps = 0;
  const auto t0 = Clock::now();
  while (since(t0) < seconds) {
    for (int k = 0; k < 100; ++k) {
      const StepResult r = env.step(Eigen::Vector3d(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)));
      ++steps;
      if (r.done() || r.arrived) env.reset(start, cfg.scenario.start_yaw, target, ++seed);
    }
  }
  const double env_sps = steps / since(t0);
  const double realtime = env_sps * cfg.task.step_duration;

  char buf[512];
  if (json) {
    out << "{\n";
    for (const auto& m : methods) {
      std::snprintf(buf, sizeof buf,
                    "  \"%s\": {\"update_ms\": %.4f, \"gflop_per_update\": %.4f, \"gflops\": %.3f, \"roofline_ratio\": %.4f},\n",
                    m.name, m.update_ms, m.gflop, m.gflops, m.ratio);
      out << buf;
    }
    std::snprintf(buf, sizeof buf,
                  "  \"gemm_gflops\": %.3f,\n  \"gemm_kernel\": \"%s\",\n  \"actor_infer_us\": %.3f,\n"
                  "  \"env_steps_per_s\": %.1f,\n  \"realtime_factor\": %.1f,\n  \"batch_size\": %d,\n  \"threads\": %d,\n",
                  gemm_gflops, rl::gemm_uses_avx512() ? "avx512" : "eigen", infer_us, env_sps, realtime,
                  cfg.agent.batch_size, cfg.compute.threads);
    out << buf;
    auto dims = [](const std::vector<int>& v) {
      std::string s = "[";
      for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + std::to_string(v[i]);
      return s + "]";
    };
    out << "  \"actor_hidden\": " << dims(cfg.agent.actor_hidden) << ",\n  \"critic_hidden\": " << dims(cfg.agent.critic_hidden)
        << "\n}\n";
  } else {
    std::snprintf(buf, sizeof buf, "networks: actor %zu x %d, critic %zu x %d, batch %d, threads %d\n", cfg.agent.actor_hidden.size(),
                  cfg.agent.actor_hidden.empty() ? 0 : cfg.agent.actor_hidden[0], cfg.agent.critic_hidden.size(),
                  cfg.agent.critic_hidden.empty() ? 0 : cfg.agent.critic_hidden[0], cfg.agent.batch_size,
                  cfg.compute.threads);
    out << buf;
    out << "method   ms/update   GFLOP/update   GFLOP/s   of GEMM roofline\n";
    for (const auto& m : methods) {
      std::snprintf(buf, sizeof buf, "%-8s %9.3f   %12.3f   %7.1f   %6.1f %%\n", m.name, m.update_ms, m.gflop, m.gflops,
                    100 * m.ratio);
      out << buf;
    }
    std::snprintf(buf, sizeof buf,
                  "GEMM 512x512 * 512x256 float (%s, same threads): %.1f GFLOP/s\nactor inference (batch 1): %.2f us\n"
                  "env steps/s (random policy, one thread): %.0f  (%.0fx real time at %.2f s per step)\n",
                  rl::gemm_uses_avx512() ? "avx512 kernel" : "eigen", gemm_gflops, infer_us, env_sps, realtime,
                  cfg.task.step_duration);
    out << buf;
  }
  return 0;
}

}  // namespace huauv
