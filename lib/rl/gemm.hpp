// Dense matrix product for the networks: C = op(A) op(B) (+ C), column-major, no allocation.
//
// float: a packed, cache-blocked GEMM with an AVX-512 64x6 register micro-kernel (lib/rl/gemm.cpp;
// its packing buffers live in a caller-owned GemmScratch instead of being malloc'ed per
// product). Without AVX-512 it falls back to Eigen.
// double: Eigen (used by the gradient-check tests only).
//
// Results are deterministic for a given binary and shape: the k-summation order depends only on
// (m, n, k), never on timing or threads. With GemmScratch::set_threads(N) the large float
// products run on N threads, each computing a block of whole rows or columns of C (never a
// share of k), so every element is summed in the same order: bit-identical for every N.
//
// BF16 (GemmScratch::set_precision(GemmPrecision::bf16), agent.precision: bf16): the blocked
// products (m > 16 rows and n > 1 columns: every hidden layer's forward, weight-gradient and
// input-gradient product) round both inputs to BF16, nearest even, and accumulate in fp32 with
// AVX512_BF16's VDPBF16PS (rl/gemm_bf16.cpp). The small-m and matrix-vector products (output
// layers with <= 16 rows, batch-1 acting) stay fp32. Deterministic and thread-count independent
// as fp32 (the same row/column split). Only where gemm_bf16_available(): there is no fallback.
#pragma once
#include <cstddef>
#include <memory>
#include <vector>

namespace huauv::rl {

enum class Op { N, T };  // op(X) = X or X^T

// Precision of the inputs of the blocked float products (accumulation is fp32 in both).
enum class GemmPrecision { fp32, bf16 };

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
  // The pool, or nullptr on one thread (for the element-wise work: parallel_ranges).
  ThreadPool* pool_ptr() { return pool_.get(); }
  // fp32 (default) or bf16; the thread slots follow. bf16 throws std::invalid_argument unless
  // gemm_bf16_available().
  void set_precision(GemmPrecision p);
  GemmPrecision precision() const { return precision_; }
  // Buffers of thread slot p of the pool (0, the calling thread: these).
  GemmScratch& part(int p) { return p == 0 ? *this : *parts_[static_cast<std::size_t>(p - 1)]; }

 private:
  float* a_ = nullptr;
  float* b_ = nullptr;
  GemmPrecision precision_ = GemmPrecision::fp32;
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
// True when this binary has the BF16 kernel and this CPU runs it (AVX512F, BW, BF16; the
// environment variable HUAUV_GEMM_NO_BF16=1 makes it false, for the tests of the refusal).
bool gemm_bf16_available();
// The kernel that the blocked products of this precision run: "avx512" or "eigen" (fp32),
// "avx512_bf16" (bf16, where available; else "unavailable"). Recorded with the runs.
const char* gemm_kernel_name(GemmPrecision p);

}  // namespace huauv::rl
