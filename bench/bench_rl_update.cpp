// Agent update cost at the paper's size (3 x 512 networks, batch 256, obs 26, act 3), the
// underlying float GEMM rate, and batch-1 actor inference latency.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"  // GCC 12 false positive in Eigen AVX-512

#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <vector>

#include "common/rng.hpp"
#include "rl/adam.hpp"
#include "rl/agent.hpp"
#include "rl/flops.hpp"
#include "rl/gemm.hpp"
#include "rl/sac.hpp"

namespace {

using huauv::Method;
using huauv::Rng;
constexpr int kObs = 26, kAct = 3;

std::unique_ptr<huauv::rl::Agent> filled_agent(Method m, const huauv::AgentParams& p) {
  auto agent = huauv::rl::make_agent(m, p, kObs, kAct, 1);
  Rng rng(7);
  std::vector<float> s(kObs), a(kAct), s2(kObs);
  for (int i = 0; i < 4096; ++i) {
    for (auto& x : s) x = static_cast<float>(rng.uniform(-1, 1));
    for (auto& x : a) x = static_cast<float>(rng.uniform(-1, 1));
    for (auto& x : s2) x = static_cast<float>(rng.uniform(-1, 1));
    agent->store(s.data(), a.data(), static_cast<float>(rng.uniform(-1, 1)), s2.data(), rng.uniform() < 0.05);
  }
  return agent;
}

void BM_Update(benchmark::State& state, Method m) {
  const huauv::AgentParams p;  // paper preset: 3 x 512, batch 256
  auto agent = filled_agent(m, p);
  for (int i = 0; i < 3; ++i) agent->update();  // warm caches and page in the buffers
  for (auto _ : state) {
    auto st = agent->update();
    benchmark::DoNotOptimize(st);
  }
  const double flops = huauv::rl::update_flops(m, p, kObs, kAct);
  state.counters["GFLOP/s"] = benchmark::Counter(flops * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["GFLOP/update"] = flops * 1e-9;
}
BENCHMARK_CAPTURE(BM_Update, ddpg, Method::ddpg)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Update, sac, Method::sac)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Update, td3, Method::td3)->Unit(benchmark::kMillisecond);

// The stages of one SAC update at the paper's size, each timed on its own, so their GFLOP/s
// can be set against BM_Gemm's (where the update loses against the roofline) and the
// element-wise stages' GB/s against memory speed. Each stage is repeated on fixed inputs.
enum class SacStage { targets, critic_loss, critic_adam, actor_loss, actor_adam, polyak };

void BM_SacStage(benchmark::State& state, SacStage stage) {
  using huauv::rl::Adam;
  const huauv::AgentParams p;
  const int n = p.batch_size;
  Rng rng(7);
  huauv::rl::SacLearner<float> L(p, kObs, kAct, n, rng);
  std::vector<float> s(kObs * n), s2(kObs * n), a(kAct * n), r(n), done(n, 0.0f), y(n), eps(kAct * n),
      eps2(kAct * n);
  for (auto* v : {&s, &s2, &a, &r, &eps, &eps2})
    for (auto& x : *v) x = static_cast<float>(rng.uniform(-1, 1));
  Adam<float> critic_opt({{L.q1.params(), L.q1.grads(), L.q1.num_params()}, {L.q2.params(), L.q2.grads(), L.q2.num_params()}},
                         p.critic_lr, p.grad_clip);
  Adam<float> actor_opt({{L.actor.params(), L.actor.grads(), L.actor.num_params()}}, p.actor_lr, p.grad_clip);
  L.targets(s2.data(), eps2.data(), r.data(), done.data(), n, 0.2f, 0.99f, y.data());
  auto run = [&] {
    switch (stage) {
      case SacStage::targets: L.targets(s2.data(), eps2.data(), r.data(), done.data(), n, 0.2f, 0.99f, y.data()); break;
      case SacStage::critic_loss: L.critic_loss(s.data(), a.data(), y.data(), n, huauv::rl::LossKind::mse); break;
      case SacStage::critic_adam: critic_opt.step(); break;
      case SacStage::actor_loss: L.actor_loss(s.data(), eps.data(), n, 0.2f); break;
      case SacStage::actor_adam: actor_opt.step(); break;
      case SacStage::polyak:
        huauv::rl::polyak_update(L.q1_target.params(), L.q1.params(), L.q1.num_params(), 0.005);
        huauv::rl::polyak_update(L.q2_target.params(), L.q2.params(), L.q2.num_params(), 0.005);
        break;
    }
  };
  for (int i = 0; i < 3; ++i) run();
  for (auto _ : state) {
    run();
    benchmark::ClobberMemory();
  }
  const auto f = huauv::rl::update_stage_flops(Method::sac, p, kObs, kAct);
  const double critic_params = static_cast<double>(L.q1.num_params() + L.q2.num_params());
  // Bytes streamed: Adam reads parameter, gradient and both moments and writes three back;
  // Polyak reads two arrays and writes one.
  double flop = 0, bytes = 0;
  switch (stage) {
    case SacStage::targets: flop = f.targets; break;
    case SacStage::critic_loss: flop = f.critic; break;
    case SacStage::actor_loss: flop = f.actor; break;
    case SacStage::critic_adam: bytes = 28.0 * critic_params; break;
    case SacStage::actor_adam: bytes = 28.0 * static_cast<double>(L.actor.num_params()); break;
    case SacStage::polyak: bytes = 12.0 * critic_params; break;
  }
  if (flop > 0)
    state.counters["GFLOP/s"] = benchmark::Counter(flop * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
  else
    state.counters["GB/s"] = benchmark::Counter(bytes * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK_CAPTURE(BM_SacStage, targets, SacStage::targets)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SacStage, critic_loss, SacStage::critic_loss)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SacStage, critic_adam, SacStage::critic_adam)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SacStage, actor_loss, SacStage::actor_loss)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SacStage, actor_adam, SacStage::actor_adam)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SacStage, polyak, SacStage::polyak)->Unit(benchmark::kMillisecond);

// Adam and Polyak over n parameters on 1 or 2 threads (the agent's pool, GemmScratch::pool_ptr):
// whether sharing them pays at a size. Below their thresholds (2 x Adam's kMinPieces pieces of
// 1024, 2 x 32768 for Polyak) both run on one thread. Wall time: the point is the second thread.
enum class Pass { polyak, adam };

void BM_Pass(benchmark::State& state, Pass pass) {
  const auto n = static_cast<std::size_t>(state.range(0));
  huauv::rl::GemmScratch scratch;
  scratch.set_threads(static_cast<int>(state.range(1)));
  std::vector<float, Eigen::aligned_allocator<float>> a(n, 0.5f), b(n, 0.25f), grad(n, 1e-3f);
  huauv::rl::Adam<float> opt({{a.data(), grad.data(), n}}, 1e-3);
  auto run = [&] {
    if (pass == Pass::polyak)
      huauv::rl::polyak_update(a.data(), b.data(), n, 0.005, scratch.pool_ptr());
    else
      opt.step(scratch.pool_ptr());
  };
  for (int i = 0; i < 3; ++i) run();
  for (auto _ : state) {
    run();
    benchmark::ClobberMemory();
  }
  state.counters["Melem/s"] = benchmark::Counter(static_cast<double>(n) * 1e-6, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK_CAPTURE(BM_Pass, polyak, Pass::polyak)->ArgsProduct({{16384, 65536, 262144, 1 << 20}, {1, 2}})->UseRealTime();
BENCHMARK_CAPTURE(BM_Pass, adam, Pass::adam)->ArgsProduct({{16384, 65536, 262144, 1 << 20}, {1, 2}})->UseRealTime();

// C[512 x 256] = A[512 x 512] B[512 x 256]: the hidden-layer forward product.
void BM_Gemm(benchmark::State& state) {
  const int m = 512, k = 512, n = 256;
  Eigen::MatrixXf A = Eigen::MatrixXf::Random(m, k), B = Eigen::MatrixXf::Random(k, n), C(m, n);
  huauv::rl::GemmScratch scratch;
  for (auto _ : state) {
    huauv::rl::gemm(huauv::rl::Op::N, huauv::rl::Op::N, m, n, k, A.data(), m, B.data(), k, C.data(), m, false, scratch);
    benchmark::DoNotOptimize(C.data());
    benchmark::ClobberMemory();
  }
  state.counters["GFLOP/s"] = benchmark::Counter(2.0 * m * n * k * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
  state.SetLabel(huauv::rl::gemm_uses_avx512() ? "avx512 kernel" : "eigen");
}
BENCHMARK(BM_Gemm)->Unit(benchmark::kMicrosecond);

// The same product through Eigen, for reference.
void BM_GemmEigen(benchmark::State& state) {
  const int m = 512, k = 512, n = 256;
  Eigen::MatrixXf A = Eigen::MatrixXf::Random(m, k), B = Eigen::MatrixXf::Random(k, n), C(m, n);
  for (auto _ : state) {
    C.noalias() = A * B;
    benchmark::DoNotOptimize(C.data());
    benchmark::ClobberMemory();
  }
  state.counters["GFLOP/s"] = benchmark::Counter(2.0 * m * n * k * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_GemmEigen)->Unit(benchmark::kMicrosecond);

void BM_ActorInference(benchmark::State& state, Method m) {
  const huauv::AgentParams p;
  auto agent = huauv::rl::make_agent(m, p, kObs, kAct, 1);
  std::vector<float> obs(kObs, 0.1f), act(kAct);
  for (auto _ : state) {
    agent->act(obs.data(), act.data(), false);
    benchmark::DoNotOptimize(act.data());
  }
}
BENCHMARK_CAPTURE(BM_ActorInference, ddpg, Method::ddpg)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ActorInference, sac, Method::sac)->Unit(benchmark::kMicrosecond);

}  // namespace
