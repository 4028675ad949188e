// The authors' whole Table II test (results/ablations.md, "Continued training"). Their scripts
// (sac_air3D_tanh_3layers.py, ddpg_air3D_tanh_3layers.py) test a saved agent by restarting
// their training loop from it with testing:=true, and is_training stays True:
// - load_models keeps only the networks. The replay buffer, the Adam states and, for SAC, log α
//   start anew; their log α starts at 0, so α restarts at 1 (training ends near 0.01-0.05;
//   eval.restart_alpha changes it).
// - Test episode ep (counted on from the loaded episode, 960 or 1000, a multiple of 10) acts
//   deterministically when ep % 10 == 0, and is then stored only while the buffer holds no
//   more than the warmup, and never updates.
// - Every other episode acts as in training (SAC samples its policy, DDPG adds OU noise at
//   eval.noise_sigma), is stored (arrivals agent.arrival_repeats times), and makes one update
//   per step once the buffer holds more than the warmup.
// agent.mirror_augmentation (beyond the paper) stores every stored transition's y-mirror image
// too, as training does.
// Not modelled: their episodes go on after an arrival (back to the start, same target) until
// a collision or 500 steps; ours end at the arrival, as every Table II trial (docs/model.md §5).
#pragma once
#include <cstdint>
#include <memory>
#include <optional>

#include "config/params.hpp"
#include "env/nav_env.hpp"
#include "experiment/eval/eval.hpp"
#include "rl/agent.hpp"

namespace huauv {

class ContinuedTrainingTest {
 public:
  // Their `ep % 10 == 0` episodes act deterministically.
  static constexpr int kDeterministicEvery = 10;

  // A fresh agent of cfg.method (seeded from `seed`) holding `trained`'s networks
  // (rl::Agent::load_networks_from). SAC's α starts at cfg.eval.restart_alpha (default 1, the
  // authors'), or at the checkpoint's when that is 0.
  ContinuedTrainingTest(const ExperimentConfig& cfg, const rl::Agent& trained, std::uint64_t seed);
  // attach() and policy() hand out callbacks that point at this object.
  ContinuedTrainingTest(const ContinuedTrainingTest&) = delete;
  ContinuedTrainingTest& operator=(const ContinuedTrainingTest&) = delete;

  // Sets opt's policy_kind, begin_trial, on_transition and learner_state; `policy()` is the
  // policy to pass to run_eval with it. Trials must run in order, once each (run_eval does).
  void attach(EvalOptions& opt);
  Policy policy();

  bool trial_explores(int trial) const { return trial % kDeterministicEvery != 0; }
  std::int64_t updates() const { return updates_; }
  std::int64_t stored() const { return stored_; }
  const rl::Agent& agent() const { return *agent_; }

 private:
  void on_transition(const Observation& s, const Eigen::Vector3d& a, const StepResult& r, const Observation& s2);

  int warmup_, arrival_repeats_;
  double noise_sigma_;
  std::unique_ptr<rl::Agent> agent_;
  std::optional<YMirror> mirror_;
  int trial_ = -1;
  std::int64_t updates_ = 0, stored_ = 0;
};

}  // namespace huauv
