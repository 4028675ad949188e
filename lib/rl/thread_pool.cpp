#include "rl/thread_pool.hpp"

#include <stdexcept>

#if defined(__x86_64__)
#include <immintrin.h>
#define HUAUV_PAUSE() _mm_pause()
#else
#define HUAUV_PAUSE() ((void)0)
#endif

namespace huauv::rl {

namespace {
// Tens of microseconds of pause instructions before a thread sleeps: covers the element-wise
// work between two GEMMs of an update, and leaves a shared core to others when idle.
constexpr int kSpin = 2000;
constexpr std::uint64_t id_of(std::uint64_t t) { return t >> 32; }
constexpr int chunks_of(std::uint64_t t) { return static_cast<int>((t >> 16) & 0xFFFF); }
constexpr int next_of(std::uint64_t t) { return static_cast<int>(t & 0xFFFF); }
}  // namespace

ThreadPool::ThreadPool(int threads) {
  if (threads < 1) throw std::invalid_argument("ThreadPool: threads must be at least 1");
  workers_.reserve(static_cast<std::size_t>(threads - 1));
  for (int s = 1; s < threads; ++s) workers_.emplace_back([this, s] { worker(s); });
}

ThreadPool::~ThreadPool() {
  quit_.store(true, std::memory_order_relaxed);
  ticket_.fetch_add(std::uint64_t(1) << 32, std::memory_order_release);
  ticket_.notify_all();
  for (auto& t : workers_) t.join();
}

void ThreadPool::work(std::uint64_t run_id, int slot) {
  std::uint64_t t = ticket_.load(std::memory_order_acquire);
  while (id_of(t) == run_id && next_of(t) < chunks_of(t)) {
    if (!ticket_.compare_exchange_weak(t, t + 1, std::memory_order_acq_rel, std::memory_order_acquire)) continue;
    const int total = chunks_of(t);
    task_(ctx_, next_of(t), slot);
    if (done_.fetch_add(1, std::memory_order_acq_rel) + 1 == total) done_.notify_one();
    t = ticket_.load(std::memory_order_acquire);
  }
}

void ThreadPool::run_impl(int chunks, Task task, void* ctx) {
  if (chunks > 0xFFFF) throw std::invalid_argument("ThreadPool::run: too many chunks");
  if (chunks <= 1 || workers_.empty()) {
    for (int c = 0; c < chunks; ++c) task(ctx, c, 0);
    return;
  }
  task_ = task;
  ctx_ = ctx;
  done_.store(0, std::memory_order_relaxed);
  const std::uint64_t run_id = id_of(ticket_.load(std::memory_order_relaxed)) + 1;
  ticket_.store(run_id << 32 | static_cast<std::uint64_t>(chunks) << 16, std::memory_order_release);
  ticket_.notify_all();
  work(run_id, 0);
  for (int i = 0;; ++i) {
    const int d = done_.load(std::memory_order_acquire);
    if (d == chunks) break;
    if (i < kSpin)
      HUAUV_PAUSE();
    else
      done_.wait(d, std::memory_order_acquire);
  }
}

void ThreadPool::worker(int slot) {
  std::uint64_t seen = 0;
  for (;;) {
    std::uint64_t t = ticket_.load(std::memory_order_acquire);
    for (int i = 0; id_of(t) == seen; ++i) {
      if (i < kSpin)
        HUAUV_PAUSE();
      else
        ticket_.wait(t, std::memory_order_acquire);
      t = ticket_.load(std::memory_order_acquire);
    }
    if (quit_.load(std::memory_order_relaxed)) return;
    seen = id_of(t);
    work(seen, slot);
  }
}

}  // namespace huauv::rl
