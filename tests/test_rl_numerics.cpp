// Building blocks of the RL library against derivable numbers: GEMM vs Eigen, MLP backward vs
// central finite differences (double), Adam's closed-form first step, clipping, Polyak, replay
// ring and sampling statistics, OU stationary variance, FLOP counts.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"  // GCC 12 false positive in Eigen AVX-512

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <functional>
#include <vector>

#include "common/rng.hpp"
#include "rl_test_util.hpp"
#include "rl/adam.hpp"
#include "rl/flops.hpp"
#include "rl/gemm.hpp"
#include "rl/mlp.hpp"
#include "rl/noise.hpp"
#include "rl/replay.hpp"

using namespace huauv;
using namespace huauv::rl;

namespace {

// ---------------------------------------------------------------------------------------
// GEMM
// ---------------------------------------------------------------------------------------

using test::random_matrix;

// C = op(A) op(B) (+ C) against Eigen in double, over shapes that hit every edge of the
// blocking (m, n, k around the 32 x 12 tile, the 256 k-block, small-m and GEMV paths) and
// leading dimensions larger than the row counts.
TEST(Gemm, MatchesEigenOnAllShapesAndTransposes) {
  Rng rng(1);
  GemmScratch scratch;
  const int ms[] = {1, 2, 3, 6, 16, 17, 31, 32, 33, 64, 100, 300, 520};
  const int ns[] = {1, 2, 5, 11, 12, 13, 29, 64, 256, 530};
  const int ks[] = {1, 3, 16, 17, 29, 256, 257, 600};
  int cases = 0;
  for (int trial = 0; trial < 160; ++trial) {
    const int m = ms[rng.below(std::size(ms))], n = ns[rng.below(std::size(ns))], k = ks[rng.below(std::size(ks))];
    const Op ta = rng.uniform() < 0.5 ? Op::N : Op::T, tb = rng.uniform() < 0.5 ? Op::N : Op::T;
    const bool acc = rng.uniform() < 0.3;
    const int pad = static_cast<int>(rng.below(3));
    Eigen::MatrixXf A = ta == Op::N ? random_matrix(rng, m + pad, k) : random_matrix(rng, k + pad, m);
    Eigen::MatrixXf B = tb == Op::N ? random_matrix(rng, k + pad, n) : random_matrix(rng, n + pad, k);
    Eigen::MatrixXf C = random_matrix(rng, m + pad, n);
    Eigen::MatrixXd opA = (ta == Op::N ? Eigen::MatrixXf(A.topRows(m)) : Eigen::MatrixXf(A.topRows(k).transpose())).cast<double>();
    Eigen::MatrixXd opB = (tb == Op::N ? Eigen::MatrixXf(B.topRows(k)) : Eigen::MatrixXf(B.topRows(n).transpose())).cast<double>();
    Eigen::MatrixXd want = opA * opB;
    if (acc) want += C.topRows(m).cast<double>();
    Eigen::MatrixXf below = C.bottomRows(pad);
    gemm(ta, tb, m, n, k, A.data(), static_cast<int>(A.rows()), B.data(), static_cast<int>(B.rows()), C.data(),
         static_cast<int>(C.rows()), acc, scratch);
    // float accumulation of k products of magnitude <= 1: error ~ k * 2^-24 relative to sqrt(k)
    const double tol = 1e-5 * std::max(1, k);
    const double err = (C.topRows(m).cast<double>() - want).cwiseAbs().maxCoeff();
    ASSERT_LT(err, tol) << "m=" << m << " n=" << n << " k=" << k << " ta=" << int(ta) << " tb=" << int(tb) << " acc=" << acc;
    ASSERT_EQ(C.bottomRows(pad), below) << "wrote outside the m rows (ldc padding)";
    ++cases;
  }
  EXPECT_EQ(cases, 160);
}

TEST(Gemm, IsDeterministic) {
  Rng rng(2);
  GemmScratch s1, s2;
  Eigen::MatrixXf A = random_matrix(rng, 512, 300), B = random_matrix(rng, 300, 256), C1(512, 256), C2(512, 256);
  gemm(Op::N, Op::N, 512, 256, 300, A.data(), 512, B.data(), 300, C1.data(), 512, false, s1);
  gemm(Op::N, Op::N, 512, 256, 300, A.data(), 512, B.data(), 300, C2.data(), 512, false, s2);
  EXPECT_EQ(C1, C2);
}

// ---------------------------------------------------------------------------------------
// MLP gradient checks (double, central differences)
// ---------------------------------------------------------------------------------------

// Central differences with h = 1e-6 in double: truncation error ~ h^2 |f'''| ~ 1e-12 and
// rounding ~ 1e-16 |L| / h ~ 1e-10, so analytic and numeric agree to a relative 1e-5 except for
// gradients below ~1e-5, where the absolute floor 1e-4 * 1e-5 = 1e-9 (still 10x the rounding
// noise) applies.
double grad_error(double analytic, double numeric) {
  return std::abs(analytic - numeric) / std::max(std::abs(analytic) + std::abs(numeric), 1e-4);
}

// Checks dL/dtheta for every entry of theta[0..n) against central differences of loss().
void check_gradient(double* theta, const double* grad, std::size_t n, const std::function<double()>& loss,
                    const std::string& what, double tol = 1e-5) {
  const double h = 1e-6;
  double worst = 0;
  std::size_t worst_i = 0;
  std::vector<double> g(grad, grad + n);  // loss() may overwrite the analytic gradients
  for (std::size_t i = 0; i < n; ++i) {
    const double t = theta[i];
    theta[i] = t + h;
    const double lp = loss();
    theta[i] = t - h;
    const double lm = loss();
    theta[i] = t;
    const double e = grad_error(g[i], (lp - lm) / (2 * h));
    if (e > worst) {
      worst = e;
      worst_i = i;
    }
  }
  EXPECT_LT(worst, tol) << what << ": worst relative error at parameter " << worst_i << " of " << n;
}

struct MlpCase {
  std::vector<int> sizes;
  Activation hidden, output;
  const char* name;
};

// L = sum_ij c_ij y_ij (so dL/dy = c) for a random input batch; checks parameter gradients and
// input gradients.
void check_mlp(const MlpCase& c, std::uint64_t seed) {
  Rng rng(seed);
  Mlp<double> net(c.sizes, c.hidden, c.output);
  net.init(rng);
  const int n = 5;
  MlpWorkspace<double> ws(net, n);
  Eigen::MatrixXd x(net.in_dim(), n), cw(net.out_dim(), n);
  for (int i = 0; i < x.size(); ++i) x.data()[i] = rng.uniform(-2, 2);
  for (int i = 0; i < cw.size(); ++i) cw.data()[i] = rng.uniform(-1, 1);
  auto loss = [&]() {
    ws.input(n) = x;
    net.forward(ws, n);
    return (ws.output(n).array() * cw.array()).sum();
  };
  loss();
  ws.grad_output(n) = cw;
  net.backward(ws, n, true, false, 0, net.in_dim());
  std::vector<double> g(net.grads(), net.grads() + net.num_params());
  Eigen::MatrixXd gx = ws.grad_input(n);
  check_gradient(net.params(), g.data(), net.num_params(), loss, std::string(c.name) + " parameters");
  check_gradient(x.data(), gx.data(), static_cast<std::size_t>(x.size()), loss, std::string(c.name) + " input");
}

TEST(MlpGradient, LinearLayer) { check_mlp({{4, 3}, Activation::relu, Activation::identity, "linear"}, 1); }
TEST(MlpGradient, ReluLayer) { check_mlp({{4, 6}, Activation::relu, Activation::relu, "relu"}, 2); }
TEST(MlpGradient, TanhLayer) { check_mlp({{4, 6}, Activation::relu, Activation::tanh, "tanh"}, 3); }
TEST(MlpGradient, FullReluTanhNetwork) {
  check_mlp({{5, 16, 12, 9, 3}, Activation::relu, Activation::tanh, "relu mlp"}, 4);
}
TEST(MlpGradient, TanhHiddenNetwork) { check_mlp({{3, 8, 8, 2}, Activation::tanh, Activation::identity, "tanh mlp"}, 5); }

TEST(MlpGradient, AccumulateAddsAndPartialInputRows) {
  Rng rng(6);
  Mlp<double> net({4, 5, 2}, Activation::relu, Activation::identity);
  net.init(rng);
  MlpWorkspace<double> ws(net, 3);
  for (int i = 0; i < 12; ++i) ws.input()[i] = rng.uniform(-1, 1);
  net.forward(ws, 3);
  ws.grad_output(3).setOnes();
  net.backward(ws, 3, true, false, 0, 4);
  std::vector<double> g1(net.grads(), net.grads() + net.num_params());
  Eigen::MatrixXd gx = ws.grad_input(3);
  net.forward(ws, 3);
  ws.grad_output(3).setOnes();
  net.backward(ws, 3, true, /*accumulate=*/true, 2, 4);
  for (std::size_t i = 0; i < g1.size(); ++i) EXPECT_NEAR(net.grads()[i], 2 * g1[i], 1e-12);
  EXPECT_TRUE(ws.grad_input(3).bottomRows(2).isApprox(gx.bottomRows(2)));
}

TEST(Mlp, PytorchDefaultInitBounds) {
  Rng rng(7);
  Mlp<float> net({26, 512, 3}, Activation::relu, Activation::tanh);
  net.init(rng);
  const float b0 = 1.0f / std::sqrt(26.0f), b1 = 1.0f / std::sqrt(512.0f);
  EXPECT_LE(net.weight(0).cwiseAbs().maxCoeff(), b0);
  EXPECT_GT(net.weight(0).cwiseAbs().maxCoeff(), 0.95f * b0);
  EXPECT_LE(net.weight(1).cwiseAbs().maxCoeff(), b1);
  // U(-b, b) has variance b^2 / 3; 13312 samples give a relative standard error of ~1%.
  const double var = net.weight(0).array().square().mean();
  EXPECT_NEAR(var, b0 * b0 / 3.0, 0.05 * b0 * b0 / 3.0);
}

TEST(Mlp, FloatMatchesDoubleAndBatchColumnsAreIndependent) {
  Rng rng(8);
  Mlp<double> nd({26, 64, 64, 3}, Activation::relu, Activation::tanh);
  nd.init(rng);
  Mlp<float> nf(nd.sizes(), Activation::relu, Activation::tanh);
  for (std::size_t i = 0; i < nd.num_params(); ++i) nf.params()[i] = static_cast<float>(nd.params()[i]);
  MlpWorkspace<double> wd(nd, 40);
  MlpWorkspace<float> wf(nf, 40), w1(nf, 1);
  for (int i = 0; i < 26 * 40; ++i) wf.input()[i] = static_cast<float>(wd.input()[i] = rng.uniform(-1, 1));
  nd.forward(wd, 40);
  nf.forward(wf, 40);
  EXPECT_LT((wf.output(40).cast<double>() - wd.output(40)).cwiseAbs().maxCoeff(), 1e-5);
  std::copy_n(wf.input() + 26 * 17, 26, w1.input());  // column 17 alone (GEMV path)
  nf.forward(w1, 1);
  EXPECT_LT((w1.output(1) - wf.output(40).col(17)).cwiseAbs().maxCoeff(), 1e-6);
}

// ---------------------------------------------------------------------------------------
// Adam, clipping, Polyak
// ---------------------------------------------------------------------------------------

// L = 1/2 sum_i a_i (theta_i - c_i)^2, g = a (theta - c). The first Adam step has m^ = g,
// v^ = g^2, so theta_1 = theta_0 - lr g / (|g| + eps) = theta_0 - lr sign(g) (1 - O(eps/|g|)).
TEST(Adam, FirstStepIsLrTimesSignOfGradient) {
  std::vector<double> theta = {1.0, -2.0, 0.5, 3.0}, grad(4);
  const std::vector<double> a = {1.0, 10.0, 0.01, 2.0}, c = {0.0, 1.0, 2.0, 3.5};
  Adam<double> opt({{theta.data(), grad.data(), 4}}, 0.1);
  for (int i = 0; i < 4; ++i) grad[i] = a[i] * (theta[i] - c[i]);
  const std::vector<double> t0 = theta, g0 = grad;
  opt.step();
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(theta[i], t0[i] - 0.1 * g0[i] / (std::abs(g0[i]) + 1e-8), 1e-15);
    // |lr g/(|g|+eps) - lr sign g| = lr eps / (|g| + eps) < lr eps / |g|
    EXPECT_NEAR(theta[i], t0[i] - 0.1 * (g0[i] > 0 ? 1 : -1), 0.1 * 1e-8 / std::abs(g0[i]) + 1e-13);
  }
  // Second step, closed form: m = b1(1-b1)g0 + (1-b1)g1 etc.
  for (int i = 0; i < 4; ++i) grad[i] = a[i] * (theta[i] - c[i]);
  const std::vector<double> t1 = theta, g1 = grad;
  opt.step();
  for (int i = 0; i < 4; ++i) {
    const double m = 0.9 * 0.1 * g0[i] + 0.1 * g1[i];
    const double v = 0.999 * 0.001 * g0[i] * g0[i] + 0.001 * g1[i] * g1[i];
    const double mh = m / (1 - 0.81), vh = v / (1 - 0.999 * 0.999);
    EXPECT_NEAR(theta[i], t1[i] - 0.1 * mh / (std::sqrt(vh) + 1e-8), 1e-12);
  }
  EXPECT_EQ(opt.step_count(), 2);
}

TEST(Adam, ConvergesOnQuadratic) {
  std::vector<float> theta = {5.0f, -3.0f}, grad(2);
  Adam<float> opt({{theta.data(), grad.data(), 2}}, 0.05);
  for (int t = 0; t < 2000; ++t) {
    grad[0] = 2 * (theta[0] - 1);
    grad[1] = 20 * (theta[1] + 2);
    opt.step();
  }
  EXPECT_NEAR(theta[0], 1.0f, 1e-2);
  EXPECT_NEAR(theta[1], -2.0f, 1e-2);
}

// With clipping the update uses g * clip / |g|: so the second moment after one step is
// (1 - b2) (g clip / |g|)^2, and the norm returned is the unclipped one.
TEST(Adam, ClippingScalesTheGlobalNorm) {
  std::vector<double> p1 = {0, 0}, p2 = {0}, g1 = {3, 0}, g2 = {4};  // global norm 5 over two blocks
  Adam<double> opt({{p1.data(), g1.data(), 2}, {p2.data(), g2.data(), 1}}, 0.1, /*clip=*/1.0);
  const double norm = opt.step();
  EXPECT_NEAR(norm, 5.0, 1e-12);
  const double coef = 1.0 / (5.0 + 1e-6);
  EXPECT_NEAR(opt.second_moment()[0], 0.001 * std::pow(3 * coef, 2), 1e-15);
  EXPECT_NEAR(opt.second_moment()[2], 0.001 * std::pow(4 * coef, 2), 1e-15);
  EXPECT_NEAR(opt.first_moment()[2], 0.1 * 4 * coef, 1e-15);
  // Below the threshold nothing is scaled.
  Adam<double> opt2({{p2.data(), g2.data(), 1}}, 0.1, /*clip=*/10.0);
  opt2.step();
  EXPECT_NEAR(opt2.first_moment()[0], 0.4, 1e-15);
}

TEST(Polyak, SoftUpdate) {
  std::vector<float> t = {1, 2, 3}, s = {11, 12, 13};
  polyak_update(t.data(), s.data(), 3, 0.1);
  EXPECT_FLOAT_EQ(t[0], 2.0f);
  EXPECT_FLOAT_EQ(t[2], 4.0f);
  polyak_update(t.data(), s.data(), 3, 1.0);
  EXPECT_EQ(t, s);
}

// ---------------------------------------------------------------------------------------
// Replay buffer
// ---------------------------------------------------------------------------------------

TEST(Replay, RingWrapsAround) {
  ReplayBuffer buf(5, 2, 1);
  for (int i = 0; i < 7; ++i) {
    const float s[2] = {float(i), float(-i)}, a[1] = {float(10 * i)}, s2[2] = {float(i + 1), 0};
    buf.push(s, a, float(i), s2, i % 2 == 0);
    EXPECT_EQ(buf.size(), std::min(i + 1, 5));
    EXPECT_EQ(buf.head(), (i + 1) % 5);
  }
  // Slots 0, 1 were overwritten by transitions 5, 6; slots 2..4 still hold 2..4.
  const int expect[5] = {5, 6, 2, 3, 4};
  for (int slot = 0; slot < 5; ++slot) {
    const int i = expect[slot];
    EXPECT_EQ(buf.reward(slot), float(i));
    EXPECT_EQ(buf.state(slot)[1], float(-i));
    EXPECT_EQ(buf.action(slot)[0], float(10 * i));
    EXPECT_EQ(buf.next_state(slot)[0], float(i + 1));
    EXPECT_EQ(buf.terminal(slot), i % 2 == 0);
  }
}

// Uniform sampling with replacement: each of K slots is drawn Binomial(N, 1/K) times; with
// N = 200000, K = 50 the mean is 4000 and the std sqrt(N p (1-p)) = 62.6. All counts lie within
// 5 sigma, and Pearson's chi^2 (49 dof, mean 49, std 9.9) stays below 49 + 5 * 9.9.
TEST(Replay, UniformSamplingFrequencies) {
  const int K = 50;
  ReplayBuffer buf(64, 1, 1);
  for (int i = 0; i < K; ++i) {
    const float s[1] = {float(i)}, a[1] = {0};
    buf.push(s, a, float(i), s, false);
  }
  Rng rng(11);
  ReplayBatch batch;
  batch.resize(1, 1, 1000);
  std::vector<int> count(K, 0);
  const int N = 200000;
  for (int b = 0; b < N / 1000; ++b) {
    buf.sample(rng, 1000, batch);
    for (int j = 0; j < 1000; ++j) {
      const int i = static_cast<int>(batch.r[j]);
      ASSERT_GE(i, 0);
      ASSERT_LT(i, K);
      ASSERT_EQ(batch.s(0, j), batch.r[j]);  // columns are whole transitions
      ++count[i];
    }
  }
  const double p = 1.0 / K, mean = N * p, sd = std::sqrt(N * p * (1 - p));
  double chi2 = 0;
  for (int c : count) {
    EXPECT_LT(std::abs(c - mean), 5 * sd);
    chi2 += (c - mean) * (c - mean) / mean;
  }
  EXPECT_LT(chi2, 49 + 5 * std::sqrt(2.0 * 49));
}

TEST(Replay, SaveLoadRoundTripAndCapacityCheck) {
  ReplayBuffer a(4, 2, 1), b(4, 2, 1), c(5, 2, 1);
  for (int i = 0; i < 6; ++i) {
    const float s[2] = {float(i), 1}, act[1] = {0.5f};
    a.push(s, act, float(i), s, i == 3);
  }
  ByteWriter w;
  a.save(w);
  ByteReader r(w.bytes());
  b.load(r);
  EXPECT_TRUE(r.at_end());
  EXPECT_EQ(b.size(), 4);
  EXPECT_EQ(b.head(), a.head());
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(b.reward(i), a.reward(i));
    EXPECT_EQ(b.terminal(i), a.terminal(i));
  }
  ByteReader r2(w.bytes());
  try {
    c.load(r2);
    FAIL() << "capacity mismatch accepted";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("capacity is 4 but config wants 5"), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------------------------------
// Exploration noise
// ---------------------------------------------------------------------------------------

// x <- (1 - theta) x + sigma n is AR(1) with stationary variance sigma^2 / (1 - (1-theta)^2):
// theta = 0.15, sigma = 0.3 gives std 0.5695. Its autocorrelation 0.85 makes the effective
// sample size N (1 - 0.85) / (1 + 0.85) ~ 0.081 N; with N = 400000 per dim (x3 dims) the
// sample variance has relative std sqrt(2 / 97000) ~ 0.45 %, so 3 % is > 6 sigma.
TEST(Noise, OrnsteinUhlenbeckStationaryStd) {
  ExplorationNoise ou(NoiseKind::ou, 3, 0.15, 0.3, 0.0, 1.0);
  Rng rng(5);
  double x[3];
  for (int t = 0; t < 1000; ++t) ou.sample(rng, x);  // burn-in, 0.85^1000 ~ 0
  double s2 = 0, s1 = 0, lag = 0, prev[3] = {x[0], x[1], x[2]};
  const int N = 400000;
  for (int t = 0; t < N; ++t) {
    ou.sample(rng, x);
    for (int i = 0; i < 3; ++i) {
      s1 += x[i];
      s2 += x[i] * x[i];
      lag += x[i] * prev[i];
      prev[i] = x[i];
    }
  }
  const double want = 0.3 / std::sqrt(1 - 0.85 * 0.85);
  EXPECT_NEAR(ou.stationary_std(), want, 1e-12);
  const double var = s2 / (3.0 * N) - std::pow(s1 / (3.0 * N), 2);
  EXPECT_NEAR(std::sqrt(var), want, 0.03 * want);
  EXPECT_NEAR(lag / s2, 0.85, 0.01);  // lag-1 autocorrelation 1 - theta
}

TEST(Noise, GaussianStdDecayFloorAndReset) {
  ExplorationNoise g(NoiseKind::gaussian, 2, 0.15, 0.2, 0.05, 0.5);
  Rng rng(9);
  double x[2], s2 = 0;
  for (int t = 0; t < 100000; ++t) {
    g.sample(rng, x);
    s2 += x[0] * x[0] + x[1] * x[1];
  }
  EXPECT_NEAR(std::sqrt(s2 / 200000), 0.2, 0.2 * 0.01);  // rel. std of the estimate 0.16 %
  g.end_episode();
  EXPECT_DOUBLE_EQ(g.sigma(), 0.1);
  g.end_episode();
  g.end_episode();
  EXPECT_DOUBLE_EQ(g.sigma(), 0.05);  // floor
  ExplorationNoise ou(NoiseKind::ou, 2, 0.15, 0.3, 0.0, 1.0);
  ou.sample(rng, x);
  ou.end_episode();
  EXPECT_EQ(ou.state()[0], 0.0);
  EXPECT_EQ(ou.state()[1], 0.0);
}

// ---------------------------------------------------------------------------------------
// FLOP counts
// ---------------------------------------------------------------------------------------

TEST(Flops, HandCountedTinyNetworks) {
  AgentParams p;
  p.actor_hidden = {4};
  p.critic_hidden = {5};
  p.batch_size = 2;
  // obs 3, act 1: actor 3-4-1 (layer products 12, 4), critic 4-5-1 (20, 5); per sample 2*(.)
  const double a = 2 * (12 + 4), af = 2 * 4, c = 2 * (20 + 5), cf = 2 * 5;  // fwd, top layers
  const double n = 2;
  // DDPG: target a + c; critic c + (c + cf); actor a + c + (cf + 2*1*5) + (a + af)
  const double ddpg = n * ((a + c) + (c + c + cf) + (a + c + cf + 2 * 5 + a + af));
  EXPECT_DOUBLE_EQ(update_flops(Method::ddpg, p, 3, 1), ddpg);
  EXPECT_DOUBLE_EQ(update_flops(Method::lee, p, 3, 1), 0.0);
  // SAC's actor has 2 outputs: 3-4-2
  const double s = 2 * (12 + 8), sf = 2 * 8;
  const double sac = n * ((s + 2 * c) + 2 * (c + c + cf) + (s + 2 * c + cf + 2 * 5 + s + sf));
  EXPECT_DOUBLE_EQ(update_flops(Method::sac, p, 3, 1), sac);
  // ... and its stages: targets, critic loss and gradients, actor loss and gradients.
  const UpdateFlops st = update_stage_flops(Method::sac, p, 3, 1);
  EXPECT_DOUBLE_EQ(st.targets, n * (s + 2 * c));
  EXPECT_DOUBLE_EQ(st.critic, n * 2 * (c + c + cf));
  EXPECT_DOUBLE_EQ(st.actor, n * (s + 2 * c + cf + 2 * 5 + s + sf));
  // TD3 (actor 3-4-1, one critic in the actor stage) averages its actor stage over the delay.
  p.policy_delay = 2;
  const UpdateFlops td3 = update_stage_flops(Method::td3, p, 3, 1);
  EXPECT_DOUBLE_EQ(td3.actor, n * (a + c + cf + 2 * 5 + a + af) / 2);
  EXPECT_DOUBLE_EQ(td3.targets, n * (a + 2 * c));
  EXPECT_DOUBLE_EQ(td3.critic, n * 2 * (c + c + cf));
  // The paper preset is ~4.1 GFLOP per SAC update, ~2.7 per DDPG update.
  const AgentParams paper;
  EXPECT_NEAR(update_flops(Method::sac, paper) / 1e9, 4.12, 0.01);
  EXPECT_NEAR(update_flops(Method::ddpg, paper) / 1e9, 2.74, 0.01);
  EXPECT_NEAR(actor_inference_flops(Method::ddpg, paper), 2.0 * (26 * 512 + 2 * 512 * 512 + 512 * 3), 1e-6);
}

}  // namespace
