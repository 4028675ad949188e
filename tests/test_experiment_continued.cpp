// The authors' test protocol (eval.continue_training): a fresh agent that holds only the saved
// networks, deterministic trials 0, 10, 20, ... that neither store nor update once the buffer
// passes the warmup, and one update per step in every other trial.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <random>
#include <vector>

#include "cli_test_util.hpp"
#include "config/config.hpp"
#include "experiment/train/continued_training.hpp"
#include "experiment/eval/eval.hpp"
#include "io/h5_output.hpp"
#include "rl/ddpg.hpp"
#include "rl/sac.hpp"
#include "rl/td3.hpp"

namespace fs = std::filesystem;
using namespace huauv;

namespace {

AgentParams small_params() {
  AgentParams p;
  p.actor_hidden = {16, 16};
  p.critic_hidden = {16, 16};
  p.batch_size = 16;
  p.buffer_size = 4000;
  p.warmup = 40;
  return p;
}

// Pushes n random transitions and makes n updates, so that every network (and every DDPG/TD3
// target) has moved away from its initial weights and from the others.
void train_a_little(rl::Agent& a, int n, unsigned seed) {
  std::mt19937 g(seed);
  std::uniform_real_distribution<float> u(-1, 1);
  std::vector<float> s(kObsDim), s2(kObsDim), act(kActDim);
  for (int i = 0; i < n; ++i) {
    for (auto& x : s) x = u(g);
    for (auto& x : s2) x = u(g);
    for (auto& x : act) x = u(g);
    a.store(s.data(), act.data(), u(g), s2.data(), i % 17 == 0);
    a.update();
  }
}

template <class T>
std::vector<T> params(const rl::Mlp<T>& m) {
  return std::vector<T>(m.params(), m.params() + m.num_params());
}

ExperimentConfig small_sac_config() {
  ExperimentConfig c = parse_config(kDefaultConfigYaml, "<default>");
  c.method = Method::sac;
  c.agent = small_params();
  c.agent.critic_loss.reset();  // the method's default
  return c;
}

}  // namespace

TEST(LoadNetworksFrom, SacKeepsPolicyAndCriticsOnlyWithTargetsEqualToCritics) {
  const AgentParams p = small_params();
  rl::Sac trained(p, kObsDim, kActDim, 1);
  train_a_little(trained, 200, 7);
  AgentParams fresh_p = p;
  fresh_p.init_alpha = 1.0;
  rl::Sac fresh(fresh_p, kObsDim, kActDim, 2);
  fresh.load_networks_from(trained);
  const auto& t = trained.learner();
  const auto& f = fresh.learner();
  EXPECT_EQ(params(f.actor), params(t.actor));
  EXPECT_EQ(params(f.q1), params(t.q1));
  EXPECT_EQ(params(f.q2), params(t.q2));
  EXPECT_EQ(params(f.q1_target), params(t.q1));  // not t.q1_target, which lags after 200 updates
  EXPECT_NE(params(t.q1_target), params(t.q1));
  EXPECT_EQ(params(f.q2_target), params(t.q2));
  // Everything else is new: an empty buffer, no updates, and the restart temperature.
  EXPECT_EQ(fresh.buffer_size(), 0u);
  EXPECT_EQ(fresh.updates(), 0);
  EXPECT_DOUBLE_EQ(fresh.alpha(), 1.0);
  EXPECT_NE(trained.alpha(), 1.0);
  // So the deterministic actions are the trained agent's.
  std::vector<float> o(kObsDim, 0.3f), a1(kActDim), a2(kActDim);
  trained.act(o.data(), a1.data(), false);
  fresh.act(o.data(), a2.data(), false);
  EXPECT_EQ(a1, a2);
}

TEST(LoadNetworksFrom, DdpgAndTd3LoadTheTargetNetworksIntoBoth) {
  const AgentParams p = small_params();
  rl::Ddpg trained(p, kObsDim, kActDim, 1);
  train_a_little(trained, 200, 8);
  rl::Ddpg fresh(p, kObsDim, kActDim, 2);
  fresh.load_networks_from(trained);
  const auto& t = trained.learner();
  const auto& f = fresh.learner();
  ASSERT_NE(params(t.actor), params(t.actor_target));
  EXPECT_EQ(params(f.actor), params(t.actor_target));
  EXPECT_EQ(params(f.actor_target), params(t.actor_target));
  EXPECT_EQ(params(f.critic), params(t.critic_target));
  EXPECT_EQ(params(f.critic_target), params(t.critic_target));
  EXPECT_EQ(fresh.buffer_size(), 0u);

  rl::Td3 t3(p, kObsDim, kActDim, 1);
  train_a_little(t3, 200, 9);
  rl::Td3 f3(p, kObsDim, kActDim, 2);
  f3.load_networks_from(t3);
  EXPECT_EQ(params(f3.learner().actor), params(t3.learner().actor_target));
  EXPECT_EQ(params(f3.learner().q2), params(t3.learner().q2_target));
  EXPECT_EQ(params(f3.learner().q2_target), params(t3.learner().q2_target));
}

TEST(LoadNetworksFrom, RefusesAnotherMethodOrShape) {
  const AgentParams p = small_params();
  rl::Sac sac(p, kObsDim, kActDim, 1);
  rl::Ddpg ddpg(p, kObsDim, kActDim, 1);
  EXPECT_THROW(sac.load_networks_from(ddpg), std::invalid_argument);
  EXPECT_THROW(ddpg.load_networks_from(sac), std::invalid_argument);
  AgentParams wide = p;
  wide.actor_hidden = {32, 16};
  rl::Sac other(wide, kObsDim, kActDim, 1);
  EXPECT_THROW(sac.load_networks_from(other), std::invalid_argument);
}

TEST(ContinuedTraining, DeterministicEveryTenthTrialAndOneUpdatePerStepElsewhere) {
  const ExperimentConfig cfg = small_sac_config();
  auto trained = rl::make_agent(Method::sac, cfg.agent, kObsDim, kActDim, 5);
  train_a_little(*trained, 100, 10);
  std::atomic<bool> stop{false};
  const int trials = 12;

  struct Run {
    std::vector<TrialResult> trials;
    std::vector<std::int64_t> updates, stored;  // after each trial
    std::vector<float> actor;
  };
  auto run = [&](const std::string& out) {
    ContinuedTrainingTest ct(cfg, *trained, 77);
    EXPECT_DOUBLE_EQ(ct.agent().alpha(), 1.0);  // eval.restart_alpha's default, the authors'
    EvalOptions opt;
    opt.trials = trials;
    opt.seed = 500;
    opt.out = out;
    opt.record_trajectories = false;
    ct.attach(opt);
    Run r;
    run_eval(cfg, "", opt, ct.policy(), stop, [&](int, const TrialResult& t) {
      r.trials.push_back(t);
      r.updates.push_back(ct.updates());
      r.stored.push_back(ct.stored());
    });
    r.actor = params(dynamic_cast<const rl::Sac&>(ct.agent()).learner().actor);
    return r;
  };
  const fs::path h5 = test::tmp_path("huauv_lib_continued_", "ct.h5");
  const Run a = run(h5.string());
  ASSERT_EQ(a.trials.size(), static_cast<std::size_t>(trials));
  {
    const io::H5Reader f(h5.string());
    EXPECT_EQ(f.get_attr_string("/", "policy"), "continued_training");
    // The file's learner columns are the learner after each trial: no update before trial 1
    // leaves alpha at the restart value; updates then lower it (the target entropy -3 is far
    // below a policy at alpha 1).
    EXPECT_EQ(f.read_i64("/eval/updates"), a.updates);
    const std::vector<double> alpha = f.read_f64("/eval/alpha");
    ASSERT_EQ(alpha.size(), static_cast<std::size_t>(trials));
    EXPECT_DOUBLE_EQ(alpha[0], 1.0);
    EXPECT_LT(alpha.back(), alpha[0]);
  }

  // Trial 0 acts deterministically with the trained networks: it is the deterministic
  // evaluation's trial 0 of the same seed.
  EvalOptions det;
  det.trials = 1;
  det.seed = 500;
  det.record_trajectories = false;
  std::vector<TrialResult> d;
  run_eval(cfg, "", det,
           [&](const Observation& o) {
             float act[kActDim];
             trained->act(o.data(), act, false);
             return Eigen::Vector3d(act[0], act[1], act[2]);
           },
           stop, [&](int, const TrialResult& t) { d.push_back(t); });
  EXPECT_EQ(a.trials[0].steps, d[0].steps);
  EXPECT_EQ(a.trials[0].t_air, d[0].t_air);
  EXPECT_EQ(a.updates[0], 0);  // a deterministic trial never updates

  // Count the updates each trial must make: one per step of an exploring trial once the buffer
  // holds more than the warmup (stored before the update); none in trials 0 and 10.
  const int warmup = cfg.agent.warmup;
  std::int64_t prev_u = 0, prev_s = 0;
  for (int i = 0; i < trials; ++i) {
    const std::int64_t du = a.updates[i] - prev_u, ds = a.stored[i] - prev_s;
    const int steps = a.trials[i].steps;
    const int extra = a.trials[i].success ? cfg.agent.arrival_repeats - 1 : 0;
    if (i % 10 == 0) {
      EXPECT_EQ(du, 0) << "trial " << i;
      if (prev_s > warmup) {
        EXPECT_EQ(ds, 0) << "trial " << i;
      }
    } else {
      EXPECT_EQ(ds, steps + extra) << "trial " << i;
      if (prev_s > warmup) {
        EXPECT_EQ(du, steps) << "trial " << i;
      }
      EXPECT_LE(du, steps);
    }
    prev_u = a.updates[i];
    prev_s = a.stored[i];
  }
  ASSERT_GT(a.stored[9], warmup) << "the test needs trial 10 to start past the warmup";
  EXPECT_GT(a.updates.back(), 0);
  EXPECT_NE(a.actor, params(dynamic_cast<const rl::Sac&>(*trained).learner().actor));

  // Same config, checkpoint and seed: the same trials and the same final networks, bit for bit.
  const Run b = run("");
  for (int i = 0; i < trials; ++i) {
    EXPECT_EQ(a.trials[i].steps, b.trials[i].steps);
    EXPECT_EQ(a.trials[i].t_under, b.trials[i].t_under);
  }
  EXPECT_EQ(a.actor, b.actor);
}

TEST(ContinuedTraining, RestartAlphaSetsOrKeepsTheTemperature) {
  ExperimentConfig cfg = small_sac_config();
  auto trained = rl::make_agent(Method::sac, cfg.agent, kObsDim, kActDim, 5);
  train_a_little(*trained, 100, 11);
  ASSERT_GT(std::abs(trained->alpha() - cfg.agent.init_alpha), 1e-3);  // 60 updates moved it
  cfg.eval.restart_alpha = 0.3;
  EXPECT_NEAR(ContinuedTrainingTest(cfg, *trained, 1).agent().alpha(), 0.3, 1e-6);
  cfg.eval.restart_alpha = 0;  // keep the checkpoint's
  EXPECT_NEAR(ContinuedTrainingTest(cfg, *trained, 1).agent().alpha(), trained->alpha(), 1e-6 * trained->alpha());
  // DDPG has no temperature: the key changes nothing and is accepted.
  cfg.method = Method::ddpg;
  auto ddpg = rl::make_agent(Method::ddpg, cfg.agent, kObsDim, kActDim, 5);
  EXPECT_EQ(ContinuedTrainingTest(cfg, *ddpg, 1).agent().alpha(), 0.0);
}

TEST(ContinuedTraining, ConfigRefusesLeeAndExploreWithIt) {
  auto parse = [](const std::string& y) { return parse_config(y, "t.yaml"); };
  EXPECT_NO_THROW(parse("scenario: env1\nmethod: sac\neval: {continue_training: true}\n"));
  try {
    parse("scenario: env1\nmethod: lee\neval: {continue_training: true}\n");
    ADD_FAILURE() << "lee accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("eval.continue_training"), std::string::npos) << e.what();
  }
  try {
    parse("scenario: env1\nmethod: sac\neval: {continue_training: true, explore: true}\n");
    ADD_FAILURE() << "explore accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("eval.explore false"), std::string::npos) << e.what();
  }
}

// agent.mirror_augmentation holds in the continued-training test as in training: every stored
// transition goes in twice (itself and its y-mirror image), so an exploring trial stores
// 2 (steps + extra arrival repeats) and the buffer holds exactly what was counted.
TEST(ContinuedTraining, MirrorAugmentationStoresEveryTransitionTwice) {
  ExperimentConfig cfg = small_sac_config();
  cfg.agent.mirror_augmentation = true;
  auto trained = rl::make_agent(Method::sac, cfg.agent, kObsDim, kActDim, 5);
  train_a_little(*trained, 100, 12);
  std::atomic<bool> stop{false};
  ContinuedTrainingTest ct(cfg, *trained, 78);
  EvalOptions opt;
  opt.trials = 3;
  opt.seed = 600;
  opt.record_trajectories = false;
  ct.attach(opt);
  std::vector<TrialResult> trials;
  std::vector<std::int64_t> stored;
  run_eval(cfg, "", opt, ct.policy(), stop, [&](int, const TrialResult& t) {
    trials.push_back(t);
    stored.push_back(ct.stored());
  });
  ASSERT_EQ(trials.size(), 3u);
  for (int i = 1; i < 3; ++i) {  // trials 1 and 2 explore: every step is stored
    const int extra = trials[i].success ? cfg.agent.arrival_repeats - 1 : 0;
    EXPECT_EQ(stored[i] - stored[i - 1], 2 * (trials[i].steps + extra)) << "trial " << i;
  }
  EXPECT_EQ(ct.agent().buffer_size(), static_cast<std::size_t>(stored.back()));
  EXPECT_EQ(stored[0] % 2, 0);  // trial 0 stores pairs too, while the buffer fills
}
