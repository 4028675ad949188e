// Analytic floating-point operation counts of the agents' updates: 2 m n k per matrix product,
// counting exactly the products the implementation performs (forward passes, weight gradients,
// input gradients; no first-layer input gradient except the critic's action rows), over every
// network an update touches. Element-wise work (activations, losses, Adam, Polyak) is excluded.
#pragma once
#include "config/params.hpp"

namespace huauv::rl {

// FLOPs of the three stages of one update(): the TD targets, the critic loss with its
// gradients, the actor loss with its gradients (TD3: averaged over policy_delay updates).
struct UpdateFlops {
  double targets = 0, critic = 0, actor = 0;
  double total() const { return targets + critic + actor; }
};
UpdateFlops update_stage_flops(Method m, const AgentParams& p, int obs_dim = 26, int act_dim = 3);
// FLOPs of one update(), the sum of its stages. Method::lee gives 0.
double update_flops(Method m, const AgentParams& p, int obs_dim = 26, int act_dim = 3);
// FLOPs of one act() (batch-1 actor forward).
double actor_inference_flops(Method m, const AgentParams& p, int obs_dim = 26, int act_dim = 3);

}  // namespace huauv::rl
