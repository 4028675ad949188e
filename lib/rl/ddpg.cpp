// DDPG, Lillicrap et al. 2015 (arXiv:1509.02971), Algorithm 1:
//   actor mu(s|theta^mu): obs -> hidden ReLU -> act, tanh
//   critic Q(s, a|theta^Q): [s; a] -> hidden ReLU -> 1
//   target networks mu', Q' tracking by Polyak averaging with tau (tau << 1)
//   exploration: mu(s) + N_t, N an Ornstein-Uhlenbeck process (theta = 0.15), clipped to [-1, 1]
// The grandparent paper (Grando et al. 2021, 3DNDRL-D) uses this with 3 x 512 layers.
// GCC 12 false positive inside AVX-512 intrinsics inlined into Eigen (GCC PR 105593).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include "rl/ddpg.hpp"

#include <algorithm>
#include <cstring>

#include "common/rng_streams.hpp"

namespace huauv::rl {

namespace {
std::vector<int> net_sizes(int in, const std::vector<int>& hidden, int out) {
  std::vector<int> s{in};
  s.insert(s.end(), hidden.begin(), hidden.end());
  s.push_back(out);
  return s;
}
}  // namespace

template <class T>
DdpgLearner<T>::DdpgLearner(const AgentParams& p, int obs_dim, int act_dim, int max_batch, Rng& init_rng)
    : actor(net_sizes(obs_dim, p.actor_hidden, act_dim), Activation::relu, Activation::tanh),
      critic(net_sizes(obs_dim + act_dim, p.critic_hidden, 1), Activation::relu, Activation::identity),
      actor_target(actor.sizes(), Activation::relu, Activation::tanh),
      critic_target(critic.sizes(), Activation::relu, Activation::identity),
      obs_dim_(obs_dim),
      act_dim_(act_dim),
      scratch_(make_scratch(p.precision)),
      actor_ws_(actor, max_batch, scratch_.get()),
      critic_ws_(critic, max_batch, scratch_.get()),
      act_ws_(actor, 1, scratch_.get()),
      dq_(static_cast<std::size_t>(max_batch)) {
  // Alg. 1: "Randomly initialize critic and actor; initialize targets Q' <- Q, mu' <- mu".
  actor.init(init_rng);
  critic.init(init_rng);
  actor_target.copy_params_from(actor);
  critic_target.copy_params_from(critic);
}

template <class T>
void DdpgLearner<T>::act(const T* obs, T* action) {
  std::memcpy(act_ws_.input(), obs, sizeof(T) * obs_dim_);
  actor.forward(act_ws_, 1);
  std::memcpy(action, act_ws_.output(), sizeof(T) * act_dim_);
}

template <class T>
void DdpgLearner<T>::targets(const T* s2, const T* r, const T* done, int n, T gamma, T* y) {
  // a' = mu'(s')
  std::memcpy(actor_ws_.input(), s2, sizeof(T) * obs_dim_ * n);
  actor_target.forward(actor_ws_, n);
  // Q'(s', a')
  write_state_action(critic_ws_.input(), s2, obs_dim_, actor_ws_.output(), act_dim_, n);
  critic_target.forward(critic_ws_, n);
  const T* q2 = critic_ws_.output();
  // Alg. 1: y_i = r_i + gamma Q'(s_{i+1}, mu'(s_{i+1})), with the bootstrap cut at terminals.
  for (int i = 0; i < n; ++i) y[i] = r[i] + gamma * (T(1) - done[i]) * q2[i];
}

template <class T>
T DdpgLearner<T>::critic_loss(const T* s, const T* a, const T* y, int n, LossKind kind, T* mean_q) {
  write_state_action(critic_ws_.input(), s, obs_dim_, a, act_dim_, n);
  critic.forward(critic_ws_, n);
  const T* q = critic_ws_.output();
  // Alg. 1: L = 1/N sum_i (y_i - Q(s_i, a_i))^2 (or the Huber loss of the authors' code).
  const T loss = critic_loss_grad(q, y, n, kind, critic_ws_.grad_output());
  if (mean_q) {
    T m = 0;
    for (int i = 0; i < n; ++i) m += q[i];
    *mean_q = m / static_cast<T>(n);
  }
  critic.backward(critic_ws_, n, /*param_grads=*/true);
  return loss;
}

template <class T>
T DdpgLearner<T>::actor_loss(const T* s, int n) {
  std::memcpy(actor_ws_.input(), s, sizeof(T) * obs_dim_ * n);
  actor.forward(actor_ws_, n);
  write_state_action(critic_ws_.input(), s, obs_dim_, actor_ws_.output(), act_dim_, n);
  critic.forward(critic_ws_, n);
  // Alg. 1: grad J ~ 1/N sum_i grad_a Q(s, a)|_{s_i, mu(s_i)} grad_theta mu(s)|_{s_i};
  // we descend J = -1/N sum_i Q(s_i, mu(s_i)).
  const T* q = critic_ws_.output();
  T loss = 0;
  T* dq = critic_ws_.grad_output();
  for (int i = 0; i < n; ++i) {
    loss -= q[i];
    dq[i] = T(-1) / static_cast<T>(n);
  }
  // dJ/da through the critic (its own gradients are not needed), then through the actor.
  critic.backward(critic_ws_, n, /*param_grads=*/false, false, obs_dim_, obs_dim_ + act_dim_);
  const int rows = obs_dim_ + act_dim_;
  T* da = actor_ws_.grad_output();
  const T* dx = critic_ws_.grad_input();
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < act_dim_; ++i)
      da[static_cast<std::size_t>(j) * act_dim_ + i] = dx[static_cast<std::size_t>(j) * rows + obs_dim_ + i];
  actor.backward(actor_ws_, n, /*param_grads=*/true);
  return loss / static_cast<T>(n);
}

template class DdpgLearner<float>;
template class DdpgLearner<double>;

// ---- the agent --------------------------------------------------------------------------

Ddpg::Ddpg(const AgentParams& p, int obs_dim, int act_dim, std::uint64_t seed)
    : p_(p),
      obs_dim_(obs_dim),
      act_dim_(act_dim),
      loss_(resolve_critic_loss(p, Method::ddpg)),
      tau_(resolve_tau(p, Method::ddpg)),
      buffer_(p.buffer_size, obs_dim, act_dim),
      noise_(p.noise == AgentNoise::gaussian ? NoiseKind::gaussian : NoiseKind::ou, act_dim, p.noise_theta,
             p.noise_sigma, p.noise_sigma_min, p.noise_decay),
      sample_rng_(Rng::derive(seed, rng_stream::kAgentReplay)),
      noise_rng_(Rng::derive(seed, rng_stream::kAgentNoise)),
      y_(static_cast<std::size_t>(p.batch_size)),
      eps_(static_cast<std::size_t>(act_dim)) {
  validate_params(p, obs_dim, act_dim);
  Rng init_rng(Rng::derive(seed, rng_stream::kAgentInit));
  nets_ = std::make_unique<DdpgLearner<float>>(p, obs_dim, act_dim, p.batch_size, init_rng);
  actor_opt_ = Adam<float>({{nets_->actor.params(), nets_->actor.grads(), nets_->actor.num_params()}},
                           p.actor_lr, p.grad_clip);
  critic_opt_ = Adam<float>({{nets_->critic.params(), nets_->critic.grads(), nets_->critic.num_params()}},
                            p.critic_lr, p.grad_clip);
  batch_.resize(obs_dim, act_dim, p.batch_size);
}

void Ddpg::act(const float* obs, float* action, bool explore) {
  nets_->act(obs, action);
  if (!explore) return;
  // Alg. 1: a_t = mu(s_t) + N_t.
  noise_.sample(noise_rng_, eps_.data());
  for (int i = 0; i < act_dim_; ++i)
    action[i] = std::clamp(static_cast<float>(action[i] + eps_[i]), -1.0f, 1.0f);
}

void Ddpg::store(const float* s, const float* a, float r, const float* s2, bool terminal) {
  buffer_.push(s, a, r, s2, terminal);
}

UpdateStats Ddpg::update() {
  UpdateStats st;
  if (buffer_.size() <= p_.warmup) return st;
  const int n = p_.batch_size;
  // Alg. 1: sample a random minibatch of N transitions from R.
  buffer_.sample(sample_rng_, n, batch_);
  return update_on(batch_);
}

UpdateStats Ddpg::update_on(const ReplayBatch& b) {
  UpdateStats st;
  const int n = p_.batch_size;
  check_batch(b, obs_dim_, act_dim_, n);
  nets_->targets(b.s2.data(), b.r.data(), b.done.data(), n, static_cast<float>(p_.gamma), y_.data());
  float mean_q = 0;
  st.critic_loss = nets_->critic_loss(b.s.data(), b.a.data(), y_.data(), n, loss_, &mean_q);
  critic_opt_.step(nets_->pool());
  st.actor_loss = nets_->actor_loss(b.s.data(), n);
  actor_opt_.step(nets_->pool());
  // Alg. 1: theta' <- tau theta + (1 - tau) theta' for both targets.
  polyak_update(nets_->critic_target.params(), nets_->critic.params(), nets_->critic.num_params(), tau_, nets_->pool());
  polyak_update(nets_->actor_target.params(), nets_->actor.params(), nets_->actor.num_params(), tau_, nets_->pool());
  ++updates_;
  st.mean_q = mean_q;
  st.updated = true;
  return st;
}

std::vector<NetShape> Ddpg::shapes() const {
  return {{"actor", nets_->actor.sizes()}, {"critic", nets_->critic.sizes()}};
}

// The checkpoint payload, in order: one list for save and load (agent_util.hpp).
template <class Self, class Ar>
void Ddpg::fields(Self& a, Ar& ar) {
  ar.header(a.obs_dim_, a.act_dim_, a.shapes(), a.buffer_.capacity());
  ar.net("actor", a.nets_->actor);
  ar.net("critic", a.nets_->critic);
  ar.net("actor_target", a.nets_->actor_target);
  ar.net("critic_target", a.nets_->critic_target);
  ar.adam(a.actor_opt_, "actor");
  ar.adam(a.critic_opt_, "critic");
  ar.replay(a.buffer_);
  ar.noise(a.noise_);
  ar.rng(a.sample_rng_, "sample rng");
  ar.rng(a.noise_rng_, "noise rng");
  ar.value(a.updates_, "update count");
}

void Ddpg::save(ByteWriter& w) const {
  save_fields(w, Method::ddpg, [this](SaveArchive& ar) { fields(*this, ar); });
}

void Ddpg::load(ByteReader& r) {
  // Read into a fresh agent and swap, so a FormatError leaves *this untouched.
  Ddpg fresh(p_, obs_dim_, act_dim_, 0);
  load_fields(r, Method::ddpg, [&fresh](LoadArchive& ar) { fields(fresh, ar); });
  *this = std::move(fresh);
}

void Ddpg::load_networks_from(const Agent& trained) {
  auto& n = *nets_;
  const auto& src = *as_method<Ddpg>(trained, "DDPG").nets_;
  // The authors' DDPG saves its target networks and loads them into both.
  copy_params(n.actor, src.actor_target, "actor");
  copy_params(n.actor_target, src.actor_target, "actor");
  copy_params(n.critic, src.critic_target, "critic");
  copy_params(n.critic_target, src.critic_target, "critic");
}

}  // namespace huauv::rl
