// The BF16 block kernel behind gemm() when a GemmScratch is set to GemmPrecision::bf16
// (rl/gemm.hpp). Private to lib/rl: gemm.cpp calls it, tests reach it through gemm().
//
// gemm_bf16.cpp is compiled with -mavx512bf16 whatever the rest of the build targets, and holds
// no inline function shared with other files (no std:: templates), so nothing from it can be
// picked by the linker for a CPU that lacks AVX512_BF16; it runs only where
// gemm_bf16_supported() says the CPU has it.
#pragma once
#include <cstddef>

namespace huauv::rl::detail {

// The kernel was compiled into this binary, and this CPU runs it (AVX512F, BW and BF16).
bool gemm_bf16_supported();

// One thread, blocked: C[m x n] (+)= op(A) op(B) with A and B rounded to BF16 (nearest even)
// and fp32 accumulation. abuf and bbuf are GemmScratch::a(), b() (64-byte aligned, at least
// kBf16ABytes and kBf16BBytes). The k summation order depends on k only (pairs of k in sequence, blocks of
// kc of block_size(k)), never on m, n, the offsets or the thread.
// ta_t, tb_t: op(A) = A^T, op(B) = B^T (Op::T); storage as gemm()'s.
void gemm_bf16_block(bool ta_t, bool tb_t, int m, int n, int k, const float* A, int lda, const float* B, int ldb,
                     float* C, int ldc, bool accumulate, void* abuf, void* bbuf);

// Row and column unit of a micro-tile (the same 64 x 6 as the fp32 kernel, so a C split into
// whole micro-panels for threads is the same split).
constexpr int kBf16MR = 64;
constexpr int kBf16NR = 6;
// Blocking: MC x KC of A (256 KiB of BF16, L2) and KC x NC of B; KC counts k, two per pair.
constexpr int kBf16MC = 256;
constexpr int kBf16KC = 512;
constexpr int kBf16NC = 516;
constexpr std::size_t kBf16ABytes = 2u * kBf16MC * kBf16KC;
constexpr std::size_t kBf16BBytes = 2u * kBf16KC * kBf16NC;

}  // namespace huauv::rl::detail
