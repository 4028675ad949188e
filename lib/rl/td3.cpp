// TD3, Fujimoto et al. 2018 (arXiv:1802.09477), Algorithm 1:
//   actor mu (tanh output), twin critics Q_1, Q_2, targets mu', Q'_1, Q'_2
//   clipped double-Q targets with target-policy smoothing noise clip(N(0, sigma~), -c, c)
//   delayed actor and target updates every d critic updates
//   exploration a = clip(mu(s) + N(0, sigma), -1, 1)
// GCC 12 false positive inside AVX-512 intrinsics inlined into Eigen (GCC PR 105593).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include "rl/td3.hpp"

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
Td3Learner<T>::Td3Learner(const AgentParams& p, int obs_dim, int act_dim, int max_batch, Rng& init_rng)
    : actor(net_sizes(obs_dim, p.actor_hidden, act_dim), Activation::relu, Activation::tanh),
      q1(net_sizes(obs_dim + act_dim, p.critic_hidden, 1), Activation::relu, Activation::identity),
      q2(q1.sizes(), Activation::relu, Activation::identity),
      actor_target(actor.sizes(), Activation::relu, Activation::tanh),
      q1_target(q1.sizes(), Activation::relu, Activation::identity),
      q2_target(q1.sizes(), Activation::relu, Activation::identity),
      obs_dim_(obs_dim),
      act_dim_(act_dim),
      scratch_(make_scratch(p.precision)),
      c1_scratch_(make_scratch(p.precision)),
      c2_scratch_(make_scratch(p.precision)),
      actor_ws_(actor, max_batch, scratch_.get()),
      c1_ws_(q1, max_batch, c1_scratch_.get()),
      c2_ws_(q1, max_batch, c2_scratch_.get()),
      act_ws_(actor, 1, scratch_.get()),
      a_(static_cast<std::size_t>(act_dim) * max_batch) {
  // Alg. 1: initialise critics and actor randomly, targets as copies.
  actor.init(init_rng);
  q1.init(init_rng);
  q2.init(init_rng);
  actor_target.copy_params_from(actor);
  q1_target.copy_params_from(q1);
  q2_target.copy_params_from(q2);
}

template <class T>
void Td3Learner<T>::act(const T* obs, T* action) {
  std::memcpy(act_ws_.input(), obs, sizeof(T) * obs_dim_);
  actor.forward(act_ws_, 1);
  std::memcpy(action, act_ws_.output(), sizeof(T) * act_dim_);
}

template <class T>
void Td3Learner<T>::targets(const T* s2, const T* noise, const T* r, const T* done, int n, T gamma, T* y) {
  // Alg. 1: a~ <- mu'(s') + eps, eps ~ clip(N(0, sigma~), -c, c), kept in the action range.
  std::memcpy(actor_ws_.input(), s2, sizeof(T) * obs_dim_ * n);
  actor_target.forward(actor_ws_, n);
  const T* mu = actor_ws_.output();
  const std::size_t na = static_cast<std::size_t>(act_dim_) * n;
  for (std::size_t i = 0; i < na; ++i) a_[i] = std::clamp(mu[i] + noise[i], T(-1), T(1));
  write_state_action(c1_ws_.input(), s2, obs_dim_, a_.data(), act_dim_, n);
  std::memcpy(c2_ws_.input(), c1_ws_.input(), sizeof(T) * (obs_dim_ + act_dim_) * n);
  run_twin(*scratch_, [&](int i) { (i == 0 ? q1_target : q2_target).forward(i == 0 ? c1_ws_ : c2_ws_, n); });
  // Alg. 1: y <- r + gamma min_{i=1,2} Q_theta'_i(s', a~) (bootstrap cut at terminals).
  const T* t1 = c1_ws_.output();
  const T* t2 = c2_ws_.output();
  for (int j = 0; j < n; ++j) y[j] = r[j] + gamma * (T(1) - done[j]) * std::min(t1[j], t2[j]);
}

template <class T>
T Td3Learner<T>::critic_loss(const T* s, const T* a, const T* y, int n, LossKind kind, T* mean_q) {
  write_state_action(c1_ws_.input(), s, obs_dim_, a, act_dim_, n);
  std::memcpy(c2_ws_.input(), c1_ws_.input(), sizeof(T) * (obs_dim_ + act_dim_) * n);
  // Alg. 1: theta_i <- argmin N^-1 sum (y - Q_theta_i(s, a))^2.
  return twin_critic_loss(*scratch_, q1, c1_ws_, q2, c2_ws_, y, n, kind, mean_q);
}

template <class T>
T Td3Learner<T>::actor_loss(const T* s, int n) {
  std::memcpy(actor_ws_.input(), s, sizeof(T) * obs_dim_ * n);
  actor.forward(actor_ws_, n);
  write_state_action(c1_ws_.input(), s, obs_dim_, actor_ws_.output(), act_dim_, n);
  q1.forward(c1_ws_, n);
  // Alg. 1: grad_phi J = N^-1 sum grad_a Q_theta_1(s, a)|_{a = pi(s)} grad_phi pi(s).
  const T* q = c1_ws_.output();
  T* dq = c1_ws_.grad_output();
  T loss = 0;
  for (int j = 0; j < n; ++j) {
    loss -= q[j];
    dq[j] = T(-1) / static_cast<T>(n);
  }
  q1.backward(c1_ws_, n, /*param_grads=*/false, false, obs_dim_, obs_dim_ + act_dim_);
  const int rows = obs_dim_ + act_dim_;
  T* da = actor_ws_.grad_output();
  const T* dx = c1_ws_.grad_input();
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < act_dim_; ++i)
      da[static_cast<std::size_t>(j) * act_dim_ + i] = dx[static_cast<std::size_t>(j) * rows + obs_dim_ + i];
  actor.backward(actor_ws_, n, /*param_grads=*/true);
  return loss / static_cast<T>(n);
}

template class Td3Learner<float>;
template class Td3Learner<double>;

// ---- the agent --------------------------------------------------------------------------

Td3::Td3(const AgentParams& p, int obs_dim, int act_dim, std::uint64_t seed)
    : p_(p),
      obs_dim_(obs_dim),
      act_dim_(act_dim),
      loss_(resolve_critic_loss(p, Method::td3)),
      tau_(resolve_tau(p, Method::td3)),
      buffer_(p.buffer_size, obs_dim, act_dim),
      // Fujimoto 2018: Gaussian exploration noise (the `noise` field selects DDPG's only).
      noise_(NoiseKind::gaussian, act_dim, p.noise_theta, p.noise_sigma, p.noise_sigma_min, p.noise_decay),
      sample_rng_(Rng::derive(seed, rng_stream::kAgentReplay)),
      noise_rng_(Rng::derive(seed, rng_stream::kAgentNoise)),
      update_rng_(Rng::derive(seed, rng_stream::kAgentUpdate)),
      y_(static_cast<std::size_t>(p.batch_size)),
      target_noise_(static_cast<std::size_t>(p.batch_size) * act_dim),
      eps_(static_cast<std::size_t>(act_dim)) {
  validate_params(p, obs_dim, act_dim);
  Rng init_rng(Rng::derive(seed, rng_stream::kAgentInit));
  nets_ = std::make_unique<Td3Learner<float>>(p, obs_dim, act_dim, p.batch_size, init_rng);
  auto& n = *nets_;
  actor_opt_ = Adam<float>({{n.actor.params(), n.actor.grads(), n.actor.num_params()}}, p.actor_lr, p.grad_clip);
  critic_opt_ = Adam<float>({{n.q1.params(), n.q1.grads(), n.q1.num_params()},
                             {n.q2.params(), n.q2.grads(), n.q2.num_params()}},
                            p.critic_lr, p.grad_clip);
  batch_.resize(obs_dim, act_dim, p.batch_size);
}

void Td3::act(const float* obs, float* action, bool explore) {
  nets_->act(obs, action);
  if (!explore) return;
  // Alg. 1: a ~ mu(s) + eps, eps ~ N(0, sigma), kept in the action range.
  noise_.sample(noise_rng_, eps_.data());
  for (int i = 0; i < act_dim_; ++i)
    action[i] = std::clamp(static_cast<float>(action[i] + eps_[i]), -1.0f, 1.0f);
}

void Td3::store(const float* s, const float* a, float r, const float* s2, bool terminal) {
  buffer_.push(s, a, r, s2, terminal);
}

UpdateStats Td3::update() {
  UpdateStats st;
  if (buffer_.size() <= p_.warmup) return st;
  const int n = p_.batch_size;
  buffer_.sample(sample_rng_, n, batch_);
  const double c = p_.target_noise_clip;
  for (auto& e : target_noise_)
    e = static_cast<float>(std::clamp(p_.target_noise * update_rng_.normal(), -c, c));
  return update_on(batch_, target_noise_.data());
}

UpdateStats Td3::update_on(const ReplayBatch& b, const float* target_noise) {
  UpdateStats st;
  const int n = p_.batch_size;
  check_batch(b, obs_dim_, act_dim_, n);
  nets_->targets(b.s2.data(), target_noise, b.r.data(), b.done.data(), n, static_cast<float>(p_.gamma), y_.data());
  float mean_q = 0;
  st.critic_loss = nets_->critic_loss(b.s.data(), b.a.data(), y_.data(), n, loss_, &mean_q);
  critic_opt_.step(nets_->pool());
  ++updates_;
  // Alg. 1: "if t mod d then" update the actor and all targets.
  if (updates_ % p_.policy_delay == 0) {
    last_actor_loss_ = nets_->actor_loss(b.s.data(), n);
    actor_opt_.step(nets_->pool());
    polyak_update(nets_->q1_target.params(), nets_->q1.params(), nets_->q1.num_params(), tau_, nets_->pool());
    polyak_update(nets_->q2_target.params(), nets_->q2.params(), nets_->q2.num_params(), tau_, nets_->pool());
    polyak_update(nets_->actor_target.params(), nets_->actor.params(), nets_->actor.num_params(), tau_, nets_->pool());
  }
  st.actor_loss = last_actor_loss_;
  st.mean_q = mean_q;
  st.updated = true;
  return st;
}

std::vector<NetShape> Td3::shapes() const {
  return {{"actor", nets_->actor.sizes()}, {"critic", nets_->q1.sizes()}};
}

// The checkpoint payload, in order: one list for save and load (agent_util.hpp).
template <class Self, class Ar>
void Td3::fields(Self& a, Ar& ar) {
  ar.header(a.obs_dim_, a.act_dim_, a.shapes(), a.buffer_.capacity());
  ar.net("actor", a.nets_->actor);
  ar.net("q1", a.nets_->q1);
  ar.net("q2", a.nets_->q2);
  ar.net("actor_target", a.nets_->actor_target);
  ar.net("q1_target", a.nets_->q1_target);
  ar.net("q2_target", a.nets_->q2_target);
  ar.adam(a.actor_opt_, "actor");
  ar.adam(a.critic_opt_, "critic");
  ar.replay(a.buffer_);
  ar.noise(a.noise_);
  ar.rng(a.sample_rng_, "sample rng");
  ar.rng(a.noise_rng_, "noise rng");
  ar.rng(a.update_rng_, "update rng");
  ar.value(a.updates_, "update count");
  ar.value(a.last_actor_loss_, "last actor loss");
}

void Td3::save(ByteWriter& w) const {
  save_fields(w, Method::td3, [this](SaveArchive& ar) { fields(*this, ar); });
}

void Td3::load(ByteReader& r) {
  // Read into a fresh agent and swap, so a FormatError leaves *this untouched.
  Td3 fresh(p_, obs_dim_, act_dim_, 0);
  load_fields(r, Method::td3, [&fresh](LoadArchive& ar) { fields(fresh, ar); });
  *this = std::move(fresh);
}

void Td3::load_networks_from(const Agent& trained) {
  auto& n = *nets_;
  const auto& src = *as_method<Td3>(trained, "TD3").nets_;
  // As the authors' DDPG (TD3 is not in the paper): the target networks into both.
  copy_params(n.actor, src.actor_target, "actor");
  copy_params(n.actor_target, src.actor_target, "actor");
  copy_params(n.q1, src.q1_target, "critic 1");
  copy_params(n.q1_target, src.q1_target, "critic 1");
  copy_params(n.q2, src.q2_target, "critic 2");
  copy_params(n.q2_target, src.q2_target, "critic 2");
}

}  // namespace huauv::rl
