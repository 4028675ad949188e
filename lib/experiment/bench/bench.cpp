// `huauv bench`: update cost of DDPG, SAC and TD3 for the config's networks and batch, the
// analytic GFLOP per update against a same-run GEMM roofline (timed in rounds interleaved with
// the updates), batch-1 actor inference, and
// env steps/s (physics + controller + sensor, one thread) with a random policy.
#include <algorithm>
#include <chrono>
#include <ctime>
#include <memory>
#include <cstdio>
#include <vector>

#include "common/fewseed_stats.hpp"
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

// CPU seconds of the whole process (every thread), so a ratio of two CPU-timed rates does not
// move with how much of the machine the process obtained.
double process_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct Timed {
  double seconds = 0, cpu_seconds = 0;
  long reps = 0;
  double per_call() const { return seconds / static_cast<double>(reps); }
  double cpu_per_call() const { return cpu_seconds / static_cast<double>(reps); }
};

// Repeats f until `seconds` have passed (at least `min_reps` times).
template <class F>
Timed time_calls(double seconds, long min_reps, F&& f) {
  Timed t;
  const auto t0 = Clock::now();
  const double c0 = process_cpu_seconds();
  while (t.reps < min_reps || since(t0) < seconds) {
    f();
    ++t.reps;
  }
  t.seconds = since(t0);
  t.cpu_seconds = process_cpu_seconds() - c0;
  return t;
}

// Rounds per method: each a GEMM slice and an update slice back to back. The roofline ratio is
// the median over rounds of (update GFLOP/s) / (GEMM GFLOP/s of the same round), so a change
// of load on a shared machine moves both sides of a ratio, not only one.
constexpr int kRounds = 5;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return stats::quantile_sorted(v, 0.5);
}

struct MethodBench {
  const char* name;
  double update_ms = 0, gflop = 0, gflops = 0, ratio = 0, cpu_ratio = 0;
};

}  // namespace

int run_bench_command(const LoadedConfig& c, double seconds, bool json, std::ostream& out) {
  const ExperimentConfig& cfg = c.cfg;
  Rng rng(1);
  // agent.precision: bf16 also times fp32 (updates and GEMM) in the same rounds, for the
  // speed-up of the same update in the same run.
  const bool bf16 = cfg.agent.precision == Precision::bf16;
  if (bf16 && !rl::gemm_bf16_available())
    throw ConfigError("agent.precision: bf16 needs a CPU with AVX512_BF16 (the avx512_bf16 flag of /proc/cpuinfo); "
                      "this one has none");

  // Roofline: the same GEMM kernel the networks use, 512x512 by 512x256, float inputs, in the
  // config's precision (and fp32 beside it for bf16).
  const int M = 512, K = 512, N = 256;
  std::vector<float> A(M * K), B(K * N), C(M * N);
  for (auto& x : A) x = static_cast<float>(rng.uniform(-1, 1));
  for (auto& x : B) x = static_cast<float>(rng.uniform(-1, 1));
  rl::GemmScratch scratch, scratch32;
  scratch.set_threads(cfg.compute.threads);
  scratch32.set_threads(cfg.compute.threads);
  if (bf16) scratch.set_precision(rl::GemmPrecision::bf16);
  auto gemm_on = [&](rl::GemmScratch& s) {
    rl::gemm(rl::Op::N, rl::Op::N, M, N, K, A.data(), M, B.data(), K, C.data(), M, false, s);
  };
  auto gemm_call = [&] { gemm_on(scratch); };
  auto gemm32_call = [&] { gemm_on(scratch32); };
  const double gemm_flop = 2.0 * M * N * K;
  gemm_call();  // warm-up
  if (bf16) gemm32_call();
  double gemm_time = 0, gemm32_time = 0;  // over every round of every method
  long gemm_reps = 0, gemm32_reps = 0;

  // Updates: a buffer filled with random transitions, warm-up passed.
  const Method ms[] = {Method::ddpg, Method::sac, Method::td3};
  std::vector<MethodBench> methods = {{method_name(ms[0])}, {method_name(ms[1])}, {method_name(ms[2])}};
  std::vector<MethodBench> methods32 = methods;
  std::vector<double> speedups(3, 0.0);
  double infer_us = 0;
  for (int i = 0; i < 3; ++i) {
    AgentParams p = cfg.agent;
    AgentParams p32 = p;
    p32.precision = Precision::fp32;
    auto agent = rl::make_agent(ms[i], p, kObsDim, kActDim, 7);
    agent->set_threads(cfg.compute.threads);
    std::unique_ptr<rl::Agent> agent32;
    if (bf16) {
      agent32 = rl::make_agent(ms[i], p32, kObsDim, kActDim, 7);
      agent32->set_threads(cfg.compute.threads);
    }
    std::vector<float> s(kObsDim), s2(kObsDim), a(kActDim);
    const int fill = std::max(p.warmup + 1, p.batch_size) + 16;
    for (int k = 0; k < fill; ++k) {
      for (auto& x : s) x = static_cast<float>(rng.uniform(-1, 1));
      for (auto& x : s2) x = static_cast<float>(rng.uniform(-1, 1));
      for (auto& x : a) x = static_cast<float>(rng.uniform(-1, 1));
      const float r = static_cast<float>(rng.uniform(-1, 1));
      const bool term = rng.uniform() < 0.05;
      agent->store(s.data(), a.data(), r, s2.data(), term);
      if (agent32) agent32->store(s.data(), a.data(), r, s2.data(), term);
    }
    MethodBench& mb = methods[i];
    MethodBench& mb32 = methods32[i];
    mb.gflop = mb32.gflop = rl::update_flops(ms[i], p, kObsDim, kActDim) * 1e-9;
    agent->update();  // warm-up
    if (agent32) agent32->update();
    double update_time = 0, update32_time = 0;
    long update_reps = 0, update32_reps = 0;
    std::vector<double> ratios, cpu_ratios, ratios32, cpu_ratios32, speed;
    for (int r = 0; r < kRounds; ++r) {
      // the GEMM gets half of the updates' time over the three methods, as a single slice did
      const Timed g = time_calls(seconds / (6.0 * kRounds), 4, gemm_call);
      const Timed u = time_calls(seconds / kRounds, 1, [&] { agent->update(); });
      gemm_time += g.seconds;
      gemm_reps += g.reps;
      update_time += u.seconds;
      update_reps += u.reps;
      ratios.push_back((mb.gflop * 1e9 / u.per_call()) / (gemm_flop / g.per_call()));
      cpu_ratios.push_back((mb.gflop * 1e9 / u.cpu_per_call()) / (gemm_flop / g.cpu_per_call()));
      if (agent32) {
        const Timed g32 = time_calls(seconds / (6.0 * kRounds), 4, gemm32_call);
        const Timed u32 = time_calls(seconds / kRounds, 1, [&] { agent32->update(); });
        gemm32_time += g32.seconds;
        gemm32_reps += g32.reps;
        update32_time += u32.seconds;
        update32_reps += u32.reps;
        ratios32.push_back((mb.gflop * 1e9 / u32.per_call()) / (gemm_flop / g32.per_call()));
        cpu_ratios32.push_back((mb.gflop * 1e9 / u32.cpu_per_call()) / (gemm_flop / g32.cpu_per_call()));
        speed.push_back(u32.cpu_per_call() / u.cpu_per_call());  // CPU time: the share obtained cancels
      }
    }
    const double per = update_time / static_cast<double>(update_reps);
    mb.update_ms = per * 1e3;
    mb.gflops = mb.gflop / per;
    mb.ratio = median(ratios);
    mb.cpu_ratio = median(cpu_ratios);
    if (agent32) {
      const double per32 = update32_time / static_cast<double>(update32_reps);
      mb32.update_ms = per32 * 1e3;
      mb32.gflops = mb32.gflop / per32;
      mb32.ratio = median(ratios32);
      mb32.cpu_ratio = median(cpu_ratios32);
      speedups[i] = median(speed);
    }
    if (ms[i] == cfg.method || (cfg.method == Method::lee && ms[i] == Method::ddpg)) {
      float act[kActDim];
      agent->act(s.data(), act, false);  // warm-up
      infer_us = time_calls(seconds * 0.2, 100, [&] { agent->act(s.data(), act, false); }).per_call() * 1e6;
    }
  }

  const double gemm_gflops = gemm_flop * static_cast<double>(gemm_reps) / gemm_time * 1e-9;
  const double gemm32_gflops = bf16 ? gemm_flop * static_cast<double>(gemm32_reps) / gemm32_time * 1e-9 : 0.0;
  const char* precision = bf16 ? "bf16" : "fp32";
  const char* kernel = rl::gemm_kernel_name(bf16 ? rl::GemmPrecision::bf16 : rl::GemmPrecision::fp32);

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
                    "  \"%s\": {\"update_ms\": %.4f, \"gflop_per_update\": %.4f, \"gflops\": %.3f, \"roofline_ratio\": %.4f, "
                    "\"roofline_ratio_cpu\": %.4f},\n",
                    m.name, m.update_ms, m.gflop, m.gflops, m.ratio, m.cpu_ratio);
      out << buf;
    }
    std::snprintf(buf, sizeof buf,
                  "  \"gemm_gflops\": %.3f,\n  \"gemm_kernel\": \"%s\",\n  \"precision\": \"%s\",\n  \"actor_infer_us\": %.3f,\n"
                  "  \"env_steps_per_s\": %.1f,\n  \"realtime_factor\": %.1f,\n  \"batch_size\": %d,\n  \"threads\": %d,\n",
                  gemm_gflops, kernel, precision, infer_us, env_sps, realtime, cfg.agent.batch_size, cfg.compute.threads);
    out << buf;
    if (bf16) {
      // the same run's fp32 updates and GEMM, and each update's speed-up (median over rounds of
      // fp32 / bf16 CPU time per update)
      out << "  \"fp32\": {";
      for (std::size_t i = 0; i < methods32.size(); ++i) {
        const auto& m = methods32[i];
        std::snprintf(buf, sizeof buf,
                      "\"%s\": {\"update_ms\": %.4f, \"gflops\": %.3f, \"roofline_ratio\": %.4f, \"roofline_ratio_cpu\": %.4f, "
                      "\"speedup_cpu\": %.4f}, ",
                      m.name, m.update_ms, m.gflops, m.ratio, m.cpu_ratio, speedups[i]);
        out << buf;
      }
      std::snprintf(buf, sizeof buf, "\"gemm_gflops\": %.3f, \"gemm_kernel\": \"%s\"},\n", gemm32_gflops,
                    rl::gemm_kernel_name(rl::GemmPrecision::fp32));
      out << buf;
    }
    auto dims = [](const std::vector<int>& v) {
      std::string s = "[";
      for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + std::to_string(v[i]);
      return s + "]";
    };
    out << "  \"actor_hidden\": " << dims(cfg.agent.actor_hidden) << ",\n  \"critic_hidden\": " << dims(cfg.agent.critic_hidden)
        << "\n}\n";
  } else {
    std::snprintf(buf, sizeof buf, "networks: actor %zu x %d, critic %zu x %d, batch %d, threads %d, precision %s\n",
                  cfg.agent.actor_hidden.size(), cfg.agent.actor_hidden.empty() ? 0 : cfg.agent.actor_hidden[0],
                  cfg.agent.critic_hidden.size(), cfg.agent.critic_hidden.empty() ? 0 : cfg.agent.critic_hidden[0],
                  cfg.agent.batch_size, cfg.compute.threads, precision);
    out << buf;
    out << "method   ms/update   GFLOP/update   GFLOP/s   of GEMM roofline: wall, CPU time (medians of " << kRounds
        << " interleaved rounds)\n";
    for (const auto& m : methods) {
      std::snprintf(buf, sizeof buf, "%-8s %9.3f   %12.3f   %7.1f   %6.1f %%, %5.1f %%\n", m.name, m.update_ms, m.gflop,
                    m.gflops, 100 * m.ratio, 100 * m.cpu_ratio);
      out << buf;
    }
    if (bf16) {
      out << "fp32, same rounds:\n";
      for (std::size_t i = 0; i < methods32.size(); ++i) {
        const auto& m = methods32[i];
        std::snprintf(buf, sizeof buf, "%-8s %9.3f   %12.3f   %7.1f   %6.1f %%, %5.1f %%   bf16 speed-up %.2fx (CPU time)\n",
                      m.name, m.update_ms, m.gflop, m.gflops, 100 * m.ratio, 100 * m.cpu_ratio, speedups[i]);
        out << buf;
      }
      std::snprintf(buf, sizeof buf, "GEMM 512x512 * 512x256 fp32 (%s, same threads): %.1f GFLOP/s\n",
                    rl::gemm_kernel_name(rl::GemmPrecision::fp32), gemm32_gflops);
      out << buf;
    }
    std::snprintf(buf, sizeof buf,
                  "GEMM 512x512 * 512x256 %s (%s, same threads): %.1f GFLOP/s\nactor inference (batch 1): %.2f us\n"
                  "env steps/s (random policy, one thread): %.0f  (%.0fx real time at %.2f s per step)\n",
                  precision, kernel, gemm_gflops, infer_us, env_sps, realtime,
                  cfg.task.step_duration);
    out << buf;
  }
  return 0;
}

}  // namespace huauv
