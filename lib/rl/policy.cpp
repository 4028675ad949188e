#include "rl/policy.hpp"

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include "rl/ddpg.hpp"
#include "rl/sac.hpp"
#include "rl/td3.hpp"

namespace huauv::rl {

ActorShape actor_shape(Method m, const AgentParams& p, int obs_dim, int act_dim) {
  if (m == Method::lee) throw std::invalid_argument("actor_shape: method lee has no actor network");
  ActorShape s;
  s.sizes.push_back(obs_dim);
  s.sizes.insert(s.sizes.end(), p.actor_hidden.begin(), p.actor_hidden.end());
  s.sizes.push_back(m == Method::sac ? 2 * act_dim : act_dim);  // SAC: mean and log_std
  s.hidden = Activation::relu;
  s.output = m == Method::sac ? Activation::identity : Activation::tanh;
  return s;
}

namespace {
Mlp<float> checked(Method m, Mlp<float> actor, int act_dim) {
  if (m == Method::lee) throw std::invalid_argument("DeterministicPolicy: method lee has no actor network");
  if (actor.num_layers() < 1 || act_dim <= 0) throw std::invalid_argument("DeterministicPolicy: empty network");
  const std::vector<int> hidden(actor.sizes().begin() + 1, actor.sizes().end() - 1);
  AgentParams p;
  p.actor_hidden = hidden;
  const ActorShape want = actor_shape(m, p, actor.in_dim(), act_dim);
  const bool same_act = actor.num_layers() == 1 ? actor.activation(0) == want.output
                                                : actor.activation(0) == want.hidden &&
                                                      actor.activation(actor.num_layers() - 1) == want.output;
  if (actor.sizes() != want.sizes || !same_act)
    throw std::invalid_argument(std::string("DeterministicPolicy: the network is not a ") + method_name(m) +
                                " actor for " + std::to_string(act_dim) + " actions");
  return actor;
}
}  // namespace

DeterministicPolicy::DeterministicPolicy(Method m, Mlp<float> actor, int act_dim)
    : method_(m), actor_(checked(m, std::move(actor), act_dim)), act_dim_(act_dim), ws_(actor_, 1) {}

void DeterministicPolicy::act(const float* obs, float* action) {
  std::memcpy(ws_.input(), obs, sizeof(float) * actor_.in_dim());
  actor_.forward(ws_, 1);
  // The same arithmetic as DdpgLearner/Td3Learner::act and SacLearner::act(obs, nullptr, .).
  if (method_ == Method::sac) {
    for (int k = 0; k < act_dim_; ++k) action[k] = std::tanh(ws_.output()[k]);
  } else {
    std::memcpy(action, ws_.output(), sizeof(float) * act_dim_);
  }
}

DeterministicPolicy deterministic_policy(const Agent& agent) {
  if (const auto* d = dynamic_cast<const Ddpg*>(&agent))
    return {Method::ddpg, d->learner().actor, d->learner().act_dim()};
  if (const auto* s = dynamic_cast<const Sac*>(&agent)) return {Method::sac, s->learner().actor, s->learner().act_dim()};
  if (const auto* t = dynamic_cast<const Td3*>(&agent)) return {Method::td3, t->learner().actor, t->learner().act_dim()};
  throw std::invalid_argument("deterministic_policy: unknown agent type");
}

}  // namespace huauv::rl
