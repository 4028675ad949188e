// Adam (Kingma & Ba 2015) with PyTorch's semantics, optional global-norm gradient clipping,
// and Polyak (soft) target averaging.
#pragma once
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "common/serialize.hpp"
#include "rl/thread_pool.hpp"

namespace huauv::rl {

template <class T>
class Adam {
 public:
  struct Block {
    T* param;
    const T* grad;
    std::size_t n;
  };

  static constexpr std::size_t kChunk = 1024;  // a piece: keeps its three passes in L1
  static constexpr std::size_t kMinPieces = 16;  // per range of a thread (docs/speed.md, Threads)

  Adam() = default;
  // clip > 0: rescale the gradients so their global L2 norm (over all blocks) is at most clip,
  // as torch.nn.utils.clip_grad_norm_ does (coefficient clip / (norm + 1e-6), capped at 1).
  Adam(std::vector<Block> blocks, double lr, double clip = 0.0, double beta1 = 0.9,
       double beta2 = 0.999, double eps = 1e-8)
      : blocks_(std::move(blocks)), lr_(lr), clip_(clip), beta1_(beta1), beta2_(beta2), eps_(eps) {
    std::size_t total = 0;
    for (const auto& b : blocks_) {
      total += b.n;
      pieces_.push_back(pieces_.back() + (b.n + kChunk - 1) / kChunk);
    }
    m_.assign(total, T(0));
    v_.assign(total, T(0));
  }

  // Global L2 norm of the gradients (accumulated in double).
  // Summation order depends on indices only (8 interleaved partial sums), never on addresses.
  double grad_norm() const {
    double s = 0.0;
    for (const auto& b : blocks_) {
      double acc[8] = {0, 0, 0, 0, 0, 0, 0, 0};
      std::size_t i = 0;
      for (; i + 8 <= b.n; i += 8)
        for (int k = 0; k < 8; ++k) {
          const double g = static_cast<double>(b.grad[i + k]);
          acc[k] += g * g;
        }
      for (; i < b.n; ++i) {
        const double g = static_cast<double>(b.grad[i]);
        acc[0] += g * g;
      }
      for (double a : acc) s += a;
    }
    return std::sqrt(s);
  }

  // One step:
  //   g <- c g  (c = min(1, clip / (|g| + 1e-6)) when clipping)
  //   m <- b1 m + (1 - b1) g,   v <- b2 v + (1 - b2) g^2
  //   theta <- theta - lr / (1 - b1^t) * m / (sqrt(v) / sqrt(1 - b2^t) + eps)
  // Returns the gradient norm before clipping (0 when not clipping: not computed).
  // With a pool the kChunk pieces are shared out whole (the norm stays on this thread): each
  // piece runs the same code on the same addresses, so the step is bit-identical for every
  // thread count.
  double step(ThreadPool* pool = nullptr) {
    double norm = 0.0;
    T coef = T(1);
    if (clip_ > 0.0) {
      norm = grad_norm();
      const double c = clip_ / (norm + 1e-6);
      if (c < 1.0) coef = static_cast<T>(c);
    }
    ++t_;
    const double bc1 = 1.0 - std::pow(beta1_, static_cast<double>(t_));
    const double bc2 = 1.0 - std::pow(beta2_, static_cast<double>(t_));
    const T step_size = static_cast<T>(lr_ / bc1);
    const T inv_bc2_sqrt = static_cast<T>(1.0 / std::sqrt(bc2));
    const T b1 = static_cast<T>(beta1_), b2 = static_cast<T>(beta2_);
    const T one_b1 = static_cast<T>(1.0 - beta1_), one_b2 = static_cast<T>(1.0 - beta2_);
    const T eps = static_cast<T>(eps_);
    using Arr = Eigen::Array<T, Eigen::Dynamic, 1>;
    // pieces [q0, q1) of the concatenated blocks
    auto pieces = [&](std::size_t q0, std::size_t q1) {
      std::size_t off = 0;
      for (std::size_t k = 0; k < blocks_.size(); ++k) {
        const auto& blk = blocks_[k];
        for (std::size_t q = std::max(q0, pieces_[k]); q < std::min(q1, pieces_[k + 1]); ++q) {
          const std::size_t i = (q - pieces_[k]) * kChunk;
          const auto len = static_cast<Eigen::Index>(std::min(kChunk, blk.n - i));
          Eigen::Map<Arr> p(blk.param + i, len), m(m_.data() + off + i, len), v(v_.data() + off + i, len);
          const auto g = Eigen::Map<const Arr>(blk.grad + i, len) * coef;
          m = b1 * m + one_b1 * g;
          v = b2 * v + one_b2 * g.square();
          p -= step_size * m / (v.sqrt() * inv_bc2_sqrt + eps);
        }
        off += blk.n;
      }
    };
    parallel_ranges(pool, pieces_.back(), kMinPieces, pieces);
    return norm;
  }

  std::int64_t step_count() const { return t_; }
  double lr() const { return lr_; }
  void set_lr(double lr) { lr_ = lr; }
  std::size_t size() const { return m_.size(); }
  const T* first_moment() const { return m_.data(); }
  const T* second_moment() const { return v_.data(); }

  void save(ByteWriter& w) const {
    w.put<std::int64_t>(t_);
    w.put_array(m_.data(), m_.size());
    w.put_array(v_.data(), v_.size());
  }
  void load(ByteReader& r, const std::string& name) {
    const auto t = r.get<std::int64_t>((name + " Adam step").c_str());
    if (t < 0) throw FormatError("checkpoint " + name + " Adam step count is negative");
    r.get_array(m_.data(), m_.size(), (name + " Adam first moment").c_str());
    r.get_array(v_.data(), v_.size(), (name + " Adam second moment").c_str());
    t_ = t;
  }

 private:
  std::vector<Block> blocks_;
  std::vector<std::size_t> pieces_{0};  // first piece of each block, and the total
  // 64-byte aligned: see Mlp (bit-identical results across objects).
  std::vector<T, Eigen::aligned_allocator<T>> m_, v_;
  std::int64_t t_ = 0;
  double lr_ = 1e-3, clip_ = 0.0, beta1_ = 0.9, beta2_ = 0.999, eps_ = 1e-8;
};

// Polyak averaging's shortest range of a thread (docs/speed.md, Threads).
constexpr std::size_t kPolyakMinLen = 32768;

// Polyak averaging (Lillicrap 2015, Alg. 1): theta' <- tau theta + (1 - tau) theta'.
// With a pool, in ranges cut where Eigen's vector loop over `target` is aligned
// (first_aligned_index), so bit-identical for every thread count.
template <class T>
void polyak_update(T* target, const T* source, std::size_t n, double tau, ThreadPool* pool = nullptr) {
  using Arr = Eigen::Array<T, Eigen::Dynamic, 1>;
  const T a = static_cast<T>(tau), b = static_cast<T>(1.0 - tau);
  auto range = [&](std::size_t i0, std::size_t i1) {
    Eigen::Map<Arr> t(target + i0, static_cast<Eigen::Index>(i1 - i0));
    const Eigen::Map<const Arr> s(source + i0, static_cast<Eigen::Index>(i1 - i0));
    t = a * s + b * t;
  };
  parallel_ranges(pool, n, kPolyakMinLen, range, 64 / sizeof(T), first_aligned_index(target));
}

}  // namespace huauv::rl
