// agent.lr_decay_to: the actor's and critics' learning rates fall linearly over the training's
// episodes. The schedule is the line from 1 to the fraction; an agent whose rates are scaled
// learns exactly as one built with the scaled rates; a training with the schedule is not the
// constant-rate one, and resumes into its own straight run bit for bit; bad values exit 2.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "cli_test_util.hpp"
#include "common/rng.hpp"
#include "common/serialize.hpp"
#include "config/config.hpp"
#include "experiment/train/train.hpp"
#include "rl/agent.hpp"
#include "train_test_util.hpp"

namespace fs = std::filesystem;
using namespace huauv;
using huauv::test::agent_bytes;
using huauv::test::run_huauv;
using huauv::test::tmp_path;
using huauv::test::train_opts;

namespace {

std::string yaml(const std::string& method, double decay_to) {
  return "scenario: env1\nmethod: " + method +
         "\n"
         "agent: {actor_hidden: [32, 32], critic_hidden: [32, 32], batch_size: 32, buffer_size: 2000, warmup: 32, "
         "lr_decay_to: " + std::to_string(decay_to) + "}\n"
         "task: {max_steps: 25, train_arrival_radius: 0.5, progress_reward: 10.0}\n"
         "train: {eval_every: 3, checkpoint_every: 2}\n";
}

fs::path dir(const std::string& name) {
  const fs::path d = tmp_path("huauv_lr_decay_", name);
  fs::remove_all(d);
  return d;
}

std::vector<std::uint8_t> bytes_of(const rl::Agent& a) {
  ByteWriter w;
  a.save(w);
  return w.take();
}

}  // namespace

TEST(LrSchedule, LinearFromOneAtTheFirstEpisodeToTheFractionAfterTheLast) {
  EXPECT_EQ(lr_schedule_scale(0.1, 0, 2500), 1.0);
  EXPECT_DOUBLE_EQ(lr_schedule_scale(0.1, 1250, 2500), 0.55);
  EXPECT_DOUBLE_EQ(lr_schedule_scale(0.1, 2500, 2500), 0.1);
  EXPECT_DOUBLE_EQ(lr_schedule_scale(0.5, 1, 4), 0.875);
  EXPECT_EQ(lr_schedule_scale(1.0, 1234, 2500), 1.0);  // the default: constant
}

class LrScale : public ::testing::TestWithParam<Method> {};

// Adam's step is lr / (1 - beta1^t) times the moments' ratio: scaling lr is the whole change, so
// an agent at scale 0.25 is bit for bit the agent built with rates 0.25 x, and scale 1 after
// another scale gives the built rates back exactly.
TEST_P(LrScale, ScaledAgentLearnsAsOneBuiltWithTheScaledRates) {
  AgentParams p;
  p.actor_hidden = p.critic_hidden = {32, 32};
  p.batch_size = 16;
  p.warmup = 16;
  p.actor_lr = 3e-4;
  p.critic_lr = 1e-3;
  AgentParams q = p;
  q.actor_lr = p.actor_lr * 0.25;
  q.critic_lr = p.critic_lr * 0.25;
  auto scaled = rl::make_agent(GetParam(), p, kObsDim, kActDim, 7);
  auto built = rl::make_agent(GetParam(), q, kObsDim, kActDim, 7);
  auto constant = rl::make_agent(GetParam(), p, kObsDim, kActDim, 7);
  auto restored = rl::make_agent(GetParam(), p, kObsDim, kActDim, 7);
  Rng rng(11);
  std::vector<float> s(kObsDim), s2(kObsDim), a(kActDim);
  for (int i = 0; i < 64; ++i) {
    for (auto& x : s) x = static_cast<float>(rng.uniform(-1, 1));
    for (auto& x : s2) x = static_cast<float>(rng.uniform(-1, 1));
    for (auto& x : a) x = static_cast<float>(rng.uniform(-1, 1));
    const float r = static_cast<float>(rng.uniform(-1, 1));
    for (rl::Agent* ag : {scaled.get(), built.get(), constant.get(), restored.get()})
      ag->store(s.data(), a.data(), r, s2.data(), i % 17 == 0);
  }
  scaled->set_lr_scale(0.25);
  restored->set_lr_scale(0.25);
  restored->set_lr_scale(1.0);
  for (int k = 0; k < 10; ++k)
    for (rl::Agent* ag : {scaled.get(), built.get(), constant.get(), restored.get()}) ASSERT_TRUE(ag->update().updated);
  EXPECT_EQ(bytes_of(*scaled), bytes_of(*built));
  EXPECT_EQ(bytes_of(*restored), bytes_of(*constant));
  EXPECT_NE(bytes_of(*scaled), bytes_of(*constant));
}

INSTANTIATE_TEST_SUITE_P(Methods, LrScale, ::testing::Values(Method::ddpg, Method::sac, Method::td3));

// The schedule is wired to the training loop: it changes the run, and a run stopped halfway
// resumes into the straight one (the scale follows the episode count, and is not saved).
TEST(LrDecayTraining, ChangesTheRunAndResumesIntoTheStraightRun) {
  const ExperimentConfig flat = parse_config(yaml("ddpg", 1.0), "t.yaml");
  const ExperimentConfig decay = parse_config(yaml("ddpg", 0.2), "t.yaml");
  ASSERT_EQ(decay.agent.lr_decay_to, 0.2);
  const fs::path f = dir("flat"), straight = dir("straight");
  huauv::test::expect_stopped_run_resumes_into_straight(decay, decay, straight, dir("split"), 6, 3);
  std::atomic<bool> no_stop{false};
  run_training(flat, train_opts(flat, f, 6, false), no_stop);
  EXPECT_NE(agent_bytes(flat, f), agent_bytes(decay, straight));
}

TEST(LrDecayConfig, OutOfRangeExitsTwoNamingTheKey) {
  for (const char* v : {"0", "1.5", "-0.1"}) {
    const auto r = run_huauv(std::string("config show default --set agent.lr_decay_to=") + v);
    EXPECT_EQ(r.rc, 2) << v;
    EXPECT_NE(r.out.find("agent.lr_decay_to"), std::string::npos) << v << ": " << r.out;
  }
}
