// Gradient checks (double precision, central differences) of every agent loss with respect to
// the parameters it trains, plus the targets and the SAC log-probability against independent
// formulas.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"  // GCC 12 false positive in Eigen AVX-512

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <vector>

#include "common/rng.hpp"
#include "rl/ddpg.hpp"
#include "rl/sac.hpp"
#include "rl/td3.hpp"

using namespace huauv;
using namespace huauv::rl;

namespace {

constexpr int kObs = 4, kAct = 2, kN = 6;

AgentParams small_params() {
  AgentParams p;
  p.actor_hidden = {8, 8};
  p.critic_hidden = {8, 8};
  p.batch_size = kN;
  return p;
}

// See test_rl_numerics.cpp: h = 1e-6 in double, relative 1e-5 with an absolute floor of 1e-9.
double grad_error(double analytic, double numeric) {
  return std::abs(analytic - numeric) / std::max(std::abs(analytic) + std::abs(numeric), 1e-4);
}

void check_gradient(Mlp<double>& net, const std::function<double()>& loss, const std::string& what) {
  loss();  // writes the analytic gradients
  const std::vector<double> g(net.grads(), net.grads() + net.num_params());
  double worst = 0, gnorm = 0;
  std::size_t worst_i = 0;
  const double h = 1e-6;
  for (std::size_t i = 0; i < net.num_params(); ++i) {
    double& t = net.params()[i];
    const double t0 = t;
    t = t0 + h;
    const double lp = loss();
    t = t0 - h;
    const double lm = loss();
    t = t0;
    const double e = grad_error(g[i], (lp - lm) / (2 * h));
    gnorm += g[i] * g[i];
    if (e > worst) {
      worst = e;
      worst_i = i;
    }
  }
  EXPECT_LT(worst, 1e-5) << what << ": worst relative error at parameter " << worst_i << " of " << net.num_params();
  EXPECT_GT(std::sqrt(gnorm), 1e-3) << what << ": gradient is (nearly) zero, the check would be vacuous";
}

struct Data {
  std::vector<double> s, a, s2, r, done, y, eps, eps2;
  explicit Data(std::uint64_t seed) {
    Rng rng(seed);
    auto fill = [&](std::vector<double>& v, std::size_t n, double lo, double hi) {
      v.resize(n);
      for (auto& x : v) x = rng.uniform(lo, hi);
    };
    fill(s, kObs * kN, -1.5, 1.5);
    fill(a, kAct * kN, -1, 1);
    fill(s2, kObs * kN, -1.5, 1.5);
    fill(r, kN, -1, 1);
    done.assign(kN, 0.0);
    done[2] = 1.0;
    // |Q - y| straddles the Huber threshold 1 (Q ~ 0.1 at init).
    fill(y, kN, -2.2, 2.2);
    eps.resize(kAct * kN);
    eps2.resize(kAct * kN);
    for (auto& e : eps) e = rng.normal();
    for (auto& e : eps2) e = rng.normal();
  }
};

// Forward one network on n columns in a scratch workspace.
std::vector<double> run(const Mlp<double>& net, const std::vector<double>& x, int n) {
  MlpWorkspace<double> ws(net, n);
  std::copy(x.begin(), x.end(), ws.input());
  net.forward(ws, n);
  return {ws.output(), ws.output() + static_cast<std::size_t>(net.out_dim()) * n};
}
std::vector<double> concat(const std::vector<double>& s, const std::vector<double>& a, int n) {
  std::vector<double> x;
  for (int j = 0; j < n; ++j) {
    x.insert(x.end(), s.begin() + j * kObs, s.begin() + (j + 1) * kObs);
    x.insert(x.end(), a.begin() + j * kAct, a.begin() + (j + 1) * kAct);
  }
  return x;
}

// Perturb the targets away from the online networks, so the target computations are tested
// with different weights.
void jitter(Mlp<double>& net, std::uint64_t seed) {
  Rng rng(seed);
  for (std::size_t i = 0; i < net.num_params(); ++i) net.params()[i] += 0.05 * rng.normal();
}

// --------------------------------------------------------------------------------- DDPG

TEST(DdpgGradient, CriticHuberAndMse) {
  Rng init(1);
  DdpgLearner<double> L(small_params(), kObs, kAct, kN, init);
  const Data d(2);
  for (LossKind kind : {LossKind::huber, LossKind::mse}) {
    check_gradient(L.critic, [&] { return L.critic_loss(d.s.data(), d.a.data(), d.y.data(), kN, kind); },
                   kind == LossKind::huber ? "DDPG critic (Huber)" : "DDPG critic (MSE)");
  }
  // The Huber value itself: mean of d^2/2 (|d| <= 1) or |d| - 1/2.
  const auto q = run(L.critic, concat(d.s, d.a, kN), kN);
  double want = 0, want_mse = 0;
  int big = 0;
  for (int j = 0; j < kN; ++j) {
    const double e = q[j] - d.y[j];
    want += std::abs(e) <= 1 ? 0.5 * e * e : std::abs(e) - 0.5;
    want_mse += e * e;
    big += std::abs(e) > 1;
  }
  EXPECT_GT(big, 0);
  EXPECT_LT(big, kN);  // both branches exercised
  EXPECT_NEAR(L.critic_loss(d.s.data(), d.a.data(), d.y.data(), kN, LossKind::huber), want / kN, 1e-14);
  EXPECT_NEAR(L.critic_loss(d.s.data(), d.a.data(), d.y.data(), kN, LossKind::mse), want_mse / kN, 1e-14);
}

TEST(DdpgGradient, ActorThroughCritic) {
  Rng init(3);
  DdpgLearner<double> L(small_params(), kObs, kAct, kN, init);
  const Data d(4);
  check_gradient(L.actor, [&] { return L.actor_loss(d.s.data(), kN); }, "DDPG actor");
  // J = -mean Q(s, mu(s))
  const auto mu = run(L.actor, d.s, kN);
  const auto q = run(L.critic, concat(d.s, mu, kN), kN);
  double want = 0;
  for (double v : q) want -= v / kN;
  EXPECT_NEAR(L.actor_loss(d.s.data(), kN), want, 1e-14);
}

TEST(DdpgTargets, BellmanBackupWithTerminalCut) {
  Rng init(5);
  DdpgLearner<double> L(small_params(), kObs, kAct, kN, init);
  jitter(L.actor_target, 6);
  jitter(L.critic_target, 7);
  const Data d(8);
  std::vector<double> y(kN);
  L.targets(d.s2.data(), d.r.data(), d.done.data(), kN, 0.9, y.data());
  const auto q = run(L.critic_target, concat(d.s2, run(L.actor_target, d.s2, kN), kN), kN);
  for (int j = 0; j < kN; ++j) EXPECT_NEAR(y[j], d.r[j] + 0.9 * (1 - d.done[j]) * q[j], 1e-14);
  EXPECT_EQ(y[2], d.r[2]);
}

// ---------------------------------------------------------------------------------- SAC

TEST(SacGradient, TwinCriticLoss) {
  Rng init(11);
  SacLearner<double> L(small_params(), kObs, kAct, kN, init);
  const Data d(12);
  // MSE (docs/model.md §6) and Huber (agent.critic_loss: huber, configs/agents/sac_results.yaml).
  for (LossKind kind : {LossKind::mse, LossKind::huber}) {
    auto loss = [&] { return L.critic_loss(d.s.data(), d.a.data(), d.y.data(), kN, kind); };
    check_gradient(L.q1, loss, kind == LossKind::huber ? "SAC Q1 (Huber)" : "SAC Q1");
    check_gradient(L.q2, loss, kind == LossKind::huber ? "SAC Q2 (Huber)" : "SAC Q2");
  }
}

TEST(SacGradient, ActorLossThroughSampleLogProbAndTanh) {
  Rng init(13);
  SacLearner<double> L(small_params(), kObs, kAct, kN, init);
  const Data d(14);
  const double alpha = 0.37;
  // Larger policy outputs so the tanh saturation and the correction term matter.
  for (int k = 0; k < 2 * kAct; ++k) L.actor.bias(L.actor.num_layers() - 1)[k] += k < kAct ? 0.8 : 0.3;
  check_gradient(L.actor, [&] { return L.actor_loss(d.s.data(), d.eps.data(), kN, alpha); }, "SAC actor");
  // With the log-std of action 0 pushed above the clamp (2): its gradient vanishes there and
  // the check still holds.
  L.actor.bias(L.actor.num_layers() - 1)[kAct] = 30.0;
  check_gradient(L.actor, [&] { return L.actor_loss(d.s.data(), d.eps.data(), kN, alpha); }, "SAC actor (clamped)");
}

// The actor loss uses the min over both critics: check the picked critic per sample matters by
// making Q2 lower on some samples and higher on others.
TEST(SacGradient, ActorLossUsesMinOfTwinCritics) {
  Rng init(15);
  SacLearner<double> L(small_params(), kObs, kAct, kN, init);
  const Data d(16);
  std::vector<double> a(kAct * kN), lp(kN);
  L.sample(d.s.data(), d.eps.data(), kN, a.data(), lp.data());
  const auto x = concat(d.s, a, kN);
  {
    // Shift Q1's output bias by the median of Q1 - Q2, so each critic is the min for ~half.
    const auto q1 = run(L.q1, x, kN), q2 = run(L.q2, x, kN);
    std::vector<double> diff(kN);
    for (int j = 0; j < kN; ++j) diff[j] = q1[j] - q2[j];
    std::sort(diff.begin(), diff.end());
    L.q1.bias(L.q1.num_layers() - 1)[0] -= 0.5 * (diff[kN / 2 - 1] + diff[kN / 2]);
  }
  const auto q1 = run(L.q1, x, kN), q2 = run(L.q2, x, kN);
  int first = 0;
  double want = 0;
  for (int j = 0; j < kN; ++j) {
    want += (0.2 * lp[j] - std::min(q1[j], q2[j])) / kN;
    first += q1[j] <= q2[j];
  }
  EXPECT_NEAR(L.actor_loss(d.s.data(), d.eps.data(), kN, 0.2), want, 1e-13);
  // Both critics are picked by some sample in this draw (so both gradient paths are live).
  EXPECT_GT(first, 0);
  EXPECT_LT(first, kN);
  check_gradient(L.actor, [&] { return L.actor_loss(d.s.data(), d.eps.data(), kN, 0.2); }, "SAC actor (min)");
}

// log pi(a|s) = sum_k log N(u_k; mean_k, std_k) - log(1 - tanh(u_k)^2), evaluated directly.
TEST(SacPolicy, LogProbMatchesDirectFormula) {
  Rng init(17);
  SacLearner<double> L(small_params(), kObs, kAct, kN, init);
  const Data d(18);
  std::vector<double> a(kAct * kN), lp(kN);
  L.sample(d.s.data(), d.eps.data(), kN, a.data(), lp.data());
  const auto out = run(L.actor, d.s, kN);
  for (int j = 0; j < kN; ++j) {
    double want = 0;
    for (int k = 0; k < kAct; ++k) {
      const double mean = out[j * 2 * kAct + k];
      const double ls = std::clamp(out[j * 2 * kAct + kAct + k], -20.0, 2.0), sd = std::exp(ls);
      const double u = mean + sd * d.eps[j * kAct + k];
      EXPECT_NEAR(a[j * kAct + k], std::tanh(u), 1e-15);
      want += -0.5 * std::pow((u - mean) / sd, 2) - std::log(sd) - 0.5 * std::log(2 * std::numbers::pi) -
              std::log(1 - std::tanh(u) * std::tanh(u));
    }
    EXPECT_NEAR(lp[j], want, 1e-10);
  }
  // Deterministic action = tanh(mean).
  double det[kAct];
  L.act(d.s.data(), nullptr, det);
  for (int k = 0; k < kAct; ++k) EXPECT_NEAR(det[k], std::tanh(out[k]), 1e-15);
}

TEST(SacGradient, TemperatureLoss) {
  const double mean_logp = 1.3, target = -3.0;
  double g = 0;
  auto J = [&](double la) { return SacLearner<double>::alpha_loss(la, mean_logp, target, nullptr); };
  SacLearner<double>::alpha_loss(std::log(0.2), mean_logp, target, &g);
  const double h = 1e-6, la = std::log(0.2);
  EXPECT_LT(grad_error(g, (J(la + h) - J(la - h)) / (2 * h)), 1e-8);
  // The entropy estimate -mean_logp = -1.3 exceeds the target -3, so alpha must fall:
  // dJ/dlog_alpha = -(1.3 + (-3)) = 1.7 > 0 and gradient descent lowers log_alpha.
  EXPECT_NEAR(g, 1.7, 1e-15);
}

TEST(SacTargets, SoftBellmanBackup) {
  Rng init(19);
  SacLearner<double> L(small_params(), kObs, kAct, kN, init);
  jitter(L.q1_target, 20);
  jitter(L.q2_target, 21);
  const Data d(22);
  const double alpha = 0.3, gamma = 0.95;
  std::vector<double> y(kN), a2(kAct * kN), lp2(kN);
  L.sample(d.s2.data(), d.eps2.data(), kN, a2.data(), lp2.data());
  L.targets(d.s2.data(), d.eps2.data(), d.r.data(), d.done.data(), kN, alpha, gamma, y.data());
  const auto x = concat(d.s2, a2, kN);
  const auto t1 = run(L.q1_target, x, kN), t2 = run(L.q2_target, x, kN);
  for (int j = 0; j < kN; ++j)
    EXPECT_NEAR(y[j], d.r[j] + gamma * (1 - d.done[j]) * (std::min(t1[j], t2[j]) - alpha * lp2[j]), 1e-13);
}

// ---------------------------------------------------------------------------------- TD3

TEST(Td3Gradient, TwinCriticLoss) {
  Rng init(31);
  Td3Learner<double> L(small_params(), kObs, kAct, kN, init);
  const Data d(32);
  for (LossKind kind : {LossKind::mse, LossKind::huber}) {
    auto loss = [&] { return L.critic_loss(d.s.data(), d.a.data(), d.y.data(), kN, kind); };
    check_gradient(L.q1, loss, "TD3 Q1");
    check_gradient(L.q2, loss, "TD3 Q2");
  }
}

TEST(Td3Gradient, ActorThroughFirstCritic) {
  Rng init(33);
  Td3Learner<double> L(small_params(), kObs, kAct, kN, init);
  const Data d(34);
  check_gradient(L.actor, [&] { return L.actor_loss(d.s.data(), kN); }, "TD3 actor");
  // Q2 plays no part: changing it leaves the loss unchanged.
  const double before = L.actor_loss(d.s.data(), kN);
  jitter(L.q2, 35);
  EXPECT_EQ(L.actor_loss(d.s.data(), kN), before);
}

TEST(Td3Targets, SmoothedClippedDoubleQ) {
  Rng init(36);
  Td3Learner<double> L(small_params(), kObs, kAct, kN, init);
  jitter(L.actor_target, 37);
  jitter(L.q1_target, 38);
  jitter(L.q2_target, 39);
  const Data d(40);
  std::vector<double> noise(kAct * kN), y(kN);
  for (int i = 0; i < kAct * kN; ++i) noise[i] = i % 3 == 0 ? 5.0 : (i % 3 == 1 ? -0.1 : 0.2);
  L.targets(d.s2.data(), noise.data(), d.r.data(), d.done.data(), kN, 0.99, y.data());
  auto a2 = run(L.actor_target, d.s2, kN);
  for (int i = 0; i < kAct * kN; ++i) a2[i] = std::clamp(a2[i] + noise[i], -1.0, 1.0);
  const auto x = concat(d.s2, a2, kN);
  const auto t1 = run(L.q1_target, x, kN), t2 = run(L.q2_target, x, kN);
  for (int j = 0; j < kN; ++j)
    EXPECT_NEAR(y[j], d.r[j] + 0.99 * (1 - d.done[j]) * std::min(t1[j], t2[j]), 1e-13);
}

}  // namespace

// agent.critic_loss left unset keeps each method's paper loss (docs/model.md §6: DDPG Huber in the
// authors' code, SAC MSE); an explicit value applies to every method.
TEST(CriticLoss, AutoIsPerMethodAndAnExplicitValueWins) {
  AgentParams p;
  EXPECT_EQ(resolve_critic_loss(p, Method::ddpg), LossKind::huber);
  EXPECT_EQ(resolve_critic_loss(p, Method::sac), LossKind::mse);
  EXPECT_EQ(resolve_critic_loss(p, Method::td3), LossKind::mse);
  p.critic_loss = CriticLoss::huber;
  EXPECT_EQ(resolve_critic_loss(p, Method::sac), LossKind::huber);
  p.critic_loss = CriticLoss::mse;
  EXPECT_EQ(resolve_critic_loss(p, Method::ddpg), LossKind::mse);
}
