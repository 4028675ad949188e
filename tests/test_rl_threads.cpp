// Threads of the update arithmetic (GemmScratch::set_threads, Agent::set_threads): the pool runs
// every part once, each on its own thread, and products, the element-wise passes (Adam, Polyak,
// a layer's bias and activation) and whole updates are bit-identical for 1, 2 and 3 threads (C
// is split into whole rows or columns, never over k, rl/gemm.hpp; element-wise work into fixed
// ranges, rl::parallel_ranges); the element-wise passes also equal plain serial loops.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"  // GCC 12 false positive in Eigen AVX-512

#include <gtest/gtest.h>
#include <immintrin.h>

#include <Eigen/Core>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <mutex>
#include <thread>
#include <tuple>
#include <utility>
#include <vector>

#include "common/rng.hpp"
#include "common/serialize.hpp"
#include "rl_test_util.hpp"
#include "rl/adam.hpp"
#include "rl/agent.hpp"
#include "rl/agent_util.hpp"
#include "rl/gemm.hpp"
#include "rl/mlp.hpp"
#include "rl/thread_pool.hpp"

using namespace huauv;
using namespace huauv::rl;

namespace {

using test::random_matrix;

// Every chunk runs exactly once, on a valid slot (0 on the caller, others on workers), and no
// slot runs two chunks at once (a slot's buffers are its thread's). Which thread takes which
// chunk depends on timing.
TEST(ThreadPool, RunsEveryChunkOnceAndASlotOneChunkAtATime) {
  ThreadPool pool(3);
  ASSERT_EQ(pool.size(), 3);
  const std::thread::id caller = std::this_thread::get_id();
  std::atomic<int> busy[3] = {0, 0, 0};
  std::atomic<int> clashes{0}, bad_slot{0}, wrong_thread{0};
  std::vector<int> calls(7, 0), want(7, 0);
  for (int round = 0; round < 300; ++round) {
    const int chunks = 1 + round % 7;
    for (int c = 0; c < chunks; ++c) ++want[c];
    auto f = [&](int c, int slot) {
      if (slot < 0 || slot >= 3) {
        ++bad_slot;
        return;
      }
      if ((slot == 0) != (std::this_thread::get_id() == caller)) ++wrong_thread;
      if (busy[slot].exchange(1)) ++clashes;
      ++calls[c];  // plain int: two threads running one chunk would also show as a wrong count
      for (int i = 0; i < 2000; ++i) asm volatile("" ::: "memory");  // some work
      busy[slot] = 0;
    };
    pool.run(chunks, f);
  }
  EXPECT_EQ(bad_slot.load(), 0);
  EXPECT_EQ(wrong_thread.load(), 0);
  EXPECT_EQ(clashes.load(), 0);
  EXPECT_EQ(calls, want);
  EXPECT_THROW(ThreadPool(0), std::invalid_argument);
}

// Every shape class the networks use (and edges of the blocking): the product on 2 and 3
// threads equals one thread's to the bit, and one thread's is the product (checked to float
// rounding against double, as test_rl_numerics does without threads).
TEST(GemmThreads, BitIdenticalForEveryThreadCount) {
  if (!gemm_uses_avx512()) GTEST_SKIP() << "without AVX-512 the products stay on one thread";
  struct Shape { int m, n, k; };
  const Shape shapes[] = {
      {512, 256, 512}, {512, 256, 29}, {512, 512, 256}, {512, 29, 256}, {29, 512, 256},  // paper layers
      {128, 64, 128},  {130, 70, 300}, {65, 257, 513},  {64, 6, 4000},  {1000, 7, 300},   // edges
      {40, 600, 100},  {1024, 600, 300}};  // the last: row split over two column blocks of B
  Rng rng(5);
  GemmScratch s1, s2, s3;
  s2.set_threads(2);
  s3.set_threads(3);
  ASSERT_EQ(s3.threads(), 3);
  int cases = 0;
  for (const Shape& sh : shapes)
    for (int ops = 0; ops < 4; ++ops) {
      const Op ta = ops & 1 ? Op::T : Op::N, tb = ops & 2 ? Op::T : Op::N;
      const bool acc = (cases % 3) == 1;
      const int pad = cases % 2;
      const Eigen::MatrixXf A = ta == Op::N ? random_matrix(rng, sh.m + pad, sh.k) : random_matrix(rng, sh.k + pad, sh.m);
      const Eigen::MatrixXf B = tb == Op::N ? random_matrix(rng, sh.k + pad, sh.n) : random_matrix(rng, sh.n + pad, sh.k);
      const Eigen::MatrixXf C0 = random_matrix(rng, sh.m + pad, sh.n);
      Eigen::MatrixXf C[3] = {C0, C0, C0};
      GemmScratch* s[3] = {&s1, &s2, &s3};
      for (int t = 0; t < 3; ++t)
        gemm(ta, tb, sh.m, sh.n, sh.k, A.data(), static_cast<int>(A.rows()), B.data(), static_cast<int>(B.rows()),
             C[t].data(), static_cast<int>(C[t].rows()), acc, *s[t]);
      const auto where = ::testing::Message() << sh.m << "x" << sh.n << "x" << sh.k << " ops " << ops << " acc " << acc;
      for (int t = 1; t < 3; ++t)
        ASSERT_EQ(std::memcmp(C[0].data(), C[t].data(), sizeof(float) * C0.size()), 0) << where << ", " << t + 1 << " threads";
      Eigen::MatrixXd opA = (ta == Op::N ? Eigen::MatrixXf(A.topRows(sh.m)) : Eigen::MatrixXf(A.topRows(sh.k).transpose())).cast<double>();
      Eigen::MatrixXd opB = (tb == Op::N ? Eigen::MatrixXf(B.topRows(sh.k)) : Eigen::MatrixXf(B.topRows(sh.n).transpose())).cast<double>();
      Eigen::MatrixXd want = opA * opB;
      if (acc) want += C0.topRows(sh.m).cast<double>();
      EXPECT_LT((C[0].topRows(sh.m).cast<double>() - want).cwiseAbs().maxCoeff(), 1e-5 * sh.k) << where;
      EXPECT_EQ(C[0].bottomRows(pad), C0.bottomRows(pad)) << where << ": wrote into the ldc padding";
      ++cases;
    }
  EXPECT_EQ(cases, 48);
}

// ---- element-wise work ---------------------------------------------------------------------

using Range = std::pair<std::size_t, std::size_t>;

// The ranges parallel_ranges hands out, in order.
std::vector<Range> ranges_of(ThreadPool* pool, std::size_t n, std::size_t min_len, std::size_t step, std::size_t first) {
  std::mutex mu;
  std::vector<Range> got;
  parallel_ranges(pool, n, min_len, [&](std::size_t b, std::size_t e) {
    std::lock_guard<std::mutex> lock(mu);
    got.emplace_back(b, e);
  }, step, first);
  std::sort(got.begin(), got.end());
  return got;
}

// The ranges tile [0, n) in order, inner boundaries at first + k step, each of at least min_len
// elements, min(2 threads, whole steps / steps of min_len) of them (one below 2), the same every
// time; one range f(0, n) without a pool.
TEST(ParallelRanges, TileTheArrayAtTheAskedBoundaries) {
  ThreadPool p2(2), p3(3);
  struct Case { std::size_t n, min_len, step, first; };
  const Case cases[] = {{0, 1, 1, 0},         {1, 1, 1, 0},         {100, 10, 1, 0},     {1000, 64, 16, 5},
                        {70001, 32768, 16, 3}, {65536, 32768, 16, 0}, {65535, 32768, 16, 0}, {48, 10, 16, 15},
                        {5, 1, 16, 9},         {102, 16, 1, 0},      {131072, 64, 1, 0}};
  for (const Case& c : cases)
    for (ThreadPool* pool : {static_cast<ThreadPool*>(nullptr), &p2, &p3}) {
      const auto where = ::testing::Message() << "n " << c.n << " min " << c.min_len << " step " << c.step << " first "
                                              << c.first << " threads " << (pool ? pool->size() : 1);
      const std::vector<Range> r = ranges_of(pool, c.n, c.min_len, c.step, c.first);
      const std::size_t units = c.n > c.first ? (c.n - c.first) / c.step : 0;
      const std::size_t want = pool ? std::min<std::size_t>(2 * pool->size(), units / ((c.min_len + c.step - 1) / c.step)) : 1;
      ASSERT_EQ(r.size(), want < 2 ? 1 : want) << where;
      EXPECT_EQ(r.front().first, 0u) << where;
      EXPECT_EQ(r.back().second, c.n) << where;
      for (std::size_t i = 0; i < r.size(); ++i) {
        if (r.size() > 1) {
          EXPECT_GE(r[i].second - r[i].first, c.min_len) << where << " range " << i;
        }
        if (i == 0) continue;
        EXPECT_EQ(r[i].first, r[i - 1].second) << where << " range " << i;
        EXPECT_GE(r[i].first, c.first) << where;
        EXPECT_EQ((r[i].first - c.first) % c.step, 0u) << where << " range " << i;
      }
      for (int rep = 0; rep < 20; ++rep) ASSERT_EQ(ranges_of(pool, c.n, c.min_len, c.step, c.first), r) << where;
    }
}

// A float array at `offset` floats past a 64-byte boundary, filled from rng.
using FloatArray = std::vector<float, Eigen::aligned_allocator<float>>;
FloatArray random_array(Rng& rng, std::size_t n, std::size_t offset) {
  FloatArray v(n + offset);
  for (auto& x : v) x = static_cast<float>(rng.uniform(-1, 1));
  return v;
}

// No pool (one thread), and pools of 2 and 3 threads.
struct Pools {
  GemmScratch s2, s3;
  Pools() {
    s2.set_threads(2);
    s3.set_threads(3);
  }
  ThreadPool* operator[](int threads) { return threads == 1 ? nullptr : threads == 2 ? s2.pool_ptr() : s3.pool_ptr(); }
};

// The references are plain serial loops, element by element, written from the formulas (not
// the library's Eigen expressions); every array is compared whole, so a range that is run
// twice, skipped or cut off by one shows. The cases include lengths below each threshold (one
// range on every thread count) and lengths no range count divides; the ranges_of asserts keep
// the cases split as intended if a threshold moves.
//
// Bit for bit, they must round as the library's build does, and they spell that out for the
// default build on an AVX-512 CPU (-march=native, GCC): GCC fuses a product and the sum that
// takes it into one FMA (its default -ffp-contract=fast; for Eigen's a * x + b * y the product
// b * y, the one it evaluates first), and Eigen 3.4 takes the square root of a 16-float packet
// as rsqrt14 and one Newton step (EIGEN_FAST_MATH), of a head or tail element as std::sqrt.
// In other builds (HUAUV_REFERENCE_BUILD 0: another optimisation level, the sanitizers, clang)
// the threads are checked against the library's one-thread pass instead.
#if defined(__AVX512F__) && defined(__FMA__) && defined(__GNUC__) && !defined(__clang__) && EIGEN_FAST_MATH && \
    HUAUV_REFERENCE_BUILD
constexpr bool kPlainRefs = true;
// Eigen's psqrt<Packet16f>, one lane (0 below FLT_MIN, as Eigen flushes).
float packet_sqrt(float x) {
  const float r = _mm_cvtss_f32(_mm_rsqrt14_ss(_mm_setzero_ps(), _mm_set_ss(x)));
  const float y = x * (r * std::fma(x * -0.5f, r * r, 1.5f));
  return x < std::numeric_limits<float>::min() ? 0.0f : y;
}
#else
constexpr bool kPlainRefs = false;
float packet_sqrt(float x) { return std::sqrt(x); }
#endif

// theta' <- tau theta + (1 - tau) theta'
void plain_polyak(float* t, const float* s, std::size_t n, float a, float b) {
  for (std::size_t i = 0; i < n; ++i) t[i] = std::fma(b, t[i], a * s[i]);
}

// Polyak on 1, 2, 3 threads, wherever target and source start relative to 64 bytes (where
// Eigen's vector loop starts; rl::first_aligned_index).
TEST(ElementwiseThreads, PolyakEqualsAPlainLoopOnEveryThreadCount) {
  Pools pools;
  Rng rng(11);
  const std::size_t m = kPolyakMinLen;
  auto split = [&](std::size_t n, int t, std::size_t first) { return ranges_of(pools[t], n, m, 16, first).size(); };
  for (std::size_t first : {0, 15}) {  // target 64-byte aligned, or 1 float past
    ASSERT_EQ(split(2 * m - 1, 3, first), 1u);  // below: one range
    ASSERT_EQ(split(3 * m + 40, 2, first), 3u);  // 3 uneven ranges on 2 threads
    ASSERT_EQ(split(200003, 3, first), 6u);
  }
  for (std::size_t n : {std::size_t(1), std::size_t(1000), 2 * m - 1, 2 * m, 3 * m + 40, std::size_t(200003)})
    for (std::size_t toff : {0, 1, 5, 15})
      for (std::size_t soff : {0, 3}) {
        const auto t0 = random_array(rng, n, toff), src = random_array(rng, n, soff);
        auto want = t0;
        if (kPlainRefs)
          plain_polyak(want.data() + toff, src.data() + soff, n, 0.005f, 0.995f);
        else
          polyak_update(want.data() + toff, src.data() + soff, n, 0.005, nullptr);
        for (int t = 1; t <= 3; ++t) {
          auto got = t0;
          polyak_update(got.data() + toff, src.data() + soff, n, 0.005, pools[t]);
          ASSERT_EQ(std::memcmp(got.data(), want.data(), sizeof(float) * got.size()), 0)
              << "n " << n << " offsets " << toff << "/" << soff << ", " << t << " threads";
        }
      }
}

// Adam (defaults beta 0.9, 0.999, eps 1e-8) over the concatenated blocks, with the gradients
// scaled by coef (the clipping coefficient, or 1). The square root as Eigen's packets take it
// where the library's pieces of kChunk have their 64-byte aligned packets of 16 (that piece
// and packet layout is where the rounding can differ, so the reference needs it too).
struct PlainAdam {
  std::vector<float> m, v;
  int t = 0;
  void step(const std::vector<std::pair<float*, const float*>>& blocks, const std::vector<std::size_t>& sizes,
            double lr, float coef) {
    ++t;
    const float step_size = static_cast<float>(lr / (1.0 - std::pow(0.9, t)));
    const float inv_bc2_sqrt = static_cast<float>(1.0 / std::sqrt(1.0 - std::pow(0.999, t)));
    const float b1 = 0.9f, b2 = 0.999f, one_b1 = static_cast<float>(1.0 - 0.9), one_b2 = static_cast<float>(1.0 - 0.999);
    const std::size_t piece = Adam<float>::kChunk;
    std::size_t off = 0;
    for (std::size_t k = 0; k < blocks.size(); ++k) {
      const std::size_t head = (64 - reinterpret_cast<std::uintptr_t>(blocks[k].first) % 64) % 64 / sizeof(float);
      for (std::size_t i = 0; i < sizes[k]; ++i) {
        const float g = blocks[k].second[i] * coef;
        float& mi = m[off + i];
        float& vi = v[off + i];
        mi = std::fma(one_b1, g, b1 * mi);
        vi = std::fma(one_b2, g * g, b2 * vi);
        const std::size_t q = i % piece, len = std::min(piece, sizes[k] - i / piece * piece);
        const std::size_t h = std::min(head, len), end = h + (len - h) / 16 * 16;
        const float root = q >= h && q < end ? packet_sqrt(vi) : std::sqrt(vi);
        blocks[k].first[i] -= step_size * mi / std::fma(root, inv_bc2_sqrt, 1e-8f);
      }
      off += sizes[k];
    }
  }
};

// Adam on 1, 2, 3 threads, with and without clipping: parameters and both moments equal the
// plain loop's to the bit after each of three steps. Blocks of odd sizes, one shorter than a
// piece, the second starting 7 floats past 64 bytes.
TEST(ElementwiseThreads, AdamEqualsAPlainLoopOnEveryThreadCount) {
  Pools pools;
  const std::size_t piece = Adam<float>::kChunk, min = Adam<float>::kMinPieces;
  const std::vector<std::size_t> cases[] = {
      {5, 1500},                  // 3 pieces: below the split
      {2 * min * piece - 1},      // one piece short of 2 ranges: one
      {2 * min * piece},          // 2 ranges on 2 and 3 threads
      {70001, 33333},             // 102 pieces: 4 ranges on 2 threads, 6 on 3
      {300, 50000, 1, 40000}};    // 91 pieces: 4 and 5 uneven ranges
  auto split = [&](std::size_t pieces, int t) { return ranges_of(pools[t], pieces, min, 1, 0).size(); };
  ASSERT_EQ(split(3, 3), 1u);
  ASSERT_EQ(split(2 * min - 1, 3), 1u);
  ASSERT_EQ(split(2 * min, 3), 2u);
  ASSERT_EQ(split(102, 3), 6u);
  ASSERT_EQ(split(91, 2), 4u);
  ASSERT_EQ(split(91, 3), 5u);
  for (const auto& sizes : cases)
    for (double clip : {0.0, 0.5}) {
      const std::size_t nb = sizes.size(), ob = 7;
      std::size_t total = 0;
      for (auto n : sizes) total += n;
      auto at = [&](std::size_t k) { return k == 1 ? ob : 0; };
      Rng rng(12);
      std::vector<FloatArray> grads, p0;
      for (std::size_t k = 0; k < nb; ++k) {
        grads.push_back(random_array(rng, sizes[k], at(k)));  // refilled every step
        p0.push_back(random_array(rng, sizes[k], at(k)));
      }
      std::vector<FloatArray> ref = p0, x[3] = {p0, p0, p0};
      PlainAdam plain{std::vector<float>(total, 0.0f), std::vector<float>(total, 0.0f)};
      std::vector<std::pair<float*, const float*>> ref_blocks;
      for (std::size_t k = 0; k < nb; ++k) ref_blocks.emplace_back(ref[k].data() + at(k), grads[k].data() + at(k));
      std::vector<Adam<float>> opts;
      for (int t = 0; t < 3; ++t) {
        std::vector<Adam<float>::Block> blocks;
        for (std::size_t k = 0; k < nb; ++k) blocks.push_back({x[t][k].data() + at(k), grads[k].data() + at(k), sizes[k]});
        opts.emplace_back(std::move(blocks), 1e-3, clip);
      }
      for (int step = 0; step < 3; ++step) {
        for (auto& g : grads)
          for (auto& v : g) v = static_cast<float>(rng.uniform(-1, 1));
        float coef = 1.0f;
        if (clip > 0) {
          const double c = clip / (opts[0].grad_norm() + 1e-6);  // the norm is not split
          ASSERT_LT(c, 1.0);  // clipping is on
          coef = static_cast<float>(c);
        }
        plain.step(ref_blocks, sizes, 1e-3, coef);
        for (int t = 0; t < 3; ++t) opts[static_cast<std::size_t>(t)].step(pools[t + 1]);
        // without the plain references: against one thread
        const std::vector<FloatArray>& want = kPlainRefs ? ref : x[0];
        const float* want_m = kPlainRefs ? plain.m.data() : opts[0].first_moment();
        const float* want_v = kPlainRefs ? plain.v.data() : opts[0].second_moment();
        for (int t = 0; t < 3; ++t) {
          const auto& opt = opts[static_cast<std::size_t>(t)];
          const auto where = ::testing::Message() << "blocks " << nb << " total " << total << " clip " << clip
                                                  << " step " << step << ", " << t + 1 << " threads";
          for (std::size_t k = 0; k < nb; ++k)
            ASSERT_EQ(std::memcmp(x[t][k].data(), want[k].data(), sizeof(float) * want[k].size()), 0) << where << " block " << k;
          ASSERT_EQ(std::memcmp(opt.first_moment(), want_m, sizeof(float) * total), 0) << where;
          ASSERT_EQ(std::memcmp(opt.second_moment(), want_v, sizeof(float) * total), 0) << where;
        }
      }
    }
}

// A network's forward and backward without the library's element-wise code: the products
// through the same gemm on one thread; forward, the bias and ReLU (or identity) in a plain loop
// (tanh, which is not split, as Eigen's one pass); backward as the code before the rewrite:
// ReLU's derivative in one Eigen pass, the bias gradient summed column by column.
template <class Net>
void reference_forward(const Net& net, Eigen::MatrixXf* h, int n, GemmScratch& s) {
  for (int l = 0; l < net.num_layers(); ++l) {
    const int in = net.layer_in(l), out = net.layer_out(l);
    gemm(Op::N, Op::N, out, n, in, net.params() + net.weight_offset(l), out, h[l].data(), in, h[l + 1].data(), out, false, s);
    const float* b = net.params() + net.bias_offset(l);
    if (net.activation(l) == Activation::tanh) {
      auto y = h[l + 1].leftCols(n);
      y = (y.colwise() + net.bias(l)).array().tanh().matrix();
      continue;
    }
    const bool relu = net.activation(l) == Activation::relu;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < out; ++i) {
        float& y = h[l + 1](i, j);
        y += b[i];
        if (relu && !(y > 0.0f)) y = 0.0f;
      }
  }
}

template <class Net>
void reference_backward(const Net& net, Eigen::MatrixXf* h, Eigen::MatrixXf* g, std::vector<float>& grads, int n,
                        bool accumulate, int dx_begin, int dx_end, GemmScratch& s) {
  for (int l = net.num_layers() - 1; l >= 0; --l) {
    const int in = net.layer_in(l), out = net.layer_out(l);
    auto dz = g[l + 1].leftCols(n);
    const auto y = h[l + 1].leftCols(n);
    switch (net.activation(l)) {
      case Activation::identity: break;
      case Activation::relu: dz = (y.array() > 0.0f).select(dz.array(), 0.0f).matrix(); break;
      case Activation::tanh: dz.array() *= (1.0f - y.array().square()); break;
    }
    gemm(Op::N, Op::T, out, in, n, g[l + 1].data(), out, h[l].data(), in, grads.data() + net.weight_offset(l), out,
         accumulate, s);
    Eigen::Map<Eigen::VectorXf> db(grads.data() + net.bias_offset(l), out);
    if (!accumulate) db.setZero();
    for (int j = 0; j < n; ++j) db += dz.col(j);
    if (l > 0)
      gemm(Op::T, Op::N, in, n, out, net.params() + net.weight_offset(l), out, g[l + 1].data(), out, g[l].data(), in,
           false, s);
    else
      gemm(Op::T, Op::N, dx_end - dx_begin, n, out, net.params() + net.weight_offset(l) + std::size_t(dx_begin) * out, out,
           g[l + 1].data(), out, g[0].data() + dx_begin, in, false, s);
  }
}

// Networks 29 -> 512 -> 300 ReLU -> identity or tanh output, at batches 1 (acting) and 100
// (one range: below the threshold), 257 and 385 (4 and 6 uneven column ranges of the 512-wide
// layer on 3 threads, 2 of the 300-wide): every layer's forward output, the weight and bias
// gradients (written, then accumulated) and the input gradient on 1, 2, 3 threads equal the
// reference's to the bit.
TEST(ElementwiseThreads, LayersEqualThePlainCodeOnEveryThreadCount) {
  auto split = [](int width, int n, int t) {
    ThreadPool pool(t);
    return ranges_of(&pool, std::size_t(n), (kMinRangeElems + width - 1) / width, 1, 0).size();
  };
  ASSERT_EQ(split(512, 100, 3), 1u);
  ASSERT_EQ(split(512, 257, 3), 4u);
  ASSERT_EQ(split(512, 385, 3), 6u);
  ASSERT_EQ(split(300, 257, 3), 2u);
  for (Activation out_act : {Activation::identity, Activation::tanh})
    for (int n : {1, 100, 257, 385}) {
      Mlp<float> net({29, 512, 300, out_act == Activation::tanh ? 3 : 1}, Activation::relu, out_act);
      Rng rng(13);
      net.init(rng);
      const int L = net.num_layers();
      const Eigen::MatrixXf x = random_matrix(rng, 29, n), gout = random_matrix(rng, net.out_dim(), n);
      GemmScratch s1;
      std::vector<Eigen::MatrixXf> h, g;
      for (int l = 0; l <= L; ++l) {
        const int rows = l == 0 ? 29 : net.layer_out(l - 1);
        h.emplace_back(Eigen::MatrixXf::Zero(rows, n));
        g.emplace_back(Eigen::MatrixXf::Zero(rows, n));
      }
      h[0] = x;
      std::vector<float> want(net.num_params(), 0.0f);
      reference_forward(net, h.data(), n, s1);
      for (int pass = 0; pass < 2; ++pass) {
        g[L] = gout;
        reference_backward(net, h.data(), g.data(), want, n, pass == 1, 26, 29, s1);
      }
      for (int t = 1; t <= 3; ++t) {
        GemmScratch s;
        s.set_threads(t);
        MlpWorkspace<float> ws(net, n, &s);
        Mlp<float> got = net;
        got.zero_grads();
        ws.input(n) = x;
        got.forward(ws, n);
        const auto where = ::testing::Message() << "output " << net.out_dim() << " batch " << n << ", " << t << " threads";
        for (int l = 1; l <= L; ++l) ASSERT_EQ(Eigen::MatrixXf(ws.h(l, n)), h[l]) << where << " layer " << l;
        for (int pass = 0; pass < 2; ++pass) {
          ws.grad_output(n) = gout;
          got.backward(ws, n, /*param_grads=*/true, /*accumulate=*/pass == 1, 26, 29);
        }
        ASSERT_EQ(std::memcmp(got.grads(), want.data(), sizeof(float) * want.size()), 0) << where;
        ASSERT_EQ(Eigen::MatrixXf(ws.grad_input(n).bottomRows(3)), g[0].bottomRows(3)) << where;
      }
    }
}

// Whole updates, in fp32 and (where the CPU has AVX512_BF16) bf16: the same agent (seed,
// transitions) on 1, 2 and 3 threads, and one that switches from 1 to 2 threads half-way, end
// with the same bytes (weights, Adam moments, targets, RNGs, buffer). 256-wide layers at batch
// 256 put every large product above the one-thread cut-off (1 MFLOP) and the hidden layers'
// forward passes, both Adams and Polyak above their element-wise thresholds (checked here).
class AgentThreads : public ::testing::TestWithParam<std::tuple<Method, Precision>> {};

TEST_P(AgentThreads, UpdatesAreBitIdenticalForEveryThreadCount) {
  const auto [method, precision] = GetParam();
  if (precision == Precision::bf16 && !gemm_bf16_available()) GTEST_SKIP() << "this CPU has no AVX512_BF16";
  AgentParams p;
  p.actor_hidden = {256, 256};
  p.critic_hidden = {256, 256};
  p.batch_size = 256;
  p.buffer_size = 1000;
  p.warmup = 100;
  p.precision = precision;
  const int obs = 26, act = 3;
  const std::size_t actor_params = (obs + 1) * 256 + 257 * 256 + 257 * act;
  ASSERT_GE(std::size_t(256) * p.batch_size, 2 * kMinRangeElems);
  ASSERT_GE(actor_params / Adam<float>::kChunk, 2 * Adam<float>::kMinPieces);
  ASSERT_GE(actor_params, 2 * kPolyakMinLen);
  auto run = [&](int threads, int switch_to) {
    auto agent = make_agent(method, p, obs, act, 9);
    agent->set_threads(threads);
    Rng rng(4);
    std::vector<float> s(obs), a(act), s2(obs);
    int updates = 0;
    for (int i = 0; i < 112; ++i) {
      for (auto& x : s) x = static_cast<float>(rng.uniform(-1, 1));
      for (auto& x : s2) x = static_cast<float>(rng.uniform(-1, 1));
      agent->act(s.data(), a.data(), true);
      agent->store(s.data(), a.data(), static_cast<float>(rng.uniform(-1, 1)), s2.data(), rng.uniform() < 0.1);
      updates += agent->update().updated;
      if (i == 106 && switch_to) agent->set_threads(switch_to);
    }
    EXPECT_EQ(updates, 12);  // from the 101st transition on
    ByteWriter w;
    agent->save(w);
    return w.take();
  };
  const auto one = run(1, 0);
  EXPECT_EQ(run(2, 0), one);
  EXPECT_EQ(run(3, 0), one);
  EXPECT_EQ(run(1, 2), one);
}

INSTANTIATE_TEST_SUITE_P(AllMethods, AgentThreads,
                         ::testing::Combine(::testing::Values(Method::ddpg, Method::sac, Method::td3),
                                            ::testing::Values(Precision::fp32, Precision::bf16)),
                         [](const auto& info) {
                           return std::string(method_name(std::get<0>(info.param))) + "_" +
                                  precision_name(std::get<1>(info.param));
                         });

}  // namespace
