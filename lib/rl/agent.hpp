// The interface the training loop uses: one off-policy actor-critic agent (DDPG, SAC or TD3)
// owning its networks, optimisers, replay buffer, exploration noise and random streams.
#pragma once
#include <cstddef>
#include <cstdint>
#include <memory>

#include "config/names.hpp"  // method_name
#include "config/params.hpp"
#include "common/serialize.hpp"

namespace huauv::rl {

struct UpdateStats {
  double critic_loss = 0;  // summed over twin critics (SAC, TD3)
  double actor_loss = 0;   // TD3: the last delayed actor update's loss
  double alpha = 0;        // SAC temperature used in this update
  double mean_q = 0;       // mean Q1(s, a) over the batch
  // SAC: mean log pi(a~|s) of the policy step's reparameterised actions; the temperature
  // gradient is -(mean_log_prob + target entropy).
  double mean_log_prob = 0;
  bool updated = false;
};

class Agent {
 public:
  virtual ~Agent() = default;
  // Action in [-1, 1]^act_dim. explore: DDPG/TD3 add noise, SAC samples its policy;
  // otherwise the deterministic action (SAC: tanh of the mean).
  virtual void act(const float* obs, float* action, bool explore) = 0;
  // terminal = collision (cuts the bootstrap); time-outs and arrivals are not terminal.
  virtual void store(const float* s, const float* a, float r, const float* s2, bool terminal) = 0;
  virtual std::size_t buffer_size() const = 0;
  // One gradient update if buffer_size() > warmup, else {updated = false}.
  virtual UpdateStats update() = 0;
  // Resets the OU state and decays the noise sigma.
  virtual void end_episode() = 0;
  // For evaluation with explore: restarts the action-noise stream from seed, zeroes the OU
  // state and sets the noise sigma (DDPG, TD3; SAC samples its policy and ignores it).
  // Training never calls it.
  virtual void reset_exploration(std::uint64_t seed, double noise_sigma) = 0;
  // Everything needed to continue bit-exactly: weights, targets, Adam moments and steps,
  // log_alpha and its Adam, the replay buffer, noise state and sigma, every Rng, counters.
  virtual void save(ByteWriter&) const = 0;
  // Throws FormatError (agent unchanged) on a truncated, corrupt or mismatching checkpoint.
  virtual void load(ByteReader&) = 0;
  // What the authors' scripts' load_models keeps of a saved agent, loaded into this (freshly
  // made) one; its optimisers, replay buffer, temperature, noise and counters stay new. SAC:
  // the policy and twin critics, targets := critics. DDPG/TD3: the target actor and critics
  // (what the authors' DDPG saves) into both the online and the target networks.
  // std::invalid_argument if `trained` is another method or its networks differ in shape.
  virtual void load_networks_from(const Agent& trained) = 0;
  virtual Method method() const = 0;
  // Runs the update arithmetic (the networks' GEMMs) on `threads` threads (>= 1; default 1).
  // Results are bit-identical for every count (rl/gemm.hpp), so it is no part of a checkpoint.
  virtual void set_threads(int threads) = 0;
  virtual double alpha() const { return 0.0; }
  // The actor's and critics' learning rates from now on: actor_lr and critic_lr times `scale`
  // (agent.lr_decay_to's schedule; 1 restores them exactly). Not saved: the trainer sets it
  // from the episode count before each training episode, a resumed one included.
  virtual void set_lr_scale(double scale) = 0;
};

// Stores one env transition the way the training loop does: an arrival is pushed
// arrival_repeats times (the authors' code: 3), anything else once. Returns the pushes.
int store_transition(Agent& agent, int arrival_repeats, const float* s, const float* a, float r, const float* s2,
                     bool arrived, bool terminal);

// Method::ddpg, sac or td3 (std::invalid_argument otherwise, or for bad params).
std::unique_ptr<Agent> make_agent(Method m, const AgentParams& p, int obs_dim, int act_dim,
                                  std::uint64_t seed);

}  // namespace huauv::rl
