// A fixed team of worker threads that share the chunks of one computation (the row or column
// blocks of a GEMM). It belongs to its user (an agent's GemmScratch), never to a static.
//
// Chunks are claimed from a shared counter, so whichever threads are running do the work: on
// a machine busy with other jobs, a worker that is not scheduled yet costs nothing (the caller
// takes its chunks) instead of stalling the product. Which thread runs a chunk may vary; what
// a chunk computes may not (the caller's rule, e.g. rl/gemm.cpp's whole rows or columns).
// Workers spin briefly for the next run (an update issues its GEMMs back to back), then sleep
// on a futex (std::atomic::wait). run() allocates nothing.
#pragma once
#include <atomic>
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

}  // namespace huauv::rl
