// Multilayer perceptron with batched forward/backward, templated on the scalar (float for
// training, double for gradient checks).
//
// Layout: column-major, one sample per column. Layer l maps h_l [in_l x n] to
//   z = W_l h_l + b_l,   h_{l+1} = f_l(z)
// with W_l [out_l x in_l]. All parameters live in one flat vector (per layer: W column-major,
// then b), and the gradients in a second vector with the same layout, so optimisers, Polyak
// averaging, clipping and checkpoints work on flat arrays.
//
// Activations and gradients live in an MlpWorkspace preallocated for a maximum batch, so a
// forward/backward pair performs no heap allocation.
#pragma once
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/rng.hpp"
#include "rl/gemm.hpp"
#include "rl/thread_pool.hpp"

namespace huauv::rl {

enum class Activation { identity, relu, tanh };

// Forward passes share a layer's bias and activation over the workspace's threads in column
// ranges of at least this many elements (smaller layers, e.g. the output layers and batch-1
// acting, stay on one thread; docs/speed.md, Threads).
constexpr std::size_t kMinRangeElems = 32768;

template <class T>
using AlignedVector = std::vector<T, Eigen::aligned_allocator<T>>;

template <class T>
class MlpWorkspace;

template <class T>
class Mlp {
 public:
  using Mat = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;
  using Vec = Eigen::Matrix<T, Eigen::Dynamic, 1>;
  using MatMap = Eigen::Map<Mat>;
  using CMatMap = Eigen::Map<const Mat>;
  using VecMap = Eigen::Map<Vec>;
  using CVecMap = Eigen::Map<const Vec>;

  Mlp() = default;
  // sizes = {in, hidden..., out}; `hidden` is applied after every layer but the last.
  Mlp(std::vector<int> sizes, Activation hidden, Activation output)
      : sizes_(std::move(sizes)), hidden_(hidden), output_(output) {
    if (sizes_.size() < 2) throw std::invalid_argument("Mlp needs at least an input and an output size");
    for (int s : sizes_)
      if (s <= 0) throw std::invalid_argument("Mlp layer sizes must be positive");
    std::size_t off = 0;
    for (int l = 0; l + 1 < static_cast<int>(sizes_.size()); ++l) {
      w_off_.push_back(off);
      off += static_cast<std::size_t>(sizes_[l]) * sizes_[l + 1];
      b_off_.push_back(off);
      off += static_cast<std::size_t>(sizes_[l + 1]);
    }
    params_.assign(off, T(0));
    grads_.assign(off, T(0));
  }

  int num_layers() const { return static_cast<int>(sizes_.size()) - 1; }
  int in_dim() const { return sizes_.front(); }
  int out_dim() const { return sizes_.back(); }
  int layer_in(int l) const { return sizes_[l]; }
  int layer_out(int l) const { return sizes_[l + 1]; }
  const std::vector<int>& sizes() const { return sizes_; }
  Activation activation(int l) const { return l + 1 == num_layers() ? output_ : hidden_; }

  std::size_t num_params() const { return params_.size(); }
  T* params() { return params_.data(); }
  const T* params() const { return params_.data(); }
  T* grads() { return grads_.data(); }
  const T* grads() const { return grads_.data(); }
  void zero_grads() { std::fill(grads_.begin(), grads_.end(), T(0)); }

  MatMap weight(int l) { return MatMap(params_.data() + w_off_[l], layer_out(l), layer_in(l)); }
  CMatMap weight(int l) const { return CMatMap(params_.data() + w_off_[l], layer_out(l), layer_in(l)); }
  VecMap bias(int l) { return VecMap(params_.data() + b_off_[l], layer_out(l)); }
  CVecMap bias(int l) const { return CVecMap(params_.data() + b_off_[l], layer_out(l)); }
  MatMap weight_grad(int l) { return MatMap(grads_.data() + w_off_[l], layer_out(l), layer_in(l)); }
  VecMap bias_grad(int l) { return VecMap(grads_.data() + b_off_[l], layer_out(l)); }
  std::size_t weight_offset(int l) const { return w_off_[l]; }
  std::size_t bias_offset(int l) const { return b_off_[l]; }

  // PyTorch nn.Linear default initialisation (kaiming_uniform(a=sqrt 5) for W, which is
  // U(-1/sqrt(in), 1/sqrt(in)), and the same bound for b). Draw order: layer by layer, W
  // column-major, then b.
  void init(Rng& rng) {
    for (int l = 0; l < num_layers(); ++l) {
      const double bound = 1.0 / std::sqrt(static_cast<double>(layer_in(l)));
      T* w = params_.data() + w_off_[l];
      for (std::size_t i = 0; i < static_cast<std::size_t>(layer_in(l)) * layer_out(l); ++i)
        w[i] = static_cast<T>(rng.uniform(-bound, bound));
      T* b = params_.data() + b_off_[l];
      for (int i = 0; i < layer_out(l); ++i) b[i] = static_cast<T>(rng.uniform(-bound, bound));
    }
  }

  bool same_shape(const Mlp& o) const { return sizes_ == o.sizes_; }
  void copy_params_from(const Mlp& o) {
    if (!same_shape(o)) throw std::invalid_argument("Mlp::copy_params_from: shape mismatch");
    params_ = o.params_;
  }

  // Forward pass over the first n columns of ws.input(); writes every layer's activation.
  void forward(MlpWorkspace<T>& ws, int n) const;

  // Backward pass from ws.grad_output() (dL/d output, out x n, overwritten) after forward(ws, n).
  //  param_grads: write dL/dW, dL/db into grads() (added to them when accumulate).
  //  dx_begin..dx_end: input rows whose gradient is written to ws.grad_input() (empty: none).
  void backward(MlpWorkspace<T>& ws, int n, bool param_grads, bool accumulate = false,
                int dx_begin = 0, int dx_end = 0);

 private:
  std::vector<int> sizes_;
  Activation hidden_ = Activation::relu;
  Activation output_ = Activation::identity;
  std::vector<std::size_t> w_off_, b_off_;
  // 64-byte aligned, so Eigen's vectorised loops over them split head/body/tail at the same
  // indices in every object (its alignment peeling is address-dependent), keeping results
  // bit-identical between an agent and its reloaded copy.
  AlignedVector<T> params_, grads_;
};

template <class T>
class MlpWorkspace {
 public:
  using Mat = typename Mlp<T>::Mat;
  using MatMap = typename Mlp<T>::MatMap;

  MlpWorkspace() = default;
  // `scratch` (GEMM packing buffers) may be shared between workspaces used by one thread;
  // when null the workspace owns its own.
  MlpWorkspace(const Mlp<T>& net, int max_batch, GemmScratch* scratch = nullptr)
      : max_batch_(max_batch), sizes_(net.sizes()) {
    if (max_batch <= 0) throw std::invalid_argument("MlpWorkspace: max_batch must be positive");
    if (!scratch) {
      own_ = std::make_unique<GemmScratch>();
      scratch = own_.get();
    }
    scratch_ = scratch;
    for (int s : sizes_) {
      h_.emplace_back(Mat::Zero(s, max_batch));
      g_.emplace_back(Mat::Zero(s, max_batch));
    }
  }

  int max_batch() const { return max_batch_; }
  bool fits(const std::vector<int>& sizes) const { return sizes == sizes_; }
  int num_layers() const { return static_cast<int>(sizes_.size()) - 1; }
  // Column-major, leading dimension = rows; only the first n columns are used.
  T* input() { return h_.front().data(); }
  const T* output() const { return h_.back().data(); }
  T* grad_output() { return g_.back().data(); }
  const T* grad_input() const { return g_.front().data(); }
  MatMap input(int n) { return MatMap(h_.front().data(), sizes_.front(), n); }
  MatMap output(int n) { return MatMap(h_.back().data(), sizes_.back(), n); }
  MatMap grad_output(int n) { return MatMap(g_.back().data(), sizes_.back(), n); }
  MatMap grad_input(int n) { return MatMap(g_.front().data(), sizes_.front(), n); }
  // Activation after layer l-1 (h(0) = input).
  MatMap h(int l, int n) { return MatMap(h_[l].data(), sizes_[l], n); }
  MatMap g(int l, int n) { return MatMap(g_[l].data(), sizes_[l], n); }
  GemmScratch& scratch() { return *scratch_; }

  // Moves columns idx[0..m) (strictly increasing) of every activation and of grad_output to
  // columns 0..m, so a following backward(ws, m) runs on that subset of the batch only.
  void compact_columns(const int* idx, int m) {
    auto move = [&](Mat& x) {
      const auto rows = static_cast<std::size_t>(x.rows());
      for (int i = 0; i < m; ++i)
        if (idx[i] != i) std::copy_n(x.data() + idx[i] * rows, rows, x.data() + i * rows);
    };
    for (auto& h : h_) move(h);
    move(g_.back());
  }

 private:
  int max_batch_ = 0;
  std::vector<int> sizes_;
  std::vector<Mat> h_, g_;
  std::unique_ptr<GemmScratch> own_;
  GemmScratch* scratch_ = nullptr;
};

template <class T>
void Mlp<T>::forward(MlpWorkspace<T>& ws, int n) const {
  if (n > ws.max_batch() || !ws.fits(sizes_))
    throw std::invalid_argument("Mlp::forward: workspace does not fit (batch " + std::to_string(n) + ")");
  for (int l = 0; l < num_layers(); ++l) {
    const int in = layer_in(l), out = layer_out(l);
    auto x = ws.h(l, n);
    auto y = ws.h(l + 1, n);
    gemm(Op::N, Op::N, out, n, in, params_.data() + w_off_[l], out, x.data(), in, y.data(), out,
         false, ws.scratch());
    const auto b = bias(l);
    if (activation(l) == Activation::tanh) {
      // one pass, as before (tanh is only the 3-wide output layers')
      y = (y.colwise() + b).array().tanh().matrix();
      continue;
    }
    // by columns; add and max are exact, so any split gives the same bits
    auto cols = [&](std::size_t j0, std::size_t j1) {
      auto ys = y.middleCols(static_cast<Eigen::Index>(j0), static_cast<Eigen::Index>(j1 - j0));
      if (activation(l) == Activation::relu)
        ys = (ys.colwise() + b).cwiseMax(T(0));
      else
        ys.colwise() += b;
    };
    parallel_ranges(ws.scratch().pool_ptr(), static_cast<std::size_t>(n), (kMinRangeElems + out - 1) / out, cols);
  }
}

template <class T>
void Mlp<T>::backward(MlpWorkspace<T>& ws, int n, bool param_grads, bool accumulate, int dx_begin,
                      int dx_end) {
  if (n > ws.max_batch() || !ws.fits(sizes_))
    throw std::invalid_argument("Mlp::backward: workspace does not fit (batch " + std::to_string(n) + ")");
  for (int l = num_layers() - 1; l >= 0; --l) {
    const int in = layer_in(l), out = layer_out(l);
    auto dz = ws.g(l + 1, n);  // dL/dh_{l+1} -> dL/dz in place
    const auto y = ws.h(l + 1, n);
    if (activation(l) == Activation::tanh) dz.array() *= (T(1) - y.array().square());  // one pass, as before
    // ReLU's derivative and dL/db = sum over the batch of dz (in column order), in one pass on
    // this thread: split by rows it ran slower than one pass (docs/speed.md, Threads). Plain
    // loops: the same operations as Eigen's `db += dz.col(j)` per column, at less cost.
    const bool relu = activation(l) == Activation::relu;
    if (param_grads && !accumulate) bias_grad(l).setZero();
    T* __restrict db = grads_.data() + b_off_[l];
    for (int j = 0; j < n && (relu || param_grads); ++j) {
      T* __restrict d = dz.data() + static_cast<std::size_t>(j) * out;
      const T* __restrict yj = y.data() + static_cast<std::size_t>(j) * out;
      if (relu && param_grads) {
        for (int i = 0; i < out; ++i) {
          const T v = yj[i] > T(0) ? d[i] : T(0);
          d[i] = v;
          db[i] += v;
        }
      } else if (relu) {
        for (int i = 0; i < out; ++i) d[i] = yj[i] > T(0) ? d[i] : T(0);
      } else {
        for (int i = 0; i < out; ++i) db[i] += d[i];
      }
    }
    // dL/dW = dz h_l^T
    if (param_grads)
      gemm(Op::N, Op::T, out, in, n, dz.data(), out, ws.h(l, n).data(), in, grads_.data() + w_off_[l], out,
           accumulate, ws.scratch());
    // dL/dh_l = W^T dz (only the requested rows for the input layer).
    if (l > 0) {
      gemm(Op::T, Op::N, in, n, out, params_.data() + w_off_[l], out, dz.data(), out,
           ws.g(l, n).data(), in, false, ws.scratch());
    } else if (dx_end > dx_begin) {
      gemm(Op::T, Op::N, dx_end - dx_begin, n, out,
           params_.data() + w_off_[l] + static_cast<std::size_t>(dx_begin) * out, out, dz.data(),
           out, ws.g(0, n).data() + dx_begin, in, false, ws.scratch());
    }
  }
}

}  // namespace huauv::rl
