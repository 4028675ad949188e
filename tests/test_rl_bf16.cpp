// agent.precision: bf16 (rl/gemm.hpp, rl/gemm_bf16.cpp): the BF16 products and one update
// against bounds derived from the rounding, never fitted to the results.
//
// The rounding model. BF16 keeps 8 significant bits, so rounding to nearest even has unit
// roundoff ub = 2^-8: bf16(x) = x (1 + d), |d| <= ub (inputs below 2^-126 read as zero: an
// absolute error <= 2^-126 |other factor| per product, below 1e-35 here, taken into the
// absolute term). The product of two BF16 numbers (8 x 8 bits) is exact in fp32, so the kernel
// sums exact products a_i b_i (1 + d_a)(1 + d_b) in fp32, in some order: with u = 2^-24 and
// gamma_k = k u / (1 - k u), Higham's bound for any summation order of k terms gives
//   |C_bf16 - sum a_i b_i| <= eps_bf16(k) sum |a_i b_i|,
//   eps_bf16(k) = (2 ub + ub^2) + gamma_k (1 + ub)^2
// and an fp32 product (the fp32 kernel, and the small products that bf16 leaves in fp32)
//   |C_fp32 - sum a_i b_i| <= gamma_k sum |a_i b_i|.
// The references are computed in double (unit roundoff 2^-53: 2^-29 of u, left out).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"  // GCC 12 false positive in Eigen AVX-512

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "common/rng.hpp"
#include "rl/adam.hpp"
#include "rl/agent.hpp"
#include "rl/gemm.hpp"
#include "rl/mlp.hpp"
#include "common/serialize.hpp"
#include "rl_test_util.hpp"

using namespace huauv;
using namespace huauv::rl;
using Eigen::MatrixXd;
using Eigen::MatrixXf;

namespace {

using test::random_matrix;

constexpr double kU = 0x1p-24, kUb = 0x1p-8;
constexpr double kAbs = 1e-30;  // denormal flushes (see above), far below every bound here
double gamma(int k) { return k * kU / (1 - k * kU); }
double eps_bf16(int k) { return 2 * kUb + kUb * kUb + gamma(k) * (1 + kUb) * (1 + kUb); }
double eps_fp32(int k) { return gamma(k); }

// Round to BF16, nearest even (finite inputs), as VCVTNE2PS2BF16.
float bf16_round(float x) {
  std::uint32_t b;
  std::memcpy(&b, &x, 4);
  b = (b + 0x7FFFu + ((b >> 16) & 1u)) & 0xFFFF0000u;
  std::memcpy(&x, &b, 4);
  return x;
}

#define REQUIRE_BF16() \
  if (!gemm_bf16_available()) GTEST_SKIP() << "this CPU has no AVX512_BF16 (agent.precision: bf16 is refused here)"

// Every shape class the networks use and the edges of the blocking (odd k: a half pair; k over
// one KC block; m, n not multiples of the tile), all four transposes, with and without
// accumulation and a padded leading dimension: each element within eps_bf16(k) sum|a b| of the
// exact product of the fp32 inputs, and within gamma_k of the exact product of the BF16-rounded
// inputs (that is, the kernel rounds exactly the inputs, nearest even, and nothing else); and
// bit-identical on 1, 2 and 3 threads.
TEST(GemmBf16, WithinTheRoundingBoundAndBitIdenticalForEveryThreadCount) {
  REQUIRE_BF16();
  struct Shape { int m, n, k; };
  const Shape shapes[] = {{512, 256, 512}, {512, 256, 29}, {512, 512, 256}, {512, 29, 256}, {29, 512, 256},
                          {128, 64, 128},  {130, 70, 301}, {65, 257, 1025}, {64, 6, 4001},  {1000, 7, 300},
                          {40, 600, 100},  {17, 2, 1},     {1024, 600, 300}};
  Rng rng(11);
  GemmScratch s1, s2, s3;
  s2.set_threads(2);
  s3.set_threads(3);
  for (GemmScratch* s : {&s1, &s2, &s3}) s->set_precision(GemmPrecision::bf16);
  EXPECT_STREQ(gemm_kernel_name(GemmPrecision::bf16), "avx512_bf16");
  GemmScratch f32;
  int cases = 0;
  double worst_ratio = 0, worst_rounded_ratio = 0, max_rel_err = 0;
  for (const Shape& sh : shapes)
    for (int ops = 0; ops < 4; ++ops) {
      const Op ta = ops & 1 ? Op::T : Op::N, tb = ops & 2 ? Op::T : Op::N;
      const bool acc = cases % 3 == 1;
      const int pad = cases % 2;
      const MatrixXf A = ta == Op::N ? random_matrix(rng, sh.m + pad, sh.k) : random_matrix(rng, sh.k + pad, sh.m);
      const MatrixXf B = tb == Op::N ? random_matrix(rng, sh.k + pad, sh.n) : random_matrix(rng, sh.n + pad, sh.k);
      const MatrixXf C0 = random_matrix(rng, sh.m + pad, sh.n);
      MatrixXf C[3] = {C0, C0, C0};
      GemmScratch* s[3] = {&s1, &s2, &s3};
      for (int t = 0; t < 3; ++t)
        gemm(ta, tb, sh.m, sh.n, sh.k, A.data(), static_cast<int>(A.rows()), B.data(), static_cast<int>(B.rows()),
             C[t].data(), static_cast<int>(C[t].rows()), acc, *s[t]);
      const auto where = ::testing::Message() << sh.m << "x" << sh.n << "x" << sh.k << " ops " << ops << " acc " << acc;
      for (int t = 1; t < 3; ++t)
        ASSERT_EQ(std::memcmp(C[0].data(), C[t].data(), sizeof(float) * C0.size()), 0) << where << ", " << t + 1 << " threads";
      EXPECT_EQ(C[0].bottomRows(pad), C0.bottomRows(pad)) << where << ": wrote into the ldc padding";

      const MatrixXf opA = ta == Op::N ? MatrixXf(A.topRows(sh.m)) : MatrixXf(A.topRows(sh.k).transpose());
      const MatrixXf opB = tb == Op::N ? MatrixXf(B.topRows(sh.k)) : MatrixXf(B.topRows(sh.n).transpose());
      const MatrixXd a = opA.cast<double>(), b = opB.cast<double>();
      const MatrixXd ar = opA.unaryExpr(&bf16_round).cast<double>(), br = opB.unaryExpr(&bf16_round).cast<double>();
      MatrixXd exact = a * b, exact_rounded = ar * br;
      const MatrixXd sum_abs = a.cwiseAbs() * b.cwiseAbs(), sum_abs_rounded = ar.cwiseAbs() * br.cwiseAbs();
      // accumulating adds C0 as one more term of the sum (k + 1 terms)
      const MatrixXd c0 = acc ? MatrixXd(C0.topRows(sh.m).cast<double>()) : MatrixXd::Zero(sh.m, sh.n);
      exact += c0;
      exact_rounded += c0;
      const int terms = sh.k + (acc ? 1 : 0);
      const MatrixXd got = C[0].topRows(sh.m).cast<double>();
      const MatrixXd bound = (eps_bf16(terms) * sum_abs + gamma(terms) * c0.cwiseAbs()).array() + kAbs;
      const MatrixXd bound_rounded = (gamma(terms) * (sum_abs_rounded + c0.cwiseAbs())).array() + kAbs;
      const MatrixXd err = (got - exact).cwiseAbs(), err_rounded = (got - exact_rounded).cwiseAbs();
      EXPECT_TRUE((err.array() <= bound.array()).all()) << where << ": max err/bound " << (err.array() / bound.array()).maxCoeff();
      EXPECT_TRUE((err_rounded.array() <= bound_rounded.array()).all())
          << where << ": max err/bound against the rounded inputs " << (err_rounded.array() / bound_rounded.array()).maxCoeff();
      worst_ratio = std::max(worst_ratio, (err.array() / bound.array()).maxCoeff());
      worst_rounded_ratio = std::max(worst_rounded_ratio, (err_rounded.array() / bound_rounded.array()).maxCoeff());
      max_rel_err = std::max(max_rel_err, (err.array() / sum_abs.array().max(1e-30)).maxCoeff());
      // The fp32 kernel on the same inputs stays within gamma_k: the BF16 error is not fp32's.
      MatrixXf F = C0;
      gemm(ta, tb, sh.m, sh.n, sh.k, A.data(), static_cast<int>(A.rows()), B.data(), static_cast<int>(B.rows()),
           F.data(), static_cast<int>(F.rows()), acc, f32);
      EXPECT_TRUE((((F.topRows(sh.m).cast<double>() - exact).cwiseAbs()).array() <=
                   (gamma(terms) * (sum_abs + c0.cwiseAbs())).array() + kAbs).all()) << where << " (fp32)";
      ++cases;
    }
  EXPECT_EQ(cases, 52);
  // The inputs really are rounded: somewhere the error is far beyond what fp32 could give
  // (random inputs: about ub / sqrt(k) of sum|ab|, against gamma_k's k u at most).
  EXPECT_GT(max_rel_err, 1e3 * kU);
  std::printf("bf16 GEMM: worst err/bound %.3f (fp32 inputs), %.3f (rounded inputs); max |err|/sum|ab| %.2e\n",
              worst_ratio, worst_rounded_ratio, max_rel_err);
}

// --- one update on a fixed batch ---------------------------------------------------------------
//
// A critic-shaped net 29 -> 128 -> 128 -> 1 (ReLU, identity out), batch 64, MSE against fixed
// targets (dL/dq = (q - y) / n, n a power of two), backward with weight gradients, one Adam step.
// The same update runs in fp32 and in bf16 from the same weights, and in double as the exact
// reference. Along the exact values, the test carries an elementwise bound E on each computed
// quantity's error, in double, for each precision:
//   product Y = W X, X with error E_X:  E_Y = |W| E_X + eps(k) |W| (|X| + E_X)
//     (eps = eps_bf16 for the products bf16 runs in BF16, m > 16 rows and n > 1 columns,
//      eps_fp32 for the rest and for fp32)
//   bias z = Y + b (one fp32 add):      E_z = E_Y + u (|z| + E_Y)
//   ReLU (1-Lipschitz):                 E_h = E_z
//   loss gradient fl(q - y) / n:        E_g = (E_q + u (|q - y| + E_q)) / n
//   ReLU backward g . [z > 0]: where |z| <= E_z the computed mask may differ, E = |g| + E_g;
//     else E_g where z > 0, 0 where z < 0
//   dW = dz X^T:   E = E_dz |X|^T + |dz| E_X^T + E_dz E_X^T + eps(k) (|dz| + E_dz)(|X| + E_X)^T
//   db = sum of n columns (fp32, in order): E = sum E_dz + gamma_n sum (|dz| + E_dz)
//   dX = W^T dz:   E = |W|^T E_dz + eps(k) |W|^T (|dz| + E_dz)
// Both computed gradients are within their E of the exact one, so |g_bf16 - g_fp32| <=
// E_bf16 + E_fp32 =: D. Adam's first step from zero moments is, exactly, lr f(g) with
// f(x) = x / (|x| + eps); its fp32 evaluation (13 roundings: constants, moments, sqrt, the
// division) is within 13 u lr of it, and the update of theta adds u |theta'|. So
//   |theta'_bf16 - theta'_fp32| <= lr sup|f'| D + 2 * 13 u lr + u (|theta'_bf16| + |theta'_fp32|),
// with sup|f'| = eps / (|g| - D + eps)^2 over [g - D, g + D] (1/eps if it holds 0), and the
// f part at most 2 lr.
struct Layer {
  MatrixXd W, b;
};

struct Carry {
  std::vector<MatrixXd> h, eh, z, ez;  // h[0] input; z[l], ez[l]: pre-activation of layer l
  std::vector<MatrixXd> edw, edb;      // bounds on the weight and bias gradients
  std::vector<MatrixXd> dw, db;        // exact gradients
};

Carry exact_update_with_bounds(const std::vector<Layer>& net, const MatrixXd& x, const MatrixXd& y, bool bf16) {
  const int L = static_cast<int>(net.size()), n = static_cast<int>(x.cols());
  auto eps = [&](int m, int ncols, int k) { return bf16 && m > 16 && ncols > 1 ? eps_bf16(k) : eps_fp32(k); };
  Carry c;
  c.h.push_back(x);
  c.eh.push_back(MatrixXd::Zero(x.rows(), n));
  for (int l = 0; l < L; ++l) {
    const MatrixXd& W = net[l].W;
    const MatrixXd aW = W.cwiseAbs();
    const MatrixXd& X = c.h[l];
    const MatrixXd& EX = c.eh[l];
    const MatrixXd Y = W * X;
    const MatrixXd EY = aW * EX + eps(static_cast<int>(W.rows()), n, static_cast<int>(W.cols())) * (aW * (X.cwiseAbs() + EX));
    const MatrixXd z = Y.colwise() + net[l].b.col(0);
    const MatrixXd Ez = EY + kU * (z.cwiseAbs() + EY);
    c.z.push_back(z);
    c.ez.push_back(Ez);
    c.h.push_back(l + 1 < L ? MatrixXd(z.cwiseMax(0.0)) : z);
    c.eh.push_back(Ez);
  }
  const MatrixXd& q = c.h[L];
  MatrixXd g = (q - y) / n;
  MatrixXd Eg = (c.eh[L] + kU * ((q - y).cwiseAbs() + c.eh[L])) / n;
  c.dw.resize(L);
  c.db.resize(L);
  c.edw.resize(L);
  c.edb.resize(L);
  for (int l = L - 1; l >= 0; --l) {
    MatrixXd dz = g, Edz = Eg;
    if (l + 1 < L)
      for (Eigen::Index j = 0; j < dz.cols(); ++j)
        for (Eigen::Index i = 0; i < dz.rows(); ++i) {
          const double zz = c.z[l](i, j), ezz = c.ez[l](i, j);
          dz(i, j) = zz > 0 ? g(i, j) : 0.0;
          if (ezz > 0 && std::abs(zz) <= ezz) Edz(i, j) = std::abs(g(i, j)) + Eg(i, j);
          else Edz(i, j) = zz > 0 ? Eg(i, j) : 0.0;
        }
    const MatrixXd& X = c.h[l];
    const MatrixXd& EX = c.eh[l];
    const MatrixXd adz = dz.cwiseAbs(), aX = X.cwiseAbs();
    const int out = static_cast<int>(dz.rows()), in = static_cast<int>(X.rows());
    c.dw[l] = dz * X.transpose();
    c.edw[l] = Edz * aX.transpose() + adz * EX.transpose() + Edz * EX.transpose() +
               eps(out, in, n) * ((adz + Edz) * (aX + EX).transpose());
    c.db[l] = dz.rowwise().sum();
    c.edb[l] = Edz.rowwise().sum() + gamma(n) * (adz + Edz).rowwise().sum();
    if (l > 0) {
      const MatrixXd aW = net[l].W.cwiseAbs();
      g = net[l].W.transpose() * dz;
      Eg = aW.transpose() * Edz + eps(in, n, out) * (aW.transpose() * (adz + Edz));
    }
  }
  return c;
}

TEST(Bf16Numerics, OneUpdatesGradientsAndWeightsWithinTheDerivedBound) {
  REQUIRE_BF16();
  const std::vector<int> sizes = {29, 128, 128, 1};
  const int n = 64;
  Rng rng(21);
  Mlp<float> net32(sizes, Activation::relu, Activation::identity);
  net32.init(rng);
  Mlp<float> netbf(sizes, Activation::relu, Activation::identity);
  netbf.copy_params_from(net32);
  const MatrixXf x = random_matrix(rng, sizes[0], n), y = random_matrix(rng, 1, n);

  auto run = [&](Mlp<float>& net, GemmPrecision prec) {
    MlpWorkspace<float> ws(net, n);
    ws.scratch().set_precision(prec);
    ws.input(n) = x;
    net.forward(ws, n);
    for (int j = 0; j < n; ++j) ws.grad_output()[j] = (ws.output()[j] - y(0, j)) * (1.0f / n);
    net.backward(ws, n, /*param_grads=*/true);
  };
  run(net32, GemmPrecision::fp32);
  run(netbf, GemmPrecision::bf16);

  std::vector<Layer> ref;
  for (int l = 0; l < net32.num_layers(); ++l)
    ref.push_back({net32.weight(l).cast<double>(), MatrixXd(net32.bias(l).cast<double>())});
  const Carry cb = exact_update_with_bounds(ref, x.cast<double>(), y.cast<double>(), true);
  const Carry cf = exact_update_with_bounds(ref, x.cast<double>(), y.cast<double>(), false);

  // Gradients: each within its bound of the exact one, and so within the sum of each other.
  std::vector<double> dbound(net32.num_params());
  double worst = 0, max_diff_bf = 0, max_diff_f32 = 0;
  std::vector<double> rel_bounds;
  std::size_t big = 0;
  for (int l = 0; l < net32.num_layers(); ++l) {
    const MatrixXd g32 = MatrixXf(net32.weight_grad(l)).cast<double>(), gbf = MatrixXf(netbf.weight_grad(l)).cast<double>();
    const MatrixXd b32 = MatrixXf(net32.bias_grad(l)).cast<double>(), bbf = MatrixXf(netbf.bias_grad(l)).cast<double>();
    const auto where = ::testing::Message() << "layer " << l;
    EXPECT_TRUE(((gbf - cb.dw[l]).cwiseAbs().array() <= cb.edw[l].array() + kAbs).all()) << where << " dW bf16";
    EXPECT_TRUE(((g32 - cf.dw[l]).cwiseAbs().array() <= cf.edw[l].array() + kAbs).all()) << where << " dW fp32";
    EXPECT_TRUE(((bbf - cb.db[l]).cwiseAbs().array() <= cb.edb[l].array() + kAbs).all()) << where << " db bf16";
    EXPECT_TRUE(((b32 - cf.db[l]).cwiseAbs().array() <= cf.edb[l].array() + kAbs).all()) << where << " db fp32";
    const MatrixXd D = cb.edw[l] + cf.edw[l], Db = cb.edb[l] + cf.edb[l];
    EXPECT_TRUE(((gbf - g32).cwiseAbs().array() <= D.array() + kAbs).all()) << where;
    EXPECT_TRUE(((bbf - b32).cwiseAbs().array() <= Db.array() + kAbs).all()) << where;
    worst = std::max(worst, ((gbf - g32).cwiseAbs().array() / (D.array() + kAbs)).maxCoeff());
    max_diff_bf = std::max(max_diff_bf, ((gbf - cb.dw[l]).cwiseAbs().array() / (cb.dw[l].cwiseAbs().array() + 1e-12)).maxCoeff());
    max_diff_f32 = std::max(max_diff_f32, ((g32 - cf.dw[l]).cwiseAbs().array() / (cf.dw[l].cwiseAbs().array() + 1e-12)).maxCoeff());
    // how loose the bound is on the gradients that matter (|g| above the layer's median): the
    // median of D / |g|, printed. A worst-case bound takes no credit for cancellation, and a
    // weight gradient is a sum over the batch through layers of sums, so D exceeds |g| there
    // (about eps_bf16 sqrt(64) sqrt(128)^2, ~7); the products' test above is the tight one.
    Eigen::ArrayXd mag = Eigen::Map<const Eigen::ArrayXd>(cb.dw[l].data(), cb.dw[l].size()).abs();
    std::vector<double> v(mag.data(), mag.data() + mag.size());
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    const double med = v[v.size() / 2];
    for (Eigen::Index i = 0; i < cb.dw[l].size(); ++i)
      if (std::abs(cb.dw[l](i)) > med && med > 0) {
        rel_bounds.push_back(D(i) / std::abs(cb.dw[l](i)));
        ++big;
      }
    // per-parameter bounds, in the params' flat layout (W column-major, then b)
    for (Eigen::Index i = 0; i < D.size(); ++i) dbound[net32.weight_offset(l) + i] = D(i);
    for (Eigen::Index i = 0; i < Db.size(); ++i) dbound[net32.bias_offset(l) + i] = Db(i);
  }
  ASSERT_GT(big, 0u);
  std::nth_element(rel_bounds.begin(), rel_bounds.begin() + rel_bounds.size() / 2, rel_bounds.end());
  const double median_rel_bound = rel_bounds[rel_bounds.size() / 2];
  // Not vacuous: somewhere the two precisions' difference reaches a tenth of a per cent of it
  // (a bound 1000 times too loose everywhere would test nothing).
  EXPECT_GT(worst, 1e-3);
  // bf16 really ran: its gradients are much further from exact than fp32's
  EXPECT_GT(max_diff_bf, 30 * max_diff_f32);

  // One Adam step on each.
  const double lr = 1e-3, adam_eps = 1e-8;
  std::vector<float> g32(net32.grads(), net32.grads() + net32.num_params());
  std::vector<float> gbf(netbf.grads(), netbf.grads() + netbf.num_params());
  Adam<float> o32({{net32.params(), net32.grads(), net32.num_params()}}, lr);
  Adam<float> obf({{netbf.params(), netbf.grads(), netbf.num_params()}}, lr);
  o32.step();
  obf.step();
  double worst_w = 0;
  for (std::size_t i = 0; i < net32.num_params(); ++i) {
    const double g = g32[i], D = dbound[i];
    const double lo = std::abs(g) - D;
    const double fprime = lo <= 0 ? 1.0 / adam_eps : adam_eps / ((lo + adam_eps) * (lo + adam_eps));
    const double f_part = std::min(2.0, fprime * D);
    const double wb = lr * f_part + 2 * 13 * kU * lr + kU * (std::abs(netbf.params()[i]) + std::abs(net32.params()[i]));
    const double diff = std::abs(static_cast<double>(netbf.params()[i]) - net32.params()[i]);
    ASSERT_LE(diff, wb) << "param " << i << ": g " << g << " (bf16 " << gbf[i] << "), D " << D;
    worst_w = std::max(worst_w, diff / wb);
  }
  std::printf("bf16 update: worst |g_bf16 - g_fp32| / D %.3f, median D/|g| (upper half) %.4f, "
              "max rel err vs exact bf16 %.2e fp32 %.2e; weights worst diff/bound %.3f\n",
              worst, median_rel_bound, max_diff_bf, max_diff_f32, worst_w);
}

// --- whole agents ------------------------------------------------------------------------------

std::vector<std::uint8_t> run_agent(Method m, Precision prec, int threads, int switch_to) {
  AgentParams p;
  p.actor_hidden = {128, 128};
  p.critic_hidden = {128, 128};
  p.batch_size = 64;
  p.buffer_size = 1000;
  p.warmup = 100;
  p.precision = prec;
  const int obs = 26, act = 3;
  auto agent = make_agent(m, p, obs, act, 9);
  agent->set_threads(threads);
  Rng rng(4);
  std::vector<float> s(obs), a(act), s2(obs);
  int updates = 0;
  for (int i = 0; i < 125; ++i) {
    for (auto& x : s) x = static_cast<float>(rng.uniform(-1, 1));
    for (auto& x : s2) x = static_cast<float>(rng.uniform(-1, 1));
    agent->act(s.data(), a.data(), true);
    agent->store(s.data(), a.data(), static_cast<float>(rng.uniform(-1, 1)), s2.data(), rng.uniform() < 0.1);
    updates += agent->update().updated;
    if (i == 112 && switch_to) agent->set_threads(switch_to);
  }
  EXPECT_EQ(updates, 25);
  ByteWriter w;
  agent->save(w);
  return w.take();
}

class AgentBf16 : public ::testing::TestWithParam<Method> {};

// As test_rl_threads' fp32 case: bf16 updates on 1, 2 and 3 threads, and switching from 1 to
// 2 half-way, end with the same bytes; and they are not fp32's (the precision is applied).
TEST_P(AgentBf16, UpdatesAreBitIdenticalForEveryThreadCountAndDifferFromFp32) {
  REQUIRE_BF16();
  const auto one = run_agent(GetParam(), Precision::bf16, 1, 0);
  EXPECT_EQ(run_agent(GetParam(), Precision::bf16, 2, 0), one);
  EXPECT_EQ(run_agent(GetParam(), Precision::bf16, 3, 0), one);
  EXPECT_EQ(run_agent(GetParam(), Precision::bf16, 1, 2), one);
  const auto fp32 = run_agent(GetParam(), Precision::fp32, 1, 0);
  EXPECT_EQ(fp32.size(), one.size());  // same checkpoint layout: precision is in the config only
  EXPECT_NE(fp32, one);
}

INSTANTIATE_TEST_SUITE_P(AllMethods, AgentBf16, ::testing::Values(Method::ddpg, Method::sac, Method::td3),
                         [](const auto& info) { return std::string(method_name(info.param)); });

TEST(GemmBf16, Fp32ScratchIsTheDefaultAndNamesItsKernel) {
  GemmScratch s;
  EXPECT_EQ(s.precision(), GemmPrecision::fp32);
  EXPECT_STREQ(gemm_kernel_name(GemmPrecision::fp32), gemm_uses_avx512() ? "avx512" : "eigen");
  if (!gemm_bf16_available()) {
    EXPECT_THROW(s.set_precision(GemmPrecision::bf16), std::invalid_argument);
    EXPECT_STREQ(gemm_kernel_name(GemmPrecision::bf16), "unavailable");
  } else {
    s.set_threads(2);
    s.set_precision(GemmPrecision::bf16);
    s.set_threads(3);  // new thread slots take the precision
    EXPECT_EQ(s.part(2).precision(), GemmPrecision::bf16);
  }
}

}  // namespace
