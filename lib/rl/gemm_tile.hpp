// What the float and the BF16 GEMM kernels share (gemm.cpp, gemm_bf16.cpp): lane masks, the
// 16 x 16 in-register transpose of their packing, and the store of a micro-tile of fp32
// accumulators into C. Internal linkage on purpose: each kernel file compiles these with its
// own target flags (gemm_bf16.cpp with -mavx512bf16).
#pragma once
#if defined(__x86_64__) && defined(__AVX512F__)
#include <immintrin.h>

#include <cstddef>

namespace huauv::rl {
namespace {

// The first n of 16 lanes (all of them for n >= 16).
inline __mmask16 lanes(int n) { return n >= 16 ? __mmask16(0xFFFF) : static_cast<__mmask16>((1u << n) - 1u); }

// In-register transpose of a 16 x 16 block: on return r[j] holds what was column j.
inline void transpose16(__m512 r[16]) {
  __m512 t[16], u[16], v[16];
  for (int i = 0; i < 16; i += 2) {
    t[i] = _mm512_unpacklo_ps(r[i], r[i + 1]);      // a0 b0 a1 b1 | a4 b4 a5 b5 | ...
    t[i + 1] = _mm512_unpackhi_ps(r[i], r[i + 1]);  // a2 b2 a3 b3 | ...
  }
  for (int i = 0; i < 16; i += 4) {
    u[i] = _mm512_shuffle_ps(t[i], t[i + 2], _MM_SHUFFLE(1, 0, 1, 0));      // a0 b0 c0 d0 | a4..
    u[i + 1] = _mm512_shuffle_ps(t[i], t[i + 2], _MM_SHUFFLE(3, 2, 3, 2));  // a1 b1 c1 d1 | ...
    u[i + 2] = _mm512_shuffle_ps(t[i + 1], t[i + 3], _MM_SHUFFLE(1, 0, 1, 0));
    u[i + 3] = _mm512_shuffle_ps(t[i + 1], t[i + 3], _MM_SHUFFLE(3, 2, 3, 2));
  }
  for (int h = 0; h < 16; h += 8)
    for (int j = 0; j < 4; ++j) {
      v[h + j] = _mm512_shuffle_f32x4(u[h + j], u[h + j + 4], 0x88);
      v[h + j + 4] = _mm512_shuffle_f32x4(u[h + j], u[h + j + 4], 0xdd);
    }
  for (int j = 0; j < 8; ++j) {
    r[j] = _mm512_shuffle_f32x4(v[j], v[j + 8], 0x88);
    r[j + 8] = _mm512_shuffle_f32x4(v[j], v[j + 8], 0xdd);
  }
}

// C[0:mr, 0:nr] = acc (+ C when accumulate), column-major with leading dimension ldc; acc holds
// kMV vectors of 16 rows for each of kNR columns. Always inlined: the accumulators must stay in
// registers.
template <int kMV, int kNR>
__attribute__((always_inline)) inline void store_tile(__m512 (&acc)[kMV][kNR], float* c, int ldc, int mr, int nr,
                                                      bool accumulate) {
  if (mr == 16 * kMV && nr == kNR) {
    for (int j = 0; j < kNR; ++j) {
      float* cj = c + static_cast<std::size_t>(j) * ldc;
      for (int v = 0; v < kMV; ++v) {
        __m512 x = acc[v][j];
        if (accumulate) x = _mm512_add_ps(x, _mm512_loadu_ps(cj + 16 * v));
        _mm512_storeu_ps(cj + 16 * v, x);
      }
    }
    return;
  }
  for (int j = 0; j < nr; ++j) {
    float* cj = c + static_cast<std::size_t>(j) * ldc;
    for (int v = 0; v < kMV; ++v) {
      const __mmask16 mk = lanes(mr - 16 * v > 0 ? mr - 16 * v : 0);
      __m512 x = acc[v][j];
      if (accumulate) x = _mm512_add_ps(x, _mm512_maskz_loadu_ps(mk, cj + 16 * v));
      _mm512_mask_storeu_ps(cj + 16 * v, mk, x);
    }
  }
}

}  // namespace
}  // namespace huauv::rl
#endif
