// GCC 12 reports false -Wmaybe-uninitialized inside its own AVX-512 intrinsics as inlined into
// Eigen kernels (GCC PR 105593); silence that one warning for this file.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include "rl/gemm.hpp"

#include "rl/gemm_bf16.hpp"
#include "rl/thread_pool.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <new>
#include <stdexcept>

#if defined(__AVX512F__)
#include <immintrin.h>
#define HUAUV_GEMM_AVX512 1
#include "rl/gemm_tile.hpp"
#endif

namespace huauv::rl {

namespace {

// Blocking (BLIS loop order jc -> pc -> ic -> jr -> ir). Micro-tile 64 x 6: 24 accumulators
// + 4 A vectors + 1 broadcast of the 32 zmm registers; per k step 4 loads and 6 broadcasts feed
// 24 FMAs. (32 x 12 measures the same on 512-wide layers but wastes more on the 26/29-wide
// first-layer gradients.) The B micro-panel (KC x NR, 6 KiB) stays in L1, the packed A block
// (MC x KC, 256 KiB) in L2.
constexpr int kMV = 4;  // 16-float vectors per micro-tile column
constexpr int kMR = 16 * kMV;
constexpr int kNR = 6;
constexpr int kKC = 256;
constexpr int kMC = 256;  // multiple of kMR (the A buffer holds whole panels)
constexpr int kNC = 516;  // multiple of kNR
constexpr int kSmallM = 16;  // m at or below this uses the small-m sweeps
static_assert(kMC % kMR == 0 && kNC % kNR == 0 && kMC > 0 && kNC > 0);

constexpr std::size_t kABytes = sizeof(float) * kMC * kKC;
constexpr std::size_t kBBytes = sizeof(float) * kKC * kNC;
// The BF16 kernel packs into the same buffers, and splits C into the same micro-panels.
static_assert(kABytes >= detail::kBf16ABytes && kBBytes >= detail::kBf16BBytes);
static_assert(detail::kBf16MR == kMR && detail::kBf16NR == kNR);

template <class T>
using MatMap = Eigen::Map<Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>, 0, Eigen::OuterStride<>>;
template <class T>
using CMatMap = Eigen::Map<const Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>, 0, Eigen::OuterStride<>>;

template <class T>
void gemm_eigen(Op ta, Op tb, int m, int n, int k, const T* A, int lda, const T* B, int ldb, T* C,
                int ldc, bool accumulate) {
  MatMap<T> c(C, m, n, Eigen::OuterStride<>(ldc));
  if (k == 0) {
    if (!accumulate) c.setZero();
    return;
  }
  const CMatMap<T> a(A, ta == Op::N ? m : k, ta == Op::N ? k : m, Eigen::OuterStride<>(lda));
  const CMatMap<T> b(B, tb == Op::N ? k : n, tb == Op::N ? n : k, Eigen::OuterStride<>(ldb));
  auto run = [&](const auto& pa, const auto& pb) {
    if (accumulate)
      c.noalias() += pa * pb;
    else
      c.noalias() = pa * pb;
  };
  if (ta == Op::N && tb == Op::N) run(a, b);
  if (ta == Op::N && tb == Op::T) run(a, b.transpose());
  if (ta == Op::T && tb == Op::N) run(a.transpose(), b);
  if (ta == Op::T && tb == Op::T) run(a.transpose(), b.transpose());
}

#if HUAUV_GEMM_AVX512

float* aligned_floats(std::size_t bytes) {
  void* p = std::aligned_alloc(64, bytes);
  if (!p) throw std::bad_alloc();
  return static_cast<float*>(p);
}

// Split `total` into ceil(total/max) near-equal blocks, each a multiple of `unit` (but the last).
int block_size(int total, int max, int unit) {
  const int nblocks = (total + max - 1) / max;
  int b = (total + nblocks - 1) / nblocks;
  b = (b + unit - 1) / unit * unit;
  return std::min(b, max);
}

// Transposing pack: `rows` (<= 16) contiguous source vectors src + i*ld, each read over kc
// elements, written as dst[p*dst_ld + i] for p < kc, i < width (zero for i >= rows).
inline void pack_transposed(const float* src, std::size_t ld, int rows, int kc, float* dst, int dst_ld, int width) {
  const __mmask16 wmask = lanes(width);
  __m512 r[16];
  for (int p = 0; p < kc; p += 16) {
    const int len = std::min(16, kc - p);
    const __mmask16 m = lanes(len);
    for (int i = 0; i < 16; ++i)
      r[i] = i < rows ? _mm512_maskz_loadu_ps(m, src + i * ld + p) : _mm512_setzero_ps();
    transpose16(r);
    for (int q = 0; q < len; ++q) _mm512_mask_storeu_ps(dst + static_cast<std::size_t>(p + q) * dst_ld, wmask, r[q]);
  }
}

// Pack op(A)[i0:i0+mc, p0:p0+kc] into mc/kMR panels; panel layout [k][kMR], zero-padded rows.
void pack_a(Op ta, const float* A, int lda, int i0, int mc, int p0, int kc, float* dst) {
  for (int i = 0; i < mc; i += kMR) {
    const int mr = std::min(kMR, mc - i);
    float* d = dst + static_cast<std::size_t>(i) * kc;
    if (ta == Op::N) {
      const float* src = A + static_cast<std::size_t>(p0) * lda + i0 + i;
      if (mr == kMR) {
        for (int p = 0; p < kc; ++p, src += lda, d += kMR)
          for (int v = 0; v < kMV; ++v) _mm512_store_ps(d + 16 * v, _mm512_loadu_ps(src + 16 * v));
      } else {
        __mmask16 mk[kMV];
        for (int v = 0; v < kMV; ++v) mk[v] = lanes(std::max(mr - 16 * v, 0));
        for (int p = 0; p < kc; ++p, src += lda, d += kMR)
          for (int v = 0; v < kMV; ++v) _mm512_store_ps(d + 16 * v, _mm512_maskz_loadu_ps(mk[v], src + 16 * v));
      }
    } else {
      // op(A)(r, p) = A[p + r*lda]: rows of op(A) are contiguous; transpose 16 at a time.
      const std::size_t ld = static_cast<std::size_t>(lda);
      const float* src = A + static_cast<std::size_t>(i0 + i) * ld + p0;
      for (int v = 0; v < kMV; ++v)
        pack_transposed(src + 16 * v * ld, ld, std::clamp(mr - 16 * v, 0, 16), kc, d + 16 * v, kMR, 16);
    }
  }
}

// Pack op(B)[p0:p0+kc, j0:j0+nc] into nc/kNR panels; panel layout [k][kNR], zero-padded columns.
void pack_b(Op tb, const float* B, int ldb, int p0, int kc, int j0, int nc, float* dst) {
  for (int j = 0; j < nc; j += kNR) {
    const int nr = std::min(kNR, nc - j);
    float* d = dst + static_cast<std::size_t>(j) * kc;
    if (tb == Op::N) {
      // op(B)(p, c) = B[p + c*ldb]: columns are contiguous; transpose them.
      const std::size_t ld = static_cast<std::size_t>(ldb);
      pack_transposed(B + static_cast<std::size_t>(j0 + j) * ld + p0, ld, nr, kc, d, kNR, kNR);
    } else {
      // op(B)(p, c) = B[c + p*ldb]
      const float* src = B + static_cast<std::size_t>(p0) * ldb + j0 + j;
      const __mmask16 m = lanes(nr), w = lanes(kNR);
      for (int p = 0; p < kc; ++p, src += ldb, d += kNR)
        _mm512_mask_storeu_ps(d, w, _mm512_maskz_loadu_ps(m, src));
    }
  }
}

// C[mr x nr] (+)= Apanel[kMR x kc] * Bpanel[kc x kNR]. Kept out of line: inlined into the
// macro-kernel, GCC's register allocation of the 24 accumulators degrades badly (3x slower).
__attribute__((noinline)) void micro_kernel(int kc, const float* __restrict a,
                                            const float* __restrict b, float* c, int ldc,
                                            bool accumulate, int mr, int nr) {
  __m512 acc[kMV][kNR];
  for (int v = 0; v < kMV; ++v)
    for (int j = 0; j < kNR; ++j) acc[v][j] = _mm512_setzero_ps();
  for (int p = 0; p < kc; ++p) {
    __m512 av[kMV];
    for (int v = 0; v < kMV; ++v) av[v] = _mm512_load_ps(a + p * kMR + 16 * v);
    const float* bp = b + p * kNR;
    for (int j = 0; j < kNR; ++j) {
      const __m512 bj = _mm512_set1_ps(bp[j]);
      for (int v = 0; v < kMV; ++v) acc[v][j] = _mm512_fmadd_ps(av[v], bj, acc[v][j]);
    }
  }
  store_tile<kMV, kNR>(acc, c, ldc, mr, nr, accumulate);
}

// M rows at a time, U independent accumulators per row (the FMA latency chain of a single
// accumulator would otherwise bound the M = 1 case). Index-based order, no address dependence.
template <int M, int U>
void small_m_dot_rows(int n, int k, int kp, const float* at, const float* B, int ldb, float* C,
                      int ldc, bool accumulate) {
  const int kfull = k / 16 * 16;
  const int kunroll = k / (16 * U) * (16 * U);
  const __mmask16 tail = static_cast<__mmask16>((1u << (k - kfull)) - 1u);
  for (int j = 0; j < n; ++j) {
    const float* bj = B + static_cast<std::size_t>(j) * ldb;
    __m512 acc[M][U];
    for (int i = 0; i < M; ++i)
      for (int u = 0; u < U; ++u) acc[i][u] = _mm512_setzero_ps();
    int p = 0;
    for (; p < kunroll; p += 16 * U)
      for (int u = 0; u < U; ++u) {
        const __m512 b = _mm512_loadu_ps(bj + p + 16 * u);
        for (int i = 0; i < M; ++i)
          acc[i][u] = _mm512_fmadd_ps(_mm512_load_ps(at + static_cast<std::size_t>(i) * kp + p + 16 * u), b, acc[i][u]);
      }
    for (; p < kfull; p += 16) {
      const __m512 b = _mm512_loadu_ps(bj + p);
      for (int i = 0; i < M; ++i)
        acc[i][0] = _mm512_fmadd_ps(_mm512_load_ps(at + static_cast<std::size_t>(i) * kp + p), b, acc[i][0]);
    }
    if (tail) {
      const __m512 b = _mm512_maskz_loadu_ps(tail, bj + kfull);
      for (int i = 0; i < M; ++i)
        acc[i][0] = _mm512_fmadd_ps(_mm512_load_ps(at + static_cast<std::size_t>(i) * kp + kfull), b, acc[i][0]);
    }
    float* cj = C + static_cast<std::size_t>(j) * ldc;
    for (int i = 0; i < M; ++i) {
      __m512 t = acc[i][0];
      for (int u = 1; u < U; ++u) t = _mm512_add_ps(t, acc[i][u]);
      const float v = _mm512_reduce_add_ps(t);
      cj[i] = accumulate ? cj[i] + v : v;
    }
  }
}

// Small m (output layers: 1..16 rows). Memory-bound sweeps over B instead of packing it.
// Dot form (op(B) contiguous along k): C(i, j) = <opA(i, :), B(:, j)>, opA rows made contiguous;
// rows are done in groups of 8/4/2/1 so the accumulators stay in registers.
void gemm_small_m_dot(Op ta, int m, int n, int k, const float* A, int lda, const float* B,
                      int ldb, float* C, int ldc, bool accumulate, GemmScratch& s) {
  float* at = s.a();  // m x k rows, row stride kp (padded to 16)
  const int kp = (k + 15) / 16 * 16;
  for (int i = 0; i < m; ++i) {
    float* row = at + static_cast<std::size_t>(i) * kp;
    if (ta == Op::N)
      for (int p = 0; p < k; ++p) row[p] = A[i + static_cast<std::size_t>(p) * lda];
    else
      std::memcpy(row, A + static_cast<std::size_t>(i) * lda, sizeof(float) * k);
    for (int p = k; p < kp; ++p) row[p] = 0.0f;
  }
  for (int i0 = 0; i0 < m;) {
    const int r = m - i0;
    const float* a = at + static_cast<std::size_t>(i0) * kp;
    float* c = C + i0;
    if (r >= 8) {
      small_m_dot_rows<8, 1>(n, k, kp, a, B, ldb, c, ldc, accumulate);
      i0 += 8;
    } else if (r >= 4) {
      small_m_dot_rows<4, 2>(n, k, kp, a, B, ldb, c, ldc, accumulate);
      i0 += 4;
    } else if (r >= 2) {
      small_m_dot_rows<2, 4>(n, k, kp, a, B, ldb, c, ldc, accumulate);
      i0 += 2;
    } else {
      small_m_dot_rows<1, 4>(n, k, kp, a, B, ldb, c, ldc, accumulate);
      i0 += 1;
    }
  }
}

// Axpy form (op(B) contiguous along n): C^T(:, i) += opA(i, p) * opB(p, :), accumulated in
// scratch, then written out.
void gemm_small_m_axpy(Op ta, int m, int n, int k, const float* A, int lda, const float* B,
                       int ldb, float* C, int ldc, bool accumulate, GemmScratch& s) {
  float* ct = s.a();  // m rows of length n
  std::memset(ct, 0, sizeof(float) * static_cast<std::size_t>(m) * n);
  for (int p = 0; p < k; ++p) {
    const float* __restrict bp = B + static_cast<std::size_t>(p) * ldb;
    for (int i = 0; i < m; ++i) {
      const float a = ta == Op::N ? A[i + static_cast<std::size_t>(p) * lda]
                                  : A[p + static_cast<std::size_t>(i) * lda];
      float* __restrict row = ct + static_cast<std::size_t>(i) * n;
      for (int j = 0; j < n; ++j) row[j] += a * bp[j];
    }
  }
  for (int j = 0; j < n; ++j) {
    float* cj = C + static_cast<std::size_t>(j) * ldc;
    for (int i = 0; i < m; ++i) {
      const float v = ct[static_cast<std::size_t>(i) * n + j];
      cj[i] = accumulate ? cj[i] + v : v;
    }
  }
}

void gemm_avx512(Op ta, Op tb, int m, int n, int k, const float* A, int lda, const float* B,
                 int ldb, float* C, int ldc, bool accumulate, GemmScratch& s) {
  const int nc_max = block_size(n, kNC, kNR);
  const int kc_max = block_size(k, kKC, 1);
  const int mc_max = block_size(m, kMC, kMR);
  for (int j0 = 0; j0 < n; j0 += nc_max) {
    const int nc = std::min(nc_max, n - j0);
    for (int p0 = 0; p0 < k; p0 += kc_max) {
      const int kc = std::min(kc_max, k - p0);
      const bool acc = accumulate || p0 > 0;
      pack_b(tb, B, ldb, p0, kc, j0, nc, s.b());
      for (int i0 = 0; i0 < m; i0 += mc_max) {
        const int mc = std::min(mc_max, m - i0);
        pack_a(ta, A, lda, i0, mc, p0, kc, s.a());
        for (int j = 0; j < nc; j += kNR) {
          const float* bp = s.b() + static_cast<std::size_t>(j) * kc;
          float* cj = C + static_cast<std::size_t>(j0 + j) * ldc + i0;
          const int nr = std::min(kNR, nc - j);
          for (int i = 0; i < mc; i += kMR)
            micro_kernel(kc, s.a() + static_cast<std::size_t>(i) * kc, bp, cj + i, ldc, acc,
                         std::min(kMR, mc - i), nr);
        }
      }
    }
  }
}

// One thread's blocked product in the scratch's precision (the buffers of `buf`).
void gemm_blocked(GemmPrecision prec, Op ta, Op tb, int m, int n, int k, const float* A, int lda, const float* B,
                  int ldb, float* C, int ldc, bool accumulate, GemmScratch& buf) {
  if (prec == GemmPrecision::bf16)
    detail::gemm_bf16_block(ta == Op::T, tb == Op::T, m, n, k, A, lda, B, ldb, C, ldc, accumulate, buf.a(), buf.b());
  else
    gemm_avx512(ta, tb, m, n, k, A, lda, B, ldb, C, ldc, accumulate, buf);
}

// Products below this many FLOPs stay on one thread (a dispatch costs microseconds).
constexpr double kParallelFlops = 1e6;
// Chunks per thread. Each chunk packs the shared operand again; two a thread (to absorb a thread
// that a shared machine does not schedule) cost 8 % of the DDPG and 6 % of the SAC bf16 update
// at 2 threads on a quiet machine, and 10 % of the BF16 GEMM (docs/speed.md).
constexpr int kChunksPerThread = 1;

// gemm_avx512 on s.threads() threads: C split into chunks of whole micro-panels of rows (kMR)
// or of columns (kNR), whichever gives the shorter critical path (ties: the longer dimension,
// which packs less twice). Each chunk is the same blocked loop over the full k with the same
// kc blocks (block_size(k) depends on k only), so every element is bit-identical to one thread
// whichever thread runs it.
void gemm_avx512_threads(Op ta, Op tb, int m, int n, int k, const float* A, int lda, const float* B,
                         int ldb, float* C, int ldc, bool accumulate, GemmScratch& s) {
  const int t = s.threads();
  if (t > 1 && 2.0 * m * n * k >= kParallelFlops) {
    const int mp = (m + kMR - 1) / kMR, np = (n + kNR - 1) / kNR;
    const int want = t * kChunksPerThread;
    const int chunks_m = std::min(want, mp), chunks_n = std::min(want, np);
    // critical path: the panels of the largest chunks, ceil(chunks / t) after each other
    auto path = [t](int panels, int chunks) { return static_cast<long>((panels + chunks - 1) / chunks) * ((chunks + t - 1) / t); };
    const long work_m = path(mp, chunks_m) * kMR * np * kNR;
    const long work_n = path(np, chunks_n) * kNR * mp * kMR;
    const bool split_m = work_m < work_n || (work_m == work_n && m >= n);
    const int chunks = split_m ? chunks_m : chunks_n;
    if (chunks > 1) {
      const std::size_t la = static_cast<std::size_t>(lda), lb = static_cast<std::size_t>(ldb);
      const std::size_t lc = static_cast<std::size_t>(ldc);
      auto chunk = [&](int c, int slot) {
        if (split_m) {
          const int i0 = mp * c / chunks * kMR, i1 = std::min(m, mp * (c + 1) / chunks * kMR);
          const float* a = A + (ta == Op::N ? static_cast<std::size_t>(i0) : i0 * la);
          gemm_blocked(s.precision(), ta, tb, i1 - i0, n, k, a, lda, B, ldb, C + i0, ldc, accumulate, s.part(slot));
        } else {
          const int j0 = np * c / chunks * kNR, j1 = std::min(n, np * (c + 1) / chunks * kNR);
          const float* b = B + (tb == Op::N ? j0 * lb : static_cast<std::size_t>(j0));
          gemm_blocked(s.precision(), ta, tb, m, j1 - j0, k, A, lda, b, ldb, C + j0 * lc, ldc, accumulate, s.part(slot));
        }
      };
      s.pool().run(chunks, chunk);
      return;
    }
  }
  gemm_blocked(s.precision(), ta, tb, m, n, k, A, lda, B, ldb, C, ldc, accumulate, s);
}

#endif  // HUAUV_GEMM_AVX512

}  // namespace

GemmScratch::GemmScratch() {
#if HUAUV_GEMM_AVX512
  a_ = aligned_floats(kABytes);
  try {
    b_ = aligned_floats(kBBytes);
  } catch (...) {
    std::free(a_);
    throw;
  }
#endif
}

GemmScratch::~GemmScratch() {
  pool_.reset();  // joins the workers before their buffers go
  std::free(a_);
  std::free(b_);
}

void GemmScratch::set_threads(int threads) {
  if (threads < 1) throw std::invalid_argument("GemmScratch::set_threads: threads must be at least 1");
  if (threads == this->threads()) return;
  pool_.reset();
  parts_.clear();
#if HUAUV_GEMM_AVX512
  if (threads == 1) return;
  for (int p = 1; p < threads; ++p) {
    parts_.push_back(std::make_unique<GemmScratch>());
    parts_.back()->precision_ = precision_;
  }
  pool_ = std::make_unique<ThreadPool>(threads);
#endif
}

void GemmScratch::set_precision(GemmPrecision p) {
  if (p == GemmPrecision::bf16 && !gemm_bf16_available())
    throw std::invalid_argument("GemmScratch::set_precision: bf16 needs a CPU with AVX512_BF16 and a binary built with it");
  precision_ = p;
  for (auto& part : parts_) part->precision_ = p;
}

bool gemm_bf16_available() {
#if HUAUV_GEMM_AVX512
  return detail::gemm_bf16_supported();
#else
  return false;
#endif
}

const char* gemm_kernel_name(GemmPrecision p) {
  if (p == GemmPrecision::bf16) return gemm_bf16_available() ? "avx512_bf16" : "unavailable";
  return gemm_uses_avx512() ? "avx512" : "eigen";
}

bool gemm_uses_avx512() {
#if HUAUV_GEMM_AVX512
  return true;
#else
  return false;
#endif
}

void gemm(Op ta, Op tb, int m, int n, int k, const float* A, int lda, const float* B, int ldb,
          float* C, int ldc, bool accumulate, GemmScratch& scratch) {
  if (m <= 0 || n <= 0) return;
#if HUAUV_GEMM_AVX512
  if (k == 0) {
    gemm_eigen(ta, tb, m, n, k, A, lda, B, ldb, C, ldc, accumulate);
    return;
  }
  const auto flip = [](Op o) { return o == Op::N ? Op::T : Op::N; };
  if (n == 1 && m > 1) {
    // Matrix-vector: C^T (1 x m) = op(B)^T op(A)^T through the small-m sweeps. (Eigen's GEMV
    // is avoided: it peels its vector loops by address, so its rounding would depend on where
    // the operands happen to be allocated, and a reloaded agent would drift from the original.)
    gemm(flip(tb), flip(ta), 1, m, k, B, ldb, A, lda, C, 1, accumulate, scratch);
  } else if (m <= kSmallM && tb == Op::N && m * ((k + 15) / 16 * 16) <= kMC * kKC) {
    gemm_small_m_dot(ta, m, n, k, A, lda, B, ldb, C, ldc, accumulate, scratch);
  } else if (m <= kSmallM && tb == Op::T && m * n <= kMC * kKC) {
    gemm_small_m_axpy(ta, m, n, k, A, lda, B, ldb, C, ldc, accumulate, scratch);
  } else {
    gemm_avx512_threads(ta, tb, m, n, k, A, lda, B, ldb, C, ldc, accumulate, scratch);
  }
#else
  (void)scratch;
  if (n == 1) {
    // Matrix-vector with an index-only summation order (Eigen's GEMV peels by address).
    const std::size_t sb = tb == Op::N ? 1 : static_cast<std::size_t>(ldb);
    if (!accumulate) std::fill(C, C + m, 0.0f);
    if (ta == Op::N) {
      for (int p = 0; p < k; ++p) {
        const float bp = B[p * sb];
        const float* a = A + static_cast<std::size_t>(p) * lda;
        for (int i = 0; i < m; ++i) C[i] += a[i] * bp;
      }
    } else {
      for (int i = 0; i < m; ++i) {
        const float* a = A + static_cast<std::size_t>(i) * lda;
        float acc = 0.0f;
        for (int p = 0; p < k; ++p) acc += a[p] * B[p * sb];
        C[i] += acc;
      }
    }
    return;
  }
  gemm_eigen(ta, tb, m, n, k, A, lda, B, ldb, C, ldc, accumulate);
#endif
}

void gemm(Op ta, Op tb, int m, int n, int k, const double* A, int lda, const double* B, int ldb,
          double* C, int ldc, bool accumulate, GemmScratch&) {
  if (m <= 0 || n <= 0) return;
  gemm_eigen(ta, tb, m, n, k, A, lda, B, ldb, C, ldc, accumulate);
}

}  // namespace huauv::rl
