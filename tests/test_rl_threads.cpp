// Threads of the update arithmetic (GemmScratch::set_threads, Agent::set_threads): the pool runs
// every part once, each on its own thread, and products and whole updates are bit-identical for
// 1, 2 and 3 threads (C is split into whole rows or columns, never over k; rl/gemm.hpp).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"  // GCC 12 false positive in Eigen AVX-512

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <atomic>
#include <cstring>
#include <thread>
#include <vector>

#include "common/rng.hpp"
#include "rl_test_util.hpp"
#include "rl/agent.hpp"
#include "rl/gemm.hpp"
#include "rl/serialize.hpp"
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

// Whole updates: the same agent (seed, transitions) on 1, 2 and 3 threads, and one that switches
// from 1 to 2 threads half-way, end with the same bytes (weights, Adam, targets, RNGs, buffer).
// Hidden 128 at batch 64 puts the large products above the one-thread cut-off (1 MFLOP).
class AgentThreads : public ::testing::TestWithParam<Method> {};

TEST_P(AgentThreads, UpdatesAreBitIdenticalForEveryThreadCount) {
  AgentParams p;
  p.actor_hidden = {128, 128};
  p.critic_hidden = {128, 128};
  p.batch_size = 64;
  p.buffer_size = 1000;
  p.warmup = 100;
  const int obs = 26, act = 3;
  auto run = [&](int threads, int switch_to) {
    auto agent = make_agent(GetParam(), p, obs, act, 9);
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
    EXPECT_EQ(updates, 25);  // from the 101st transition on
    ByteWriter w;
    agent->save(w);
    return w.take();
  };
  const auto one = run(1, 0);
  EXPECT_EQ(run(2, 0), one);
  EXPECT_EQ(run(3, 0), one);
  EXPECT_EQ(run(1, 2), one);
}

INSTANTIATE_TEST_SUITE_P(AllMethods, AgentThreads, ::testing::Values(Method::ddpg, Method::sac, Method::td3),
                         [](const auto& info) { return std::string(method_name(info.param)); });

}  // namespace
