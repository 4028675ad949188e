#include "experiment/train/continued_training.hpp"

#include <stdexcept>

#include "common/rng_streams.hpp"

namespace huauv {

namespace {
AgentParams restart_params(const ExperimentConfig& cfg, const rl::Agent& trained) {
  AgentParams p = cfg.agent;
  if (cfg.method == Method::sac) p.init_alpha = cfg.eval.restart_alpha > 0 ? cfg.eval.restart_alpha : trained.alpha();
  return p;
}
}  // namespace

ContinuedTrainingTest::ContinuedTrainingTest(const ExperimentConfig& cfg, const rl::Agent& trained, std::uint64_t seed)
    : warmup_(cfg.agent.warmup),
      arrival_repeats_(cfg.agent.arrival_repeats),
      noise_sigma_(cfg.eval.noise_sigma),
      agent_(rl::make_agent(cfg.method, restart_params(cfg, trained), obs_dim(cfg.task), kActDim,
                            Rng::derive(seed, rng_stream::kRestart))) {
  agent_->load_networks_from(trained);
  agent_->set_threads(cfg.compute.threads);
  if (cfg.agent.mirror_augmentation) mirror_.emplace(cfg);
}

void ContinuedTrainingTest::attach(EvalOptions& opt) {
  opt.policy_kind = PolicyKind::continued_training;
  opt.begin_trial = [this](std::uint64_t noise_seed) {
    ++trial_;
    agent_->reset_exploration(noise_seed, noise_sigma_);
  };
  opt.on_transition = [this](const Observation& s, const Eigen::Vector3d& a, const StepResult& r,
                             const Observation& s2) { on_transition(s, a, r, s2); };
  opt.learner_state = [this] { return LearnerState{agent_->alpha(), updates_}; };
}

Policy ContinuedTrainingTest::policy() {
  return [this](const Observation& o) {
    if (trial_ < 0) throw std::logic_error("ContinuedTrainingTest: policy called before begin_trial");
    float act[kActDim];
    agent_->act(o.data(), act, trial_explores(trial_));
    return Eigen::Vector3d(act[0], act[1], act[2]);
  };
}

void ContinuedTrainingTest::on_transition(const Observation& s, const Eigen::Vector3d& a, const StepResult& r,
                                          const Observation& s2) {
  const bool explores = trial_explores(trial_);
  // The authors' condition: stored in training episodes, and in evaluating ones while the
  // buffer is still filling.
  if (explores || agent_->buffer_size() <= static_cast<std::size_t>(warmup_)) {
    const float af[kActDim] = {static_cast<float>(a.x()), static_cast<float>(a.y()), static_cast<float>(a.z())};
    stored_ += rl::store_transition(*agent_, arrival_repeats_, s.data(), af, static_cast<float>(r.reward), s2.data(),
                                    r.arrived, r.collision);
    if (mirror_) {
      const Observation ms = mirror_->observation(s), ms2 = mirror_->observation(s2);
      stored_ += rl::store_transition(*agent_, arrival_repeats_, ms.data(), mirror_->action(af).data(),
                                      static_cast<float>(r.reward), ms2.data(), r.arrived, r.collision);
    }
  }
  if (explores && agent_->update().updated) ++updates_;
}

}  // namespace huauv
