// Experience replay (Lin 1992; Mnih 2015): a ring buffer of transitions (s, a, r, s', d) in
// float32, sampled uniformly with replacement. Arrival oversampling is the caller's business
// (push the transition several times).
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "common/rng.hpp"
#include "common/serialize.hpp"

namespace huauv::rl {

// A sampled minibatch, one transition per column (preallocate once, reuse).
struct ReplayBatch {
  Eigen::MatrixXf s, a, s2;   // obs x n, act x n, obs x n
  Eigen::RowVectorXf r, done; // 1 x n (done = 1 for a terminal transition)
  void resize(int obs_dim, int act_dim, int n) {
    s.resize(obs_dim, n);
    a.resize(act_dim, n);
    s2.resize(obs_dim, n);
    r.resize(n);
    done.resize(n);
  }
  int size() const { return static_cast<int>(r.size()); }
};

class ReplayBuffer {
 public:
  ReplayBuffer() = default;
  ReplayBuffer(int capacity, int obs_dim, int act_dim);

  // Appends, overwriting the oldest transition once full.
  void push(const float* s, const float* a, float r, const float* s2, bool terminal);
  // Fills out (resized if needed: allocate once by calling out.resize first) with n transitions
  // drawn uniformly with replacement; draws exactly n rng.below(size()) values.
  void sample(Rng& rng, int n, ReplayBatch& out) const;
  // The index sample() would use next, for tests.
  std::size_t sample_index(Rng& rng) const { return static_cast<std::size_t>(rng.below(size_)); }

  int capacity() const { return capacity_; }
  int size() const { return size_; }
  int head() const { return head_; }  // slot the next push writes
  int obs_dim() const { return obs_dim_; }
  int act_dim() const { return act_dim_; }
  // Transition i (storage slot, 0 <= i < size()).
  const float* state(int i) const { return s_.data() + static_cast<std::size_t>(i) * obs_dim_; }
  const float* action(int i) const { return a_.data() + static_cast<std::size_t>(i) * act_dim_; }
  const float* next_state(int i) const { return s2_.data() + static_cast<std::size_t>(i) * obs_dim_; }
  float reward(int i) const { return r_[i]; }
  bool terminal(int i) const { return d_[i] != 0.0f; }

  // Checkpoint: capacity, dims, size, head and the `size` filled slots.
  void save(ByteWriter& w) const;
  // Requires the same capacity and dims (FormatError otherwise).
  void load(ByteReader& r);

 private:
  int capacity_ = 0, obs_dim_ = 0, act_dim_ = 0;
  int size_ = 0, head_ = 0;
  std::vector<float> s_, a_, r_, s2_, d_;
};

}  // namespace huauv::rl
