// Deep Deterministic Policy Gradient (Lillicrap et al. 2015, "Continuous control with deep
// reinforcement learning"), the paper's 3DNDRL-D agent.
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

// The networks and the differentiable losses, templated on the scalar so the gradient-check
// tests can run them in double. Inputs are column-major, one sample per column:
// s [obs x n], a [act x n], r, done, y [n].
template <class T>
class DdpgLearner {
 public:
  DdpgLearner(const AgentParams& p, int obs_dim, int act_dim, int max_batch, Rng& init_rng);

  // Deterministic policy mu(s) for one observation.
  void act(const T* obs, T* action);
  // Critic targets y = r + gamma (1 - done) Q'(s2, mu'(s2))       (Lillicrap Alg. 1)
  void targets(const T* s2, const T* r, const T* done, int n, T gamma, T* y);
  // Critic loss L = 1/n sum l(Q(s, a) - y) (l = MSE or Huber); writes critic.grads().
  T critic_loss(const T* s, const T* a, const T* y, int n, LossKind kind, T* mean_q = nullptr);
  // Actor loss J = -1/n sum Q(s, mu(s)); writes actor.grads() (critic grads untouched), i.e.
  // the deterministic policy gradient grad_a Q(s, a)|_{a=mu(s)} grad_theta mu(s) (Silver 2014).
  T actor_loss(const T* s, int n);

  int obs_dim() const { return obs_dim_; }
  int act_dim() const { return act_dim_; }
  // The GEMMs' threads (GemmScratch::set_threads): results are the same for every count.
  void set_threads(int threads) { scratch_->set_threads(threads); }
  // Those threads for the element-wise work of the update (Adam, Polyak), or nullptr for one.
  ThreadPool* pool() { return scratch_->pool_ptr(); }

  Mlp<T> actor, critic, actor_target, critic_target;

 private:
  int obs_dim_, act_dim_;
  std::unique_ptr<GemmScratch> scratch_;
  MlpWorkspace<T> actor_ws_, critic_ws_, act_ws_;
  std::vector<T> dq_;
};

class Ddpg final : public Agent {
 public:
  Ddpg(const AgentParams& p, int obs_dim, int act_dim, std::uint64_t seed);

  void act(const float* obs, float* action, bool explore) override;
  void store(const float* s, const float* a, float r, const float* s2, bool terminal) override;
  std::size_t buffer_size() const override { return static_cast<std::size_t>(buffer_.size()); }
  UpdateStats update() override;
  // The arithmetic of update() on a given batch (batch_size transitions; std::invalid_argument
  // otherwise): update() samples the batch and calls this, so outside checks (the PyTorch
  // cross-check, tests/python/test_torch_crosscheck.py) run the very same step.
  UpdateStats update_on(const ReplayBatch& batch);
  void end_episode() override { noise_.end_episode(); }
  void reset_exploration(std::uint64_t seed, double noise_sigma) override {
    noise_rng_.reseed(seed);
    noise_.restart(noise_sigma);
  }
  void save(ByteWriter& w) const override;
  void load(ByteReader& r) override;
  void load_networks_from(const Agent& trained) override;
  Method method() const override { return Method::ddpg; }
  void set_threads(int threads) override { nets_->set_threads(threads); }
  void set_lr_scale(double scale) override {
    actor_opt_.set_lr(p_.actor_lr * scale);
    critic_opt_.set_lr(p_.critic_lr * scale);
  }

  const DdpgLearner<float>& learner() const { return *nets_; }
  DdpgLearner<float>& learner() { return *nets_; }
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
  std::unique_ptr<DdpgLearner<float>> nets_;
  Adam<float> actor_opt_, critic_opt_;
  ReplayBuffer buffer_;
  ExplorationNoise noise_;
  Rng sample_rng_, noise_rng_;
  ReplayBatch batch_;
  std::vector<float> y_;
  std::vector<double> eps_;
  std::int64_t updates_ = 0;
};

}  // namespace huauv::rl
