// BF16 GEMM block kernel (AVX512_BF16): see rl/gemm_bf16.hpp and rl/gemm.hpp.
//
// Compiled with -mavx512f -mavx512bw -mavx512bf16 (lib/CMakeLists.txt). Packing rounds every
// input to BF16 with VCVTNE2PS2BF16 (round to nearest even; denormal inputs read as zero) and
// stores pairs of consecutive k as one 32-bit lane, (k even: low half, k odd: high half); the
// micro-kernel is the fp32 kernel's 64 x 6 tile with VDPBF16PS, which adds both products of a
// pair to an fp32 accumulator: half the instructions of fp32 FMAs for the same k.
//
// No std:: templates here (see the header): the helpers are in an unnamed namespace.
// GCC 12 false -Wmaybe-uninitialized inside its own AVX-512 intrinsics (GCC PR 105593).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include "rl/gemm_bf16.hpp"

#include <cstdint>
#include <cstdlib>

#if defined(__x86_64__) && defined(__AVX512F__) && defined(__AVX512BW__) && defined(__AVX512BF16__)
#include <immintrin.h>

#include "rl/gemm_tile.hpp"
#define HUAUV_GEMM_BF16 1
#endif

namespace huauv::rl::detail {

#if HUAUV_GEMM_BF16

namespace {

constexpr int kMR = kBf16MR, kNR = kBf16NR, kMV = kMR / 16;
static_assert(kMR % 16 == 0 && kBf16MC % kMR == 0 && kBf16NC % kNR == 0 && kBf16KC % 2 == 0);

inline int imin(int a, int b) { return a < b ? a : b; }
inline int imax(int a, int b) { return a > b ? a : b; }
inline int iclamp(int x, int lo, int hi) { return imin(imax(x, lo), hi); }

// Split `total` into ceil(total/max) near-equal blocks, each a multiple of `unit` (but the last).
int block_size(int total, int max, int unit) {
  const int nblocks = (total + max - 1) / max;
  int b = (total + nblocks - 1) / nblocks;
  b = (b + unit - 1) / unit * unit;
  return imin(b, max);
}


// Lane i of the result: (bf16(e[i]) low, bf16(o[i]) high), i.e. one k pair of 16 rows.
inline __m512i pair_up(__m512 e, __m512 o) {
  alignas(64) static const std::uint16_t kInterleave[32] = {0, 16, 1, 17, 2,  18, 3,  19, 4,  20, 5,
                                                            21, 6, 22, 7, 23, 8,  24, 9,  25, 10, 26,
                                                            11, 27, 12, 28, 13, 29, 14, 30, 15, 31};
  const __m512i x = (__m512i)_mm512_cvtne2ps_pbh(o, e);  // BF16 elements 0..15: e, 16..31: o
  return _mm512_permutexvar_epi16(_mm512_load_si512(kInterleave), x);
}

// `rows` (<= 16) source vectors src + i*ld, contiguous along k over kc elements, written as
// k pairs: dst[q*dst_ld + i] = pair q of row i for q < ceil(kc/2), i < width (zero for
// i >= rows, and the odd half of the last pair when kc is odd).
void pack_pairs_transposed(const float* src, std::size_t ld, int rows, int kc, std::uint32_t* dst, int dst_ld,
                           int width) {
  const __mmask16 wmask = lanes(width);
  __m512 r[16];
  for (int p = 0; p < kc; p += 32) {
    const int len = imin(32, kc - p);
    const __mmask16 m0 = lanes(len), m1 = lanes(imax(len - 16, 0));
    for (int i = 0; i < 16; ++i) {
      if (i < rows) {
        const float* s = src + i * ld + p;
        const __m512 lo = _mm512_maskz_loadu_ps(m0, s), hi = _mm512_maskz_loadu_ps(m1, s + 16);
        r[i] = _mm512_castsi512_ps((__m512i)_mm512_cvtne2ps_pbh(hi, lo));  // lane q: k = p+2q, p+2q+1
      } else {
        r[i] = _mm512_setzero_ps();
      }
    }
    transpose16(r);
    const int pairs = (len + 1) / 2;
    for (int q = 0; q < pairs; ++q)
      _mm512_mask_storeu_epi32(dst + static_cast<std::size_t>(p / 2 + q) * dst_ld, wmask, _mm512_castps_si512(r[q]));
  }
}

// op(A)[i0:i0+mc, p0:p0+kc] as mc/kMR panels, each [pair q][kMR rows] of 32-bit lanes.
void pack_a(bool ta_t, const float* A, int lda, int i0, int mc, int p0, int kc, std::uint32_t* dst) {
  const int kq = (kc + 1) / 2;
  for (int i = 0; i < mc; i += kMR) {
    const int mr = imin(kMR, mc - i);
    std::uint32_t* d = dst + static_cast<std::size_t>(i) * kq;
    if (!ta_t) {
      // op(A)(r, p) = A[r + p*lda]: columns contiguous; pair columns p, p+1.
      __mmask16 mk[kMV];
      for (int v = 0; v < kMV; ++v) mk[v] = lanes(imax(mr - 16 * v, 0));
      const float* src = A + static_cast<std::size_t>(p0) * lda + i0 + i;
      for (int q = 0; q < kq; ++q, d += kMR) {
        const float* e = src + static_cast<std::size_t>(2 * q) * lda;
        const bool has_odd = 2 * q + 1 < kc;
        for (int v = 0; v < kMV; ++v) {
          const __m512 ev = _mm512_maskz_loadu_ps(mk[v], e + 16 * v);
          const __m512 ov = has_odd ? _mm512_maskz_loadu_ps(mk[v], e + lda + 16 * v) : _mm512_setzero_ps();
          _mm512_store_si512(d + 16 * v, pair_up(ev, ov));
        }
      }
    } else {
      // op(A)(r, p) = A[p + r*lda]: rows contiguous along k.
      const std::size_t ld = static_cast<std::size_t>(lda);
      const float* src = A + static_cast<std::size_t>(i0 + i) * ld + p0;
      for (int v = 0; v < kMV; ++v)
        pack_pairs_transposed(src + 16 * v * ld, ld, iclamp(mr - 16 * v, 0, 16), kc, d + 16 * v, kMR, 16);
    }
  }
}

// op(B)[p0:p0+kc, j0:j0+nc] as nc/kNR panels, each [pair q][kNR columns] of 32-bit lanes.
void pack_b(bool tb_t, const float* B, int ldb, int p0, int kc, int j0, int nc, std::uint32_t* dst) {
  const int kq = (kc + 1) / 2;
  for (int j = 0; j < nc; j += kNR) {
    const int nr = imin(kNR, nc - j);
    std::uint32_t* d = dst + static_cast<std::size_t>(j) * kq;
    if (!tb_t) {
      // op(B)(p, c) = B[p + c*ldb]: columns contiguous along k.
      const std::size_t ld = static_cast<std::size_t>(ldb);
      pack_pairs_transposed(B + static_cast<std::size_t>(j0 + j) * ld + p0, ld, nr, kc, d, kNR, kNR);
    } else {
      // op(B)(p, c) = B[c + p*ldb]: rows contiguous; pair rows p, p+1.
      const float* src = B + static_cast<std::size_t>(p0) * ldb + j0 + j;
      const __mmask16 m = lanes(nr), w = lanes(kNR);
      for (int q = 0; q < kq; ++q, d += kNR) {
        const float* e = src + static_cast<std::size_t>(2 * q) * ldb;
        const __m512 ev = _mm512_maskz_loadu_ps(m, e);
        const __m512 ov = 2 * q + 1 < kc ? _mm512_maskz_loadu_ps(m, e + ldb) : _mm512_setzero_ps();
        _mm512_mask_storeu_epi32(d, w, pair_up(ev, ov));
      }
    }
  }
}

// C[mr x nr] (+)= Apanel * Bpanel over kq pairs. Out of line for the register allocation of
// the 24 accumulators (as the fp32 kernel).
__attribute__((noinline)) void micro_kernel(int kq, const std::uint32_t* __restrict a,
                                            const std::uint32_t* __restrict b, float* c, int ldc,
                                            bool accumulate, int mr, int nr) {
  __m512 acc[kMV][kNR];
  for (int v = 0; v < kMV; ++v)
    for (int j = 0; j < kNR; ++j) acc[v][j] = _mm512_setzero_ps();
  for (int q = 0; q < kq; ++q) {
    __m512bh av[kMV];
    for (int v = 0; v < kMV; ++v) av[v] = (__m512bh)_mm512_load_si512(a + q * kMR + 16 * v);
    const std::uint32_t* bp = b + q * kNR;
    for (int j = 0; j < kNR; ++j) {
      const __m512bh bj = (__m512bh)_mm512_set1_epi32(static_cast<int>(bp[j]));
      for (int v = 0; v < kMV; ++v) acc[v][j] = _mm512_dpbf16_ps(acc[v][j], av[v], bj);
    }
  }
  store_tile<kMV, kNR>(acc, c, ldc, mr, nr, accumulate);
}

bool cpu_has_bf16() {
  // HUAUV_GEMM_NO_BF16=1 makes this CPU count as one without (the tests of the refusal).
  if (const char* e = std::getenv("HUAUV_GEMM_NO_BF16"); e && *e && *e != '0') return false;
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
         __builtin_cpu_supports("avx512bf16");
}

}  // namespace

bool gemm_bf16_supported() {
  static const bool ok = cpu_has_bf16();
  return ok;
}

void gemm_bf16_block(bool ta_t, bool tb_t, int m, int n, int k, const float* A, int lda, const float* B, int ldb,
                     float* C, int ldc, bool accumulate, void* abuf, void* bbuf) {
  auto* pa = static_cast<std::uint32_t*>(abuf);
  auto* pb = static_cast<std::uint32_t*>(bbuf);
  const int nc_max = block_size(n, kBf16NC, kNR);
  const int kc_max = block_size(k, kBf16KC, 2);
  const int mc_max = block_size(m, kBf16MC, kMR);
  for (int j0 = 0; j0 < n; j0 += nc_max) {
    const int nc = imin(nc_max, n - j0);
    for (int p0 = 0; p0 < k; p0 += kc_max) {
      const int kc = imin(kc_max, k - p0), kq = (kc + 1) / 2;
      const bool acc = accumulate || p0 > 0;
      pack_b(tb_t, B, ldb, p0, kc, j0, nc, pb);
      for (int i0 = 0; i0 < m; i0 += mc_max) {
        const int mc = imin(mc_max, m - i0);
        pack_a(ta_t, A, lda, i0, mc, p0, kc, pa);
        for (int j = 0; j < nc; j += kNR) {
          const std::uint32_t* bp = pb + static_cast<std::size_t>(j) * kq;
          float* cj = C + static_cast<std::size_t>(j0 + j) * ldc + i0;
          const int nr = imin(kNR, nc - j);
          for (int i = 0; i < mc; i += kMR)
            micro_kernel(kq, pa + static_cast<std::size_t>(i) * kq, bp, cj + i, ldc, acc, imin(kMR, mc - i), nr);
        }
      }
    }
  }
}

#else  // no AVX512_BF16 in this compiler or target

bool gemm_bf16_supported() { return false; }

void gemm_bf16_block(bool, bool, int, int, int, const float*, int, const float*, int, float*, int, bool, void*,
                     void*) {
  std::abort();  // unreachable: gemm() checks gemm_bf16_supported() first
}

#endif

}  // namespace huauv::rl::detail
