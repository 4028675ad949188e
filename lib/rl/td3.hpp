// Twin Delayed DDPG (Fujimoto, van Hoof & Meger 2018, "Addressing Function Approximation Error
// in Actor-Critic Methods", arXiv:1802.09477).
#pragma once
#include <cstdint>
#include <memory>
#include <vector>

#include "rl/adam.hpp"
#include "rl/agent.hpp"
#include "rl/agent_util.hpp"
#include "rl/mlp.hpp"
#include "rl/noise.hpp"
#include "rl/replay.hpp"

namespace huauv::rl {

// Networks and differentiable losses, templated on the scalar for the gradient checks.
template <class T>
class Td3Learner {
 public:
  Td3Learner(const AgentParams& p, int obs_dim, int act_dim, int max_batch, Rng& init_rng);

  void act(const T* obs, T* action);
  // Target policy smoothing + clipped double Q (Alg. 1):
  //   a' = clip(mu'(s') + noise, -1, 1)   (noise already drawn and clipped to +-c)
  //   y = r + gamma (1 - done) min_i Q'_i(s', a')
  void targets(const T* s2, const T* noise, const T* r, const T* done, int n, T gamma, T* y);
  // sum_i 1/n sum_j l(Q_i(s_j, a_j) - y_j); writes q1/q2 grads.
  T critic_loss(const T* s, const T* a, const T* y, int n, LossKind kind, T* mean_q = nullptr);
  // J = -1/n sum_j Q_1(s_j, mu(s_j)) (deterministic policy gradient through Q_1 only).
  T actor_loss(const T* s, int n);

  int obs_dim() const { return obs_dim_; }
  int act_dim() const { return act_dim_; }
  // Threads of the update: with two or more, the twin critics' work runs side by side, one
  // thread each, and the actor's products are split over all of them. Results are the same for
  // every count (each critic computes what it computes alone; GemmScratch::set_threads).
  void set_threads(int threads) { scratch_->set_threads(threads); }
  // Those threads for the element-wise work of the update (Adam, Polyak), or nullptr for one.
  ThreadPool* pool() { return scratch_->pool_ptr(); }

  Mlp<T> actor, q1, q2, actor_target, q1_target, q2_target;

 private:
  int obs_dim_, act_dim_;
  std::unique_ptr<GemmScratch> scratch_;  // the actor's products (threads: set_threads)
  std::unique_ptr<GemmScratch> c1_scratch_, c2_scratch_;  // each critic's, always one thread
  MlpWorkspace<T> actor_ws_, c1_ws_, c2_ws_, act_ws_;
  std::vector<T> a_;
};

class Td3 final : public Agent {
 public:
  Td3(const AgentParams& p, int obs_dim, int act_dim, std::uint64_t seed);

  void act(const float* obs, float* action, bool explore) override;
  void store(const float* s, const float* a, float r, const float* s2, bool terminal) override;
  std::size_t buffer_size() const override { return static_cast<std::size_t>(buffer_.size()); }
  UpdateStats update() override;
  // The arithmetic of update() on a given batch (batch_size transitions; std::invalid_argument
  // otherwise) and target-policy smoothing noise [act x batch_size], already scaled and clipped
  // to +-target_noise_clip: update() draws both and calls this (tests/python/test_torch_crosscheck.py).
  UpdateStats update_on(const ReplayBatch& batch, const float* target_noise);
  void end_episode() override { noise_.end_episode(); }
  void reset_exploration(std::uint64_t seed, double noise_sigma) override {
    noise_rng_.reseed(seed);
    noise_.restart(noise_sigma);
  }
  void save(ByteWriter& w) const override;
  void load(ByteReader& r) override;
  void load_networks_from(const Agent& trained) override;
  Method method() const override { return Method::td3; }
  void set_threads(int threads) override { nets_->set_threads(threads); }
  void set_lr_scale(double scale) override {
    actor_opt_.set_lr(p_.actor_lr * scale);
    critic_opt_.set_lr(p_.critic_lr * scale);
  }

  const Td3Learner<float>& learner() const { return *nets_; }
  Td3Learner<float>& learner() { return *nets_; }
  const ExplorationNoise& noise() const { return noise_; }
  std::int64_t updates() const { return updates_; }

 private:
  // The checkpoint payload (Self: this type, const to save), for SaveArchive and LoadArchive.
  template <class Self, class Ar>
  static void fields(Self& agent, Ar& ar);
  std::vector<NetShape> shapes() const;

  AgentParams p_;
  int obs_dim_, act_dim_;
  LossKind loss_;
  double tau_;
  std::unique_ptr<Td3Learner<float>> nets_;
  Adam<float> actor_opt_, critic_opt_;
  ReplayBuffer buffer_;
  ExplorationNoise noise_;
  Rng sample_rng_, noise_rng_, update_rng_;
  ReplayBatch batch_;
  std::vector<float> y_, target_noise_;
  std::vector<double> eps_;
  double last_actor_loss_ = 0.0;
  std::int64_t updates_ = 0;
};

}  // namespace huauv::rl
