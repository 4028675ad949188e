// Dense matrix product for the networks: C = op(A) op(B) (+ C), column-major, no allocation.
//
// float: a packed, cache-blocked GEMM with an AVX-512 32x12 register micro-kernel (about 1.3x
// Eigen 3.4's 48x4 kernel on this CPU, and its packing buffers live in a caller-owned
// GemmScratch instead of being malloc'ed per product). Without AVX-512 it falls back to Eigen.
// double: Eigen (used by the gradient-check tests only).
//
// Results are deterministic for a given binary and shape: the k-summation order depends only on
// (m, n, k), never on timing or threads. With GemmScratch::set_threads(N) the large float
// products run on N threads, each computing a block of whole rows or columns of C (never a
// share of k), so every element is summed in the same order: bit-identical for every N.
#pragma once
#include <cstddef>
#include <memory>
#include <vector>

namespace huauv::rl {

enum class Op { N, T };  // op(X) = X or X^T

class ThreadPool;

// Packing buffers for one thread, and optionally a team of threads for the large products (with
// their own buffers). Cheap to keep one per agent; not thread-safe to share.
class GemmScratch {
 public:
  GemmScratch();
  ~GemmScratch();
  GemmScratch(const GemmScratch&) = delete;
  GemmScratch& operator=(const GemmScratch&) = delete;
  float* a() { return a_; }
  float* b() { return b_; }

  // threads >= 1 (1: the calling thread only, no pool). Without AVX-512 the products stay on
  // the calling thread (Eigen's blocking would change the rounding with the split).
  void set_threads(int threads);
  int threads() const { return static_cast<int>(parts_.size()) + 1; }
  ThreadPool& pool() { return *pool_; }
  // Buffers of thread slot p of the pool (0, the calling thread: these).
  GemmScratch& part(int p) { return p == 0 ? *this : *parts_[static_cast<std::size_t>(p - 1)]; }

 private:
  float* a_ = nullptr;
  float* b_ = nullptr;
  std::unique_ptr<ThreadPool> pool_;
  std::vector<std::unique_ptr<GemmScratch>> parts_;
};

// C[m x n] (leading dimension ldc) = op(A)[m x k] * op(B)[k x n]  (+ C when accumulate).
// A is stored m x k (lda >= m) for Op::N and k x m (lda >= k) for Op::T; likewise B.
// k == 0 gives C = 0 (or C unchanged when accumulating).
void gemm(Op ta, Op tb, int m, int n, int k, const float* A, int lda, const float* B, int ldb,
          float* C, int ldc, bool accumulate, GemmScratch& scratch);
void gemm(Op ta, Op tb, int m, int n, int k, const double* A, int lda, const double* B, int ldb,
          double* C, int ldc, bool accumulate, GemmScratch& scratch);

// True when the float path uses the AVX-512 kernel (else Eigen).
bool gemm_uses_avx512();

}  // namespace huauv::rl
