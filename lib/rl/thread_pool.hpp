// A fixed team of worker threads that share the chunks of one computation (the row or column
// blocks of a GEMM, the ranges of an element-wise pass: parallel_ranges). It belongs to its
// user (an agent's GemmScratch), never to a static.
//
// Chunks are claimed from a shared counter, so whichever threads are running do the work: on
// a machine busy with other jobs, a worker that is not scheduled yet costs nothing (the caller
// takes its chunks) instead of stalling the product. Which thread runs a chunk may vary; what
// a chunk computes may not (the caller's rule, e.g. rl/gemm.cpp's whole rows or columns).
// Workers spin briefly for the next run (an update issues its GEMMs back to back), then sleep
// on a futex (std::atomic::wait). run() allocates nothing.
#pragma once
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <thread>
#include <vector>

namespace huauv::rl {

class ThreadPool {
 public:
  // threads >= 1: threads - 1 workers; the calling thread is slot 0.
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int size() const { return static_cast<int>(workers_.size()) + 1; }

  // Calls f(chunk, slot) once for every chunk in [0, chunks), chunks <= 65535, where slot in
  // [0, size()) names the thread running it (0: the caller), so that a chunk may use that
  // thread's buffers. Returns when all chunks are done. One run() at a time per pool.
  template <class F>
  void run(int chunks, F& f) {
    run_impl(chunks, [](void* ctx, int chunk, int slot) { (*static_cast<F*>(ctx))(chunk, slot); }, &f);
  }

 private:
  using Task = void (*)(void*, int, int);
  void run_impl(int chunks, Task task, void* ctx);
  // Claims and runs chunks of the current run until none is left.
  void work(std::uint64_t run_id, int slot);
  void worker(int slot);

  std::vector<std::thread> workers_;
  Task task_ = nullptr;  // read only by a thread that claimed a chunk of the current run
  void* ctx_ = nullptr;
  // run id (bits 32-63) | chunks (16-31) | next unclaimed chunk (0-15): a claim is one CAS,
  // and a late worker's claim on a finished run fails on the id.
  std::atomic<std::uint64_t> ticket_{0};
  std::atomic<int> done_{0};
  std::atomic<bool> quit_{false};
};

// Element-wise work over [0, n) shared by the threads of `pool`: f(begin, end) once for each of
// up to 2 contiguous ranges per thread (running threads absorb one that is not scheduled; unlike
// a GEMM's chunks, one a thread, a range repacks nothing). Inner boundaries lie at first + a
// multiple of step, each range holds at least min_len elements of whole steps, and where they
// fall depends on (n, pool size, min_len, step, first) only; f must compute every element the
// same whichever range holds it, and is then bit-identical for every thread count. One call
// f(0, n) without a pool or when n is too short.
template <class F>
void parallel_ranges(ThreadPool* pool, std::size_t n, std::size_t min_len, F&& f, std::size_t step = 1,
                     std::size_t first = 0) {
  const int t = pool ? pool->size() : 1;
  const std::size_t units = n > first ? (n - first) / step : 0;
  const std::size_t min_units = std::max<std::size_t>(1, (min_len + step - 1) / step);
  const int chunks = static_cast<int>(std::min<std::size_t>(2 * static_cast<std::size_t>(t), units / min_units));
  if (t < 2 || chunks < 2) {
    f(std::size_t(0), n);
    return;
  }
  auto bound = [&](int c) {
    return c == 0 ? std::size_t(0) : c == chunks ? n : first + step * (units * static_cast<std::size_t>(c) / chunks);
  };
  auto chunk = [&](int c, int) { f(bound(c), bound(c + 1)); };
  pool->run(chunks, chunk);
}

// The first index of an array at p whose address is a multiple of 64 bytes: there, and every
// 64 bytes on, Eigen's vector loop over p as a destination is on packet boundaries. Its head
// and tail run scalar code, which Eigen does not promise to round as its packets; ranges cut
// there (parallel_ranges' first, with step 64 / sizeof(T)) give every element the code it has
// in one pass over the whole array.
template <class T>
std::size_t first_aligned_index(const T* p) {
  const auto mis = reinterpret_cast<std::uintptr_t>(p) % 64;
  return mis == 0 ? 0 : (64 - mis) / sizeof(T);
}

}  // namespace huauv::rl
