// The deterministic policy of a trained agent on its own (docs/model.md §5, §6): the actor network
// and the head that turns its output into an action, without critics, optimisers, replay buffer
// or noise. It acts exactly as the agent's act(obs, action, explore = false): DDPG and TD3 output
// the action (tanh layer), SAC outputs [mean, log_std] and acts with tanh(mean).
#pragma once
#include <vector>

#include "config/params.hpp"
#include "rl/agent.hpp"
#include "rl/mlp.hpp"

namespace huauv::rl {

// The actor a method builds for a config: layer sizes and activations.
struct ActorShape {
  std::vector<int> sizes;  // {obs_dim, actor_hidden..., out}; out = act_dim, SAC 2 * act_dim
  Activation hidden = Activation::relu;
  Activation output = Activation::tanh;
};
// std::invalid_argument for Method::lee.
ActorShape actor_shape(Method m, const AgentParams& p, int obs_dim, int act_dim);

class DeterministicPolicy {
 public:
  // `actor` must have the shape of actor_shape(m, ...) for some hidden sizes and act_dim
  // (std::invalid_argument otherwise).
  DeterministicPolicy(Method m, Mlp<float> actor, int act_dim);
  DeterministicPolicy(const DeterministicPolicy& o) : DeterministicPolicy(o.method_, o.actor_, o.act_dim_) {}

  // obs [obs_dim] -> action [act_dim] in [-1, 1].
  void act(const float* obs, float* action);

  Method method() const { return method_; }
  const Mlp<float>& actor() const { return actor_; }
  int obs_dim() const { return actor_.in_dim(); }
  int act_dim() const { return act_dim_; }

 private:
  Method method_;
  Mlp<float> actor_;
  int act_dim_;
  MlpWorkspace<float> ws_;  // batch 1, as the agents' act workspace
};

// A copy of the trained agent's policy network (the online actor, which act() uses).
DeterministicPolicy deterministic_policy(const Agent& agent);

}  // namespace huauv::rl
