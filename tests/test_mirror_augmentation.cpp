// agent.mirror_augmentation through the training loop: every stored transition is stored again
// reflected in y, and a briefly trained augmented agent's deterministic policy is closer to
// the mirror symmetry pi(m(s)) = m(pi(s)) than the same agent trained without it; so are the
// shipped env-2 SAC agents of results/mirror_augmented/ against the headline ones.
//   HUAUV_MIRROR_SEEDS=5 build/tests/test_mirror_augmentation   prints the asymmetries per seed
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"  // GCC 12 false positive in Eigen AVX-512

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "config/config.hpp"
#include "env/nav_env.hpp"
#include "experiment/train/checkpoint.hpp"
#include "experiment/policy/policy_file.hpp"
#include "experiment/train/train.hpp"
#include "io/h5_output.hpp"
#include "rl/agent.hpp"

namespace fs = std::filesystem;
using namespace huauv;

namespace {

// Small networks, short episodes, an update per env step once 64 transitions are in; the slower
// actor (1e-4) keeps the deterministic actors from saturating their yaw output at +-1 within
// this budget, where pi(m(s)) - m(pi(s)) is 2 whatever the critic learned.
ExperimentConfig config(const std::string& method, bool mirror) {
  return parse_config("scenario: env1\nmethod: " + method +
                          "\n"
                          "agent: {actor_hidden: [32, 32], critic_hidden: [32, 32], batch_size: 32, buffer_size: 20000,\n"
                          "        actor_lr: 1.0e-4, warmup: 64, mirror_augmentation: " +
                          (mirror ? "true" : "false") +
                          "}\n"
                          "task: {max_steps: 60, train_arrival_radius: 0.5, progress_reward: 10.0}\n"
                          "train: {eval_every: 0, checkpoint_every: 1000}\n",
                      "t.yaml");
}

struct TrainedRun {
  std::unique_ptr<rl::Agent> agent;
  std::int64_t env_steps = 0, training_arrivals = 0;
};

TrainedRun train(const std::string& method, bool mirror, std::uint64_t seed, int episodes) {
  const ExperimentConfig c = config(method, mirror);
  const fs::path out = fs::temp_directory_path() / ("huauv_mirror_" + std::to_string(::getpid())) /
                       (method + (mirror ? "_on_" : "_off_") + std::to_string(seed));
  fs::remove_all(out);
  TrainOptions o;
  o.episodes = episodes;
  o.seed = seed;
  o.out_dir = out.string();
  o.config_yaml = dump_config(c);
  std::atomic<bool> no_stop{false};
  run_training(c, o, no_stop);
  TrainedRun r;
  r.agent = rl::make_agent(c.method, c.agent, kObsDim, kActDim, 0);
  load_agent_from_checkpoint(checkpoint_path(out.string()), *r.agent);
  io::H5Reader f((out / "train.h5").string());
  r.env_steps = f.read_i64("/episodes/env_steps").back();
  for (const auto a : f.read_i64("/episodes/arrivals")) r.training_arrivals += a;  // eval_every 0: all train
  fs::remove_all(out);
  return r;
}

// One random-action flight of up to 40 steps from env's current state: each observation and its
// mirror image, so a set of such flights is itself symmetric.
void add_random_flight(NavEnv& env, const YMirror& m, Rng& rng, std::vector<Observation>& states) {
  for (int k = 0; k < 40; ++k) {
    states.push_back(env.observation());
    states.push_back(m.observation(env.observation()));
    if (env.step(Eigen::Vector3d(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1))).done()) break;
  }
}

// A fixed set of states: random-action flights of the training protocol in env 1.
std::vector<Observation> fixed_states() {
  const ExperimentConfig c = config("sac", false);
  const YMirror m(c);
  NavEnv env(c);
  Rng rng(2024);
  std::vector<Observation> states;
  for (int e = 0; e < 8; ++e) {
    env.reset_training(Rng::derive(99, e), e);
    add_random_flight(env, m, rng, states);
  }
  return states;
}

// mean over s of |pi(m(s)) - m(pi(s))| (Euclidean norm over the 3 action components);
// act(obs, action) is the deterministic policy pi.
template <class Act>
double asymmetry(Act&& act, const YMirror& m, const std::vector<Observation>& states) {
  double sum = 0;
  for (const Observation& s : states) {
    float a[kActDim], am[kActDim];
    act(s.data(), a);
    act(m.observation(s).data(), am);
    const auto ma = m.action(a);
    double d2 = 0;
    for (int i = 0; i < kActDim; ++i) d2 += (am[i] - ma[i]) * double(am[i] - ma[i]);
    sum += std::sqrt(d2);
  }
  return sum / static_cast<double>(states.size());
}

constexpr int kEpisodes = 40;
// The shipped agents' measured ratio of mean asymmetries, augmented / plain, is 0.60 (seeds 0-3
// of results/mirror_augmented/ against the headline seeds 4-7, per seed 0.51-0.77 against
// 0.85-1.18; docs/mirror_augmentation.md).
constexpr double kShippedMargin = 0.8;

}  // namespace

// The augmented run stores each transition twice (arrivals arrival_repeats times, then their
// mirror images as often): its buffer holds exactly twice the pushes of its env steps.
TEST(MirrorAugmentation, StoresEveryTransitionTwice) {
  const TrainedRun off = train("ddpg", false, 3, 6);
  const TrainedRun on = train("ddpg", true, 3, 6);
  const int extra = config("ddpg", false).agent.arrival_repeats - 1;
  EXPECT_EQ(off.agent->buffer_size(), static_cast<std::size_t>(off.env_steps + extra * off.training_arrivals));
  EXPECT_EQ(on.agent->buffer_size(), static_cast<std::size_t>(2 * (on.env_steps + extra * on.training_arrivals)));
  EXPECT_GT(on.env_steps, 100);
}

class MirrorSymmetry : public ::testing::TestWithParam<std::string> {};

// Same seeds, same episode budget (40 episodes of 60 steps, one update per step). The margin
// comes from seeds 1..5 (docs/mirror_augmentation.md): augmented / unaugmented mean asymmetry
// for SAC 0.25 (per seed 0.05 to 0.60; 0.27 with task.rng_streams 1); seeds 1..3 here give 0.37.
// TD3 and DDPG are not asserted: at this budget their actors often saturate the yaw output, and
// the effect follows the random numbers (TD3 0.58 with the old streams, 1.11 with the new ones;
// DDPG 0.77 and 0.59).
TEST_P(MirrorSymmetry, AugmentedPolicyIsCloserToSymmetric) {
  const std::string method = GetParam();
  const double margin = 0.5;
  const std::vector<Observation> states = fixed_states();
  ASSERT_GT(states.size(), 200u);
  const int seeds = std::getenv("HUAUV_MIRROR_SEEDS") ? std::atoi(std::getenv("HUAUV_MIRROR_SEEDS")) : 3;
  double sum_off = 0, sum_on = 0;
  for (int seed = 1; seed <= seeds; ++seed) {
    TrainedRun off = train(method, false, seed, kEpisodes);
    TrainedRun on = train(method, true, seed, kEpisodes);
    const YMirror m(config("sac", false));
    auto pi = [](rl::Agent& agent) { return [&agent](const float* o, float* a) { agent.act(o, a, false); }; };
    const double a_off = asymmetry(pi(*off.agent), m, states), a_on = asymmetry(pi(*on.agent), m, states);
    sum_off += a_off;
    sum_on += a_on;
    if (std::getenv("HUAUV_MIRROR_SEEDS"))
      std::printf("%s seed %d: asymmetry off %.4f on %.4f ratio %.3f\n", method.c_str(), seed, a_off, a_on,
                  a_on / a_off);
  }
  EXPECT_LT(sum_on, margin * sum_off) << method << ": mean asymmetry augmented " << sum_on / seeds
                                      << ", unaugmented " << sum_off / seeds;
}

INSTANTIATE_TEST_SUITE_P(Methods, MirrorSymmetry, ::testing::Values("sac"),
                         [](const auto& info) { return info.param; });

namespace {

// Env-2 states near the Table II starts: from each test's start and its mirror image, random-action
// flights toward the test's target (or its mirror image).
std::vector<Observation> env2_test_states(const ExperimentConfig& c) {
  const YMirror m(c);
  NavEnv env(c);
  Rng rng(2025);
  std::vector<Observation> states;
  std::uint64_t seed = 0;
  for (const ScenarioTest& t : c.scenario.tests)
    for (const double side : {1.0, -1.0}) {
      const Vector3 start(t.start[0], side * t.start[1], t.start[2]), target(t.target[0], side * t.target[1], t.target[2]);
      for (int f = 0; f < 4; ++f) {
        env.reset(start, side * c.scenario.start_yaw, target, ++seed);
        add_random_flight(env, m, rng, states);
      }
    }
  return states;
}

}  // namespace

// The shipped env-2 SAC agents: the headline ones (models/sac_env2_s4..s7, no augmentation)
// against the same training with agent.mirror_augmentation (every policy of
// models/mirror_augmented/manifest.csv), over env-2 states near the Table II starts.
TEST(MirrorSymmetry, ShippedEnv2SacAugmentedIsCloserToSymmetric) {
  const std::string models = std::string(HUAUV_SOURCE_DIR) + "/models/";
  std::vector<std::string> plain, augmented;
  for (int s = 4; s <= 7; ++s) plain.push_back(models + "sac_env2_s" + std::to_string(s) + ".policy");
  {  // every policy of models/mirror_augmented/manifest.csv (its first column), once
    std::ifstream in(models + "mirror_augmented/manifest.csv");
    ASSERT_TRUE(in) << models << "mirror_augmented/manifest.csv";
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
      const std::string f = std::string(HUAUV_SOURCE_DIR) + "/" + line.substr(0, line.find(','));
      if (std::find(augmented.begin(), augmented.end(), f) == augmented.end()) augmented.push_back(f);
    }
  }
  ASSERT_GE(augmented.size(), 2u);
  const PolicyFile first = load_policy_file(plain.front());
  const ExperimentConfig c = parse_config(first.config_yaml, plain.front());
  const YMirror m(c);
  const std::vector<Observation> states = env2_test_states(c);
  ASSERT_GT(states.size(), 400u);
  auto mean_asymmetry = [&](const std::vector<std::string>& files, const char* label) {
    double sum = 0;
    for (const auto& f : files) {
      PolicyFile p = load_policy_file(f);
      const double a = asymmetry([&p](const float* o, float* act) { p.policy.act(o, act); }, m, states);
      std::printf("%s %s: asymmetry %.4f\n", label, fs::path(f).filename().c_str(), a);
      sum += a;
    }
    return sum / static_cast<double>(files.size());
  };
  const double a_plain = mean_asymmetry(plain, "plain"), a_aug = mean_asymmetry(augmented, "augmented");
  std::printf("mean asymmetry: plain %.4f, augmented %.4f, ratio %.3f\n", a_plain, a_aug, a_aug / a_plain);
  EXPECT_LT(a_aug, kShippedMargin * a_plain);
}
