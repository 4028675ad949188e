// SAC, Haarnoja et al. 2018b (arXiv:1812.05905), Algorithm 1 with automatic temperature:
//   policy pi(a|s): obs -> hidden ReLU -> [mean; log_std], log_std clamped to [-20, 2],
//                   a = tanh(u), u ~ N(mean, exp(log_std)^2)                 (Appendix C)
//   twin soft Q-functions Q_1, Q_2 with target copies Q'_i tracking by Polyak averaging
//   temperature alpha = exp(log_alpha), tuned so that E[-log pi] -> target entropy (-3)
// Update order (as the authors' and Stable-Baselines3 code): alpha of this step for all
// losses; critics step; actor step against the updated critics; alpha step; Polyak targets.
// GCC 12 false positive inside AVX-512 intrinsics inlined into Eigen (GCC PR 105593).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include "rl/sac.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>

#include "common/rng_streams.hpp"

namespace huauv::rl {

namespace {
std::vector<int> net_sizes(int in, const std::vector<int>& hidden, int out) {
  std::vector<int> s{in};
  s.insert(s.end(), hidden.begin(), hidden.end());
  s.push_back(out);
  return s;
}

// softplus(x) = log(1 + e^x), overflow-free.
template <class T>
T softplus(T x) {
  return std::max(x, T(0)) + std::log1p(std::exp(-std::abs(x)));
}
}  // namespace

template <class T>
SacLearner<T>::SacLearner(const AgentParams& p, int obs_dim, int act_dim, int max_batch, Rng& init_rng)
    : actor(net_sizes(obs_dim, p.actor_hidden, 2 * act_dim), Activation::relu, Activation::identity),
      q1(net_sizes(obs_dim + act_dim, p.critic_hidden, 1), Activation::relu, Activation::identity),
      q2(q1.sizes(), Activation::relu, Activation::identity),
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
      a_(static_cast<std::size_t>(act_dim) * max_batch),
      logp_(static_cast<std::size_t>(max_batch)),
      dq_da_(static_cast<std::size_t>(act_dim) * max_batch),
      idx1_(static_cast<std::size_t>(max_batch)),
      idx2_(static_cast<std::size_t>(max_batch)) {
  // Alg. 1: initialise theta_1, theta_2, phi; targets theta'_i <- theta_i.
  actor.init(init_rng);
  q1.init(init_rng);
  q2.init(init_rng);
  q1_target.copy_params_from(q1);
  q2_target.copy_params_from(q2);
}

template <class T>
void SacLearner<T>::squash(MlpWorkspace<T>& ws, const T* eps, int n, T* a, T* logp) {
  const int A = act_dim_;
  const T* out = ws.output();  // [mean (A); raw log_std (A)] per column
  const T half_log_2pi = static_cast<T>(0.5 * std::log(2.0 * std::numbers::pi));
  const T log2 = static_cast<T>(std::log(2.0));
  for (int j = 0; j < n; ++j) {
    const T* o = out + static_cast<std::size_t>(j) * 2 * A;
    T lp = 0;
    for (int k = 0; k < A; ++k) {
      const T ls = std::clamp(o[A + k], static_cast<T>(kLogStdMin), static_cast<T>(kLogStdMax));
      const T e = eps[static_cast<std::size_t>(j) * A + k];
      const T u = o[k] + std::exp(ls) * e;
      a[static_cast<std::size_t>(j) * A + k] = std::tanh(u);
      // log N(u; mean, std) = -e^2/2 - log_std - log(2 pi)/2, minus the change of variables
      // log(1 - tanh(u)^2) = 2 (log 2 - u - softplus(-2u))  (Appendix C; stable form).
      lp += -T(0.5) * e * e - ls - half_log_2pi - T(2) * (log2 - u - softplus(T(-2) * u));
    }
    logp[j] = lp;
  }
}

template <class T>
void SacLearner<T>::act(const T* obs, const T* eps, T* action) {
  std::memcpy(act_ws_.input(), obs, sizeof(T) * obs_dim_);
  actor.forward(act_ws_, 1);
  if (eps) {
    T lp;
    squash(act_ws_, eps, 1, action, &lp);
  } else {
    for (int k = 0; k < act_dim_; ++k) action[k] = std::tanh(act_ws_.output()[k]);
  }
}

template <class T>
void SacLearner<T>::sample(const T* s, const T* eps, int n, T* a, T* logp) {
  std::memcpy(actor_ws_.input(), s, sizeof(T) * obs_dim_ * n);
  actor.forward(actor_ws_, n);
  squash(actor_ws_, eps, n, a, logp);
}

template <class T>
void SacLearner<T>::targets(const T* s2, const T* eps2, const T* r, const T* done, int n, T alpha, T gamma, T* y) {
  // a' ~ pi(.|s') with its log-probability.
  std::memcpy(actor_ws_.input(), s2, sizeof(T) * obs_dim_ * n);
  actor.forward(actor_ws_, n);
  squash(actor_ws_, eps2, n, a_.data(), logp_.data());
  // Q'_1(s', a'), Q'_2(s', a')
  write_state_action(c1_ws_.input(), s2, obs_dim_, a_.data(), act_dim_, n);
  std::memcpy(c2_ws_.input(), c1_ws_.input(), sizeof(T) * (obs_dim_ + act_dim_) * n);
  run_twin(*scratch_, [&](int i) { (i == 0 ? q1_target : q2_target).forward(i == 0 ? c1_ws_ : c2_ws_, n); });
  const T* t1 = c1_ws_.output();
  const T* t2 = c2_ws_.output();
  // Soft Bellman backup (Sec. 4.2) with clipped double-Q (Fujimoto 2018):
  // y = r + gamma (1 - d) (min_i Q'_i(s', a') - alpha log pi(a'|s')).
  for (int j = 0; j < n; ++j)
    y[j] = r[j] + gamma * (T(1) - done[j]) * (std::min(t1[j], t2[j]) - alpha * logp_[j]);
}

template <class T>
T SacLearner<T>::critic_loss(const T* s, const T* a, const T* y, int n, LossKind kind, T* mean_q) {
  write_state_action(c1_ws_.input(), s, obs_dim_, a, act_dim_, n);
  std::memcpy(c2_ws_.input(), c1_ws_.input(), sizeof(T) * (obs_dim_ + act_dim_) * n);
  // J_Q of Sec. 4.2 up to its factor 1/2 (irrelevant under Adam): E[(Q_i(s, a) - y)^2].
  return twin_critic_loss(*scratch_, q1, c1_ws_, q2, c2_ws_, y, n, kind, mean_q);
}

template <class T>
T SacLearner<T>::actor_loss(const T* s, const T* eps, int n, T alpha, T* mean_logp) {
  const int A = act_dim_;
  std::memcpy(actor_ws_.input(), s, sizeof(T) * obs_dim_ * n);
  actor.forward(actor_ws_, n);
  squash(actor_ws_, eps, n, a_.data(), logp_.data());
  write_state_action(c1_ws_.input(), s, obs_dim_, a_.data(), A, n);
  std::memcpy(c2_ws_.input(), c1_ws_.input(), sizeof(T) * (obs_dim_ + A) * n);
  run_twin(*scratch_, [&](int i) { (i == 0 ? q1 : q2).forward(i == 0 ? c1_ws_ : c2_ws_, n); });
  const T* v1 = c1_ws_.output();
  const T* v2 = c2_ws_.output();
  // J_pi of Sec. 4.2 with the reparameterised a~: J = 1/n sum alpha log pi - min_i Q_i.
  const T inv_n = T(1) / static_cast<T>(n);
  T loss = 0, lp_sum = 0;
  // min_i Q_i picks one critic per sample, and only that one carries gradient: split the batch
  // and backpropagate each sample through its own critic (half the input-gradient work).
  int m1 = 0, m2 = 0;
  for (int j = 0; j < n; ++j) {
    const bool first = v1[j] <= v2[j];
    loss += alpha * logp_[j] - (first ? v1[j] : v2[j]);
    lp_sum += logp_[j];
    if (first)
      idx1_[m1++] = j;
    else
      idx2_[m2++] = j;
  }
  // dJ/da from the critics (only the action rows of their input gradients).
  const int rows = obs_dim_ + A;
  auto through = [&](Mlp<T>& q, MlpWorkspace<T>& ws, const int* idx, int m) {
    if (m == 0) return;
    ws.compact_columns(idx, m);
    T* d = ws.grad_output();
    for (int i = 0; i < m; ++i) d[i] = -inv_n;
    q.backward(ws, m, /*param_grads=*/false, false, obs_dim_, obs_dim_ + A);
    const T* dx = ws.grad_input();
    for (int i = 0; i < m; ++i)
      for (int k = 0; k < A; ++k)
        dq_da_[static_cast<std::size_t>(idx[i]) * A + k] = dx[static_cast<std::size_t>(i) * rows + obs_dim_ + k];
  };
  // (the two write disjoint columns of dq_da_)
  run_twin(*scratch_, [&](int i) { i == 0 ? through(q1, c1_ws_, idx1_.data(), m1) : through(q2, c2_ws_, idx2_.data(), m2); });
  // Chain rule through a = tanh(u), u = mean + std eps, std = exp(clamp(raw log_std)):
  //   d log pi / du = 2 tanh(u) (from -log(1 - tanh^2 u)),  d log pi / d log_std = -1 (direct),
  //   du/dmean = 1, du/dlog_std = std eps.
  const T* out = actor_ws_.output();
  T* g = actor_ws_.grad_output();
  for (int j = 0; j < n; ++j) {
    const T* o = out + static_cast<std::size_t>(j) * 2 * A;
    T* gj = g + static_cast<std::size_t>(j) * 2 * A;
    for (int k = 0; k < A; ++k) {
      const std::size_t jk = static_cast<std::size_t>(j) * A + k;
      const T ak = a_[jk];
      const T dq_da = dq_da_[jk];  // d(-min_i Q_i / n)/da
      const T du = alpha * inv_n * T(2) * ak + dq_da * (T(1) - ak * ak);
      const T raw = o[A + k];
      const bool inside = raw >= static_cast<T>(kLogStdMin) && raw <= static_cast<T>(kLogStdMax);
      const T stdk = std::exp(std::clamp(raw, static_cast<T>(kLogStdMin), static_cast<T>(kLogStdMax)));
      gj[k] = du;
      gj[A + k] = inside ? du * stdk * eps[jk] - alpha * inv_n : T(0);
    }
  }
  actor.backward(actor_ws_, n, /*param_grads=*/true);
  if (mean_logp) *mean_logp = lp_sum * inv_n;
  return loss * inv_n;
}

template <class T>
T SacLearner<T>::alpha_loss(T log_alpha, T mean_logp, T target_entropy, T* grad) {
  if (grad) *grad = -(mean_logp + target_entropy);
  return -log_alpha * (mean_logp + target_entropy);
}

template class SacLearner<float>;
template class SacLearner<double>;

// ---- the agent --------------------------------------------------------------------------

Sac::Sac(const AgentParams& p, int obs_dim, int act_dim, std::uint64_t seed)
    : p_(p),
      obs_dim_(obs_dim),
      act_dim_(act_dim),
      loss_(resolve_critic_loss(p, Method::sac)),
      tau_(resolve_tau(p, Method::sac)),
      log_alpha_{static_cast<float>(std::log(p.init_alpha))},
      log_alpha_grad_{0.0f},
      buffer_(p.buffer_size, obs_dim, act_dim),
      sample_rng_(Rng::derive(seed, rng_stream::kAgentReplay)),
      noise_rng_(Rng::derive(seed, rng_stream::kAgentNoise)),
      update_rng_(Rng::derive(seed, rng_stream::kAgentUpdate)),
      y_(static_cast<std::size_t>(p.batch_size)),
      eps_(static_cast<std::size_t>(p.batch_size) * act_dim),
      eps2_(static_cast<std::size_t>(p.batch_size) * act_dim),
      act_eps_(static_cast<std::size_t>(act_dim)) {
  validate_params(p, obs_dim, act_dim);
  Rng init_rng(Rng::derive(seed, rng_stream::kAgentInit));
  nets_ = std::make_unique<SacLearner<float>>(p, obs_dim, act_dim, p.batch_size, init_rng);
  auto& n = *nets_;
  actor_opt_ = Adam<float>({{n.actor.params(), n.actor.grads(), n.actor.num_params()}}, p.actor_lr, p.grad_clip);
  // One optimiser over both critics (one parameter group, as in the authors' code); clipping
  // uses their joint norm.
  critic_opt_ = Adam<float>({{n.q1.params(), n.q1.grads(), n.q1.num_params()},
                             {n.q2.params(), n.q2.grads(), n.q2.num_params()}},
                            p.critic_lr, p.grad_clip);
  alpha_opt_ = Adam<float>({{log_alpha_.data(), log_alpha_grad_.data(), 1}}, p.alpha_lr);
  batch_.resize(obs_dim, act_dim, p.batch_size);
}

double Sac::alpha() const { return std::exp(static_cast<double>(log_alpha_[0])); }

void Sac::act(const float* obs, float* action, bool explore) {
  if (!explore) {
    nets_->act(obs, nullptr, action);  // deterministic: tanh(mean)
    return;
  }
  for (auto& e : act_eps_) e = static_cast<float>(noise_rng_.normal());
  nets_->act(obs, act_eps_.data(), action);
}

void Sac::store(const float* s, const float* a, float r, const float* s2, bool terminal) {
  buffer_.push(s, a, r, s2, terminal);
}

UpdateStats Sac::update() {
  UpdateStats st;
  if (buffer_.size() <= p_.warmup) return st;
  const int n = p_.batch_size;
  buffer_.sample(sample_rng_, n, batch_);
  for (auto& e : eps2_) e = static_cast<float>(update_rng_.normal());
  for (auto& e : eps_) e = static_cast<float>(update_rng_.normal());
  return update_on(batch_, eps_.data(), eps2_.data());
}

UpdateStats Sac::update_on(const ReplayBatch& b, const float* eps, const float* eps2) {
  UpdateStats st;
  const int n = p_.batch_size;
  check_batch(b, obs_dim_, act_dim_, n);
  const float alpha = std::exp(log_alpha_[0]);
  // Critic step (Alg. 1: theta_i <- theta_i - lambda_Q grad J_Q(theta_i)).
  nets_->targets(b.s2.data(), eps2, b.r.data(), b.done.data(), n, alpha, static_cast<float>(p_.gamma), y_.data());
  float mean_q = 0;
  st.critic_loss = nets_->critic_loss(b.s.data(), b.a.data(), y_.data(), n, loss_, &mean_q);
  critic_opt_.step(nets_->pool());
  // Policy step (phi <- phi - lambda_pi grad J_pi(phi)).
  float mean_logp = 0;
  st.actor_loss = nets_->actor_loss(b.s.data(), eps, n, alpha, &mean_logp);
  actor_opt_.step(nets_->pool());
  // Temperature step (alpha <- alpha - lambda grad J(alpha)), Sec. 5; alpha_lr 0: fixed alpha
  // (the original SAC, Haarnoja et al. 2018a).
  if (p_.alpha_lr > 0.0) {
    SacLearner<float>::alpha_loss(log_alpha_[0], mean_logp, static_cast<float>(p_.target_entropy), &log_alpha_grad_[0]);
    alpha_opt_.step();
  }
  // Target step theta'_i <- tau theta_i + (1 - tau) theta'_i.
  polyak_update(nets_->q1_target.params(), nets_->q1.params(), nets_->q1.num_params(), tau_, nets_->pool());
  polyak_update(nets_->q2_target.params(), nets_->q2.params(), nets_->q2.num_params(), tau_, nets_->pool());
  ++updates_;
  st.alpha = alpha;
  st.mean_log_prob = mean_logp;
  st.mean_q = mean_q;
  st.updated = true;
  return st;
}

std::vector<NetShape> Sac::shapes() const {
  return {{"actor", nets_->actor.sizes()}, {"critic", nets_->q1.sizes()}};
}

// The checkpoint payload, in order: one list for save and load (agent_util.hpp).
template <class Self, class Ar>
void Sac::fields(Self& a, Ar& ar) {
  ar.header(a.obs_dim_, a.act_dim_, a.shapes(), a.buffer_.capacity());
  ar.net("actor", a.nets_->actor);
  ar.net("q1", a.nets_->q1);
  ar.net("q2", a.nets_->q2);
  ar.net("q1_target", a.nets_->q1_target);
  ar.net("q2_target", a.nets_->q2_target);
  ar.array(a.log_alpha_, "log_alpha");
  ar.adam(a.actor_opt_, "actor");
  ar.adam(a.critic_opt_, "critic");
  ar.adam(a.alpha_opt_, "log_alpha");
  ar.replay(a.buffer_);
  ar.rng(a.sample_rng_, "sample rng");
  ar.rng(a.noise_rng_, "noise rng");
  ar.rng(a.update_rng_, "update rng");
  ar.value(a.updates_, "update count");
}

void Sac::save(ByteWriter& w) const {
  save_fields(w, Method::sac, [this](SaveArchive& ar) { fields(*this, ar); });
}

void Sac::load(ByteReader& r) {
  // Read into a fresh agent and swap, so a FormatError leaves *this untouched.
  Sac fresh(p_, obs_dim_, act_dim_, 0);
  load_fields(r, Method::sac, [&fresh](LoadArchive& ar) { fields(fresh, ar); });
  *this = std::move(fresh);
}

void Sac::load_networks_from(const Agent& trained) {
  auto& n = *nets_;
  const auto& src = *as_method<Sac>(trained, "SAC").nets_;
  copy_params(n.actor, src.actor, "actor");
  copy_params(n.q1, src.q1, "critic 1");
  copy_params(n.q2, src.q2, "critic 2");
  copy_params(n.q1_target, src.q1, "critic 1");  // hard_update(critic_target, critic)
  copy_params(n.q2_target, src.q2, "critic 2");
}

}  // namespace huauv::rl
