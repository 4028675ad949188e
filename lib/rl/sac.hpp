// Soft Actor-Critic with automatic temperature (Haarnoja et al. 2018b, "Soft Actor-Critic
// Algorithms and Applications", arXiv:1812.05905), the paper's 3DNDRL-S agent.
#pragma once
#include <cstdint>
#include <memory>
#include <vector>

#include "rl/adam.hpp"
#include "rl/agent.hpp"
#include "rl/agent_util.hpp"
#include "rl/mlp.hpp"
#include "rl/replay.hpp"

namespace huauv::rl {

// Networks and differentiable losses, templated on the scalar for the gradient checks.
// Inputs column-major, one sample per column; eps [act x n] are the reparameterisation noises.
template <class T>
class SacLearner {
 public:
  static constexpr double kLogStdMin = -20.0;
  static constexpr double kLogStdMax = 2.0;

  SacLearner(const AgentParams& p, int obs_dim, int act_dim, int max_batch, Rng& init_rng);

  // One observation: eps == nullptr gives the deterministic action tanh(mean), otherwise the
  // sample tanh(mean + std * eps).
  void act(const T* obs, const T* eps, T* action);
  // Reparameterised policy sample for n states: a = tanh(mean + std eps) [act x n] and
  // log pi(a|s) [n] (forward only).
  void sample(const T* s, const T* eps, int n, T* a, T* logp);
  // y = r + gamma (1 - done) (min_i Q'_i(s', a') - alpha log pi(a'|s')), a' ~ pi(.|s')  (Sec. 4.2)
  void targets(const T* s2, const T* eps2, const T* r, const T* done, int n, T alpha, T gamma, T* y);
  // J_Q = sum_i 1/n sum_j l(Q_i(s_j, a_j) - y_j) over both critics (Sec. 4.2); writes q1/q2 grads.
  T critic_loss(const T* s, const T* a, const T* y, int n, LossKind kind, T* mean_q = nullptr);
  // J_pi = 1/n sum_j alpha log pi(a~_j|s_j) - min_i Q_i(s_j, a~_j), a~ = tanh(mu + sigma eps)
  // (Sec. 4.2, reparameterised); writes actor grads, returns J_pi and mean log pi.
  T actor_loss(const T* s, const T* eps, int n, T alpha, T* mean_logp = nullptr);
  // J(alpha) = -log_alpha (mean log pi + target_entropy)  (Sec. 5, in log alpha as the authors'
  // code); grad = dJ/dlog_alpha.
  static T alpha_loss(T log_alpha, T mean_logp, T target_entropy, T* grad);

  int obs_dim() const { return obs_dim_; }
  int act_dim() const { return act_dim_; }
  // Threads of the update: with two or more, the twin critics' work runs side by side, one
  // thread each, and the actor's products are split over all of them. Results are the same for
  // every count (each critic computes what it computes alone; GemmScratch::set_threads).
  void set_threads(int threads) { scratch_->set_threads(threads); }
  // Those threads for the element-wise work of the update (Adam, Polyak), or nullptr for one.
  ThreadPool* pool() { return scratch_->pool_ptr(); }

  Mlp<T> actor, q1, q2, q1_target, q2_target;

 private:
  // From the actor's outputs (already forwarded on n columns of ws) and eps: a = tanh(u),
  // u = mean + exp(log_std) eps, and log pi(a|s) with the tanh correction (Appendix C).
  void squash(MlpWorkspace<T>& ws, const T* eps, int n, T* a, T* logp);

  int obs_dim_, act_dim_;
  std::unique_ptr<GemmScratch> scratch_;  // the actor's products (threads: set_threads)
  std::unique_ptr<GemmScratch> c1_scratch_, c2_scratch_;  // each critic's, always one thread
  MlpWorkspace<T> actor_ws_, c1_ws_, c2_ws_, act_ws_;
  std::vector<T> a_, logp_, dq_da_;
  std::vector<int> idx1_, idx2_;
};

class Sac final : public Agent {
 public:
  Sac(const AgentParams& p, int obs_dim, int act_dim, std::uint64_t seed);

  void act(const float* obs, float* action, bool explore) override;
  void store(const float* s, const float* a, float r, const float* s2, bool terminal) override;
  std::size_t buffer_size() const override { return static_cast<std::size_t>(buffer_.size()); }
  UpdateStats update() override;
  // The arithmetic of update() on a given batch (batch_size transitions; std::invalid_argument
  // otherwise) and reparameterisation noises eps (for s) and eps2 (for s'), [act x batch_size]
  // standard normals: update() draws them and calls this (tests/python/test_torch_crosscheck.py).
  UpdateStats update_on(const ReplayBatch& batch, const float* eps, const float* eps2);
  void end_episode() override {}
  void reset_exploration(std::uint64_t seed, double /*noise_sigma*/) override { noise_rng_.reseed(seed); }
  void save(ByteWriter& w) const override;
  void load(ByteReader& r) override;
  void load_networks_from(const Agent& trained) override;
  Method method() const override { return Method::sac; }
  void set_threads(int threads) override { nets_->set_threads(threads); }
  void set_lr_scale(double scale) override {
    actor_opt_.set_lr(p_.actor_lr * scale);
    critic_opt_.set_lr(p_.critic_lr * scale);
  }
  double alpha() const override;

  const SacLearner<float>& learner() const { return *nets_; }
  SacLearner<float>& learner() { return *nets_; }
  float log_alpha() const { return log_alpha_[0]; }
  void set_log_alpha(float v) { log_alpha_[0] = v; }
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
  std::unique_ptr<SacLearner<float>> nets_;
  std::vector<float> log_alpha_, log_alpha_grad_;
  Adam<float> actor_opt_, critic_opt_, alpha_opt_;
  ReplayBuffer buffer_;
  Rng sample_rng_, noise_rng_, update_rng_;
  ReplayBatch batch_;
  std::vector<float> y_, eps_, eps2_, act_eps_;
  std::int64_t updates_ = 0;
};

}  // namespace huauv::rl
