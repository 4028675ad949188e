// update() and act() must not touch the heap once an agent is constructed: every buffer
// (activations, gradients, GEMM packing, minibatch, noise) is preallocated. malloc is
// interposed here (forwarding to glibc's __libc_* entry points) to count calls; Eigen and
// operator new both allocate through it. Under AddressSanitizer, whose malloc it is, the
// count comes from the sanitizer's allocation hook instead.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"  // GCC 12 false positive in Eigen AVX-512

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <atomic>
#include <cstdlib>
#include <vector>

#include "common/rng.hpp"
#include "rl/agent.hpp"

#if defined(__SANITIZE_ADDRESS__)  // GCC
#define HUAUV_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)  // clang
#define HUAUV_ASAN 1
#endif
#endif
#if defined(HUAUV_ASAN)
// The sanitizers' allocation hooks (sanitizer/allocator_interface.h, which GCC does not ship).
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*)(const volatile void*, std::size_t),
                                                         void (*)(const volatile void*));
static std::atomic<long> g_allocs{0};
static std::atomic<bool> g_counting{false};
static void on_malloc(const volatile void*, std::size_t) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocs.fetch_add(1, std::memory_order_relaxed);
}
static void on_free(const volatile void*) {}
[[maybe_unused]] static const int g_hooked = __sanitizer_install_malloc_and_free_hooks(on_malloc, on_free);
#define HUAUV_COUNT_ALLOCS 1
#elif defined(__GLIBC__)
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);

static std::atomic<long> g_allocs{0};
static std::atomic<bool> g_counting{false};
static inline void count() {
  if (g_counting.load(std::memory_order_relaxed)) g_allocs.fetch_add(1, std::memory_order_relaxed);
}
void* malloc(std::size_t n) {
  count();
  return __libc_malloc(n);
}
void* calloc(std::size_t a, std::size_t b) {
  count();
  return __libc_calloc(a, b);
}
void* realloc(void* p, std::size_t n) {
  count();
  return __libc_realloc(p, n);
}
int posix_memalign(void** out, std::size_t align, std::size_t n) {
  count();
  void* p = __libc_memalign(align, n);
  if (!p) return 12;  // ENOMEM
  *out = p;
  return 0;
}
void* aligned_alloc(std::size_t align, std::size_t n) {
  count();
  return __libc_memalign(align, n);
}
void* memalign(std::size_t align, std::size_t n) {
  count();
  return __libc_memalign(align, n);
}
}
#define HUAUV_COUNT_ALLOCS 1
#endif

using namespace huauv;
using namespace huauv::rl;

namespace {

class NoAlloc : public ::testing::TestWithParam<Method> {};

// threads > 1: the GEMMs also go through the agent's thread pool (rl/thread_pool.hpp).
void expect_no_alloc(Method m, int threads) {
#ifndef HUAUV_COUNT_ALLOCS
  (void)m;
  (void)threads;
  GTEST_SKIP() << "malloc interposition needs glibc";
#else
  AgentParams p;  // paper sizes, so the GEMM takes its blocked paths
  p.buffer_size = 3000;
  p.warmup = 300;
  const int obs = 26, act = 3;
  auto agent = make_agent(m, p, obs, act, 3);
  agent->set_threads(threads);
  Rng rng(1);
  std::vector<float> s(obs), a(act), s2(obs);
  auto step = [&] {
    for (auto& x : s) x = static_cast<float>(rng.uniform(-1, 1));
    for (auto& x : s2) x = static_cast<float>(rng.uniform(-1, 1));
    agent->act(s.data(), a.data(), true);
    agent->store(s.data(), a.data(), 0.5f, s2.data(), false);
  };
  for (int i = 0; i < 301; ++i) step();
  ASSERT_TRUE(agent->update().updated);  // first update outside the counted region
  g_counting = true;
  {
    // The counter sees both operator new and Eigen's allocations (sanity check).
    auto* v = new std::vector<int>(100);
    Eigen::MatrixXf m(100, 100);
    m.setZero();
    delete v;
    ASSERT_GE(g_allocs.load(), 3);
  }
  g_allocs = 0;
  int updated = 0;
  for (int i = 0; i < 4; ++i) {
    step();
    updated += agent->update().updated;
    agent->act(s.data(), a.data(), false);
  }
  agent->end_episode();
  g_counting = false;
  EXPECT_EQ(updated, 4);
  EXPECT_EQ(g_allocs.load(), 0) << "heap allocations during act/store/update/end_episode";
#endif
}

TEST_P(NoAlloc, UpdateAndActDoNotAllocate) { expect_no_alloc(GetParam(), 1); }
TEST_P(NoAlloc, UpdateAndActOnTwoThreadsDoNotAllocate) { expect_no_alloc(GetParam(), 2); }

INSTANTIATE_TEST_SUITE_P(AllMethods, NoAlloc, ::testing::Values(Method::ddpg, Method::sac, Method::td3),
                         [](const auto& info) { return std::string(method_name(info.param)); });

}  // namespace
