// Goal relabelling (agent.her, experiment/train/her.hpp) and tank-wide start sampling
// (task.start_sampling: tank), against NavEnv itself:
//   - on states of real flights, in air and under water, in env 1 and env 2, with and without
//     the progress term: a relabelled observation, reward, arrival and next observation equal
//     what NavEnv gives at that state for that target, bit for bit;
//   - a collision stays terminal with its reward, a relabelled arrival gets reward_arrive;
//   - the strategies draw their goals from the right steps of the right target segment;
//   - arrival repeats and mirror augmentation compose with relabelling;
//   - a training with relabelling resumes bit-identically, and tank starts keep their clearance.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"  // GCC 12 false positive in Eigen AVX-512

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "config/config.hpp"
#include "config/geometry.hpp"
#include "env/nav_env.hpp"
#include "experiment/eval/select.hpp"
#include "experiment/train/her.hpp"
#include "experiment/train/train.hpp"
#include "train_test_util.hpp"

namespace fs = std::filesystem;
using namespace huauv;

namespace {

ExperimentConfig config(const std::string& extra) {
  return parse_config("method: ddpg\nagent: {her: {strategy: future, k: 4}}\n" + extra, "her.yaml");
}

bool same_bits(const Observation& a, const Observation& b) { return std::memcmp(a.data(), b.data(), sizeof a) == 0; }

// A scripted flight: down to z = -0.8 under the surface, then back up, yawing; random forward speed.
Eigen::Vector3d action_at(bool& rising, double z, Rng& rng) {
  rising |= z < -0.8;
  return {rng.uniform(-1.0, 1.0), rising ? 0.9 : -0.9, rng.uniform(-0.5, 0.5)};
}
// A homing flight: turn towards the target, then fly at it (real arrivals, so several segments).
Eigen::Vector3d homing(const Observation& o) {
  const double heading = o[23], elevation = o[24];
  auto clamp = [](double x) { return std::max(-1.0, std::min(1.0, x)); };
  return {std::fabs(heading) < 0.4 ? 1.0 : -1.0, clamp(4.0 * std::sin(elevation)), clamp(heading / 0.25)};
}

struct Flight {
  HindsightRelabeller her;
  std::vector<Eigen::Vector3d> actions;
};

// One training episode (seed, index) flown by action_at and recorded as the trainer records it.
Flight fly(const ExperimentConfig& cfg, std::uint64_t seed, std::uint64_t index, bool home = false,
           int max_steps = 500) {
  NavEnv env(cfg);
  Flight f{HindsightRelabeller(cfg), {}};
  env.reset_training(seed, index);
  Rng rng(seed + 99);
  bool rising = false;
  for (int k = 0; k < max_steps; ++k) {
    const Eigen::Vector3d a = home ? homing(env.observation()) : action_at(rising, env.vehicle().position.z(), rng);
    const float af[3] = {static_cast<float>(a[0]), static_cast<float>(a[1]), static_cast<float>(a[2])};
    const Eigen::Vector3d ad(af[0], af[1], af[2]);
    f.actions.push_back(ad);
    f.her.record(env.observation(), af, env.vehicle().position, env.vehicle().yaw());
    const StepResult sr = env.step(ad);
    f.her.record_outcome(env.observation(), env.vehicle().position, env.vehicle().yaw(), sr.collision, sr.arrived);
    if (sr.done()) break;
  }
  return f;
}

// NavEnv at step t of the flight with its target replaced by `goal`, and its step from there.
struct Replay {
  Observation s, s2;
  StepResult sr;
};
Replay replay(const ExperimentConfig& cfg, const Flight& f, std::uint64_t seed, std::uint64_t index, int t,
              const Vector3& goal) {
  NavEnv env(cfg);
  env.reset_training(seed, index);
  for (int k = 0; k < t; ++k) env.step(f.actions[static_cast<std::size_t>(k)]);
  env.set_target(goal);
  Replay r;
  r.s = env.observation();
  r.sr = env.step(f.actions[static_cast<std::size_t>(t)]);
  if (!r.sr.arrived) env.set_target(goal);  // an arrival draws the next target: s2 is the flight's own
  r.s2 = env.observation();
  return r;
}

void check_against_navenv(const ExperimentConfig& cfg, std::uint64_t seed, std::uint64_t index, int* air, int* water,
                          int* arrivals) {
  const Flight f = fly(cfg, seed, index);
  const auto& steps = f.her.steps();
  ASSERT_GT(steps.size(), 20u);
  for (int t = 0; t < static_cast<int>(steps.size()); t += 7) {
    // A future achieved position, the step's own (an arrival), and a point of the other medium.
    const int later = std::min<int>(static_cast<int>(steps.size()) - 1, t + 13);
    const std::vector<Vector3> goals = {steps[static_cast<std::size_t>(later)].position_after,
                                        steps[static_cast<std::size_t>(t)].position_after,
                                        Vector3(-1.5, 0.7, steps[static_cast<std::size_t>(t)].position.z() > 0 ? -0.8 : 2.0)};
    for (const Vector3& g : goals) {
      const HerTransition h = f.her.relabel_step(t, g);
      const Replay r = replay(cfg, f, seed, index, t, g);
      EXPECT_TRUE(same_bits(h.s, r.s)) << "s, step " << t;
      EXPECT_EQ(h.r, static_cast<float>(r.sr.reward)) << "step " << t;
      EXPECT_EQ(h.arrived, r.sr.arrived) << "step " << t;
      EXPECT_EQ(h.terminal, r.sr.collision) << "step " << t;
      if (h.arrived) {  // s2 keeps the flight's own next target; NavEnv drew a new one
        EXPECT_TRUE(same_bits(h.s2, steps[static_cast<std::size_t>(t)].s2)) << "s2, step " << t;
        EXPECT_EQ(std::memcmp(h.s2.data(), r.s2.data(), 23 * sizeof(float)), 0) << "s2 scan, step " << t;
      } else {
        EXPECT_TRUE(same_bits(h.s2, r.s2)) << "s2, step " << t;
      }
      *arrivals += h.arrived;
    }
    (steps[static_cast<std::size_t>(t)].position.z() > 0 ? *air : *water) += 1;
  }
}

}  // namespace

TEST(Her, RelabelledTransitionEqualsNavEnvForThatTarget) {
  for (const std::string scenario : {"env1", "env2"})
    for (const std::string task : {"task: {progress_reward: 10.0, train_arrival_radius: 0.5}",
                                   "task: {start_sampling: tank}",
                                   // the vehicle's own state appended: relabelling leaves it as flown
                                   "task: {start_sampling: tank, observe_depth: true, observe_velocity: true}"}) {
      SCOPED_TRACE(scenario + " " + task);
      const ExperimentConfig cfg = config("scenario: " + scenario + "\n" + task + "\n");
      int air = 0, water = 0, arrivals = 0;
      // Episode 4 starts in air (tank: first target in water), 3 in water; both fly down, then up.
      for (std::uint64_t e : {3u, 4u}) check_against_navenv(cfg, 10 + e, e, &air, &water, &arrivals);
      EXPECT_GT(air, 3);    // states in both media
      EXPECT_GT(water, 3);
      EXPECT_GT(arrivals, 3);  // the step's own position is always an arrival, unless it collided
    }
}

TEST(Her, CollisionStaysTerminalWithItsReward) {
  // Straight down into the floor: the last step collides; relabelled for its own position (which
  // would otherwise be an arrival) it keeps reward_collide and stays terminal.
  const ExperimentConfig cfg = config("scenario: env1\n");
  NavEnv env(cfg);
  HindsightRelabeller her(cfg);
  env.reset_training(5, 0);
  StepResult sr;
  for (int k = 0; k < 500 && !sr.done(); ++k) {
    const float af[3] = {-1.0f, -1.0f, 0.0f};
    her.record(env.observation(), af, env.vehicle().position, env.vehicle().yaw());
    sr = env.step(Eigen::Vector3d(af[0], af[1], af[2]));
    her.record_outcome(env.observation(), env.vehicle().position, env.vehicle().yaw(), sr.collision, sr.arrived);
  }
  ASSERT_TRUE(sr.collision);
  const int last = static_cast<int>(her.steps().size()) - 1;
  const HerTransition h = her.relabel_step(last, her.steps().back().position_after);
  EXPECT_TRUE(h.terminal);
  EXPECT_FALSE(h.arrived);
  EXPECT_EQ(h.r, static_cast<float>(cfg.task.reward_collide));
  // A step before it, relabelled for its own position: an arrival at the training radius.
  const HerTransition a = her.relabel_step(last - 1, her.steps()[static_cast<std::size_t>(last - 1)].position_after);
  EXPECT_TRUE(a.arrived);
  EXPECT_FALSE(a.terminal);
  EXPECT_EQ(a.r, static_cast<float>(cfg.task.reward_arrive));
  // No relabelled transition of the episode takes the collision position as its goal, and the
  // colliding step, which has no goal after it, still gets k copies (goals from its segment), all
  // terminal with reward_collide: collisions keep their share of the buffer.
  Rng rng(1);
  const std::vector<HerTransition> out = her.relabel(rng);
  for (const HerTransition& t : out) EXPECT_NE(t.goal, her.steps().back().position_after);
  ASSERT_EQ(out.size(), her.steps().size() * static_cast<std::size_t>(cfg.agent.her.k));
  for (std::size_t n = out.size() - cfg.agent.her.k; n < out.size(); ++n) {
    EXPECT_TRUE(out[n].terminal);
    EXPECT_EQ(out[n].r, static_cast<float>(cfg.task.reward_collide));
  }
  int terminal = 0;
  for (const HerTransition& t : out) terminal += t.terminal;
  EXPECT_EQ(terminal, cfg.agent.her.k);
}

TEST(Her, StrategiesDrawFromTheirSegment) {
  // A large training radius makes real arrivals, and so several target segments, in one flight.
  for (const std::string strategy : {"future", "final", "episode"}) {
    SCOPED_TRACE(strategy);
    const ExperimentConfig cfg = parse_config(
        "scenario: env1\nmethod: ddpg\nagent: {her: {strategy: " + strategy + ", k: 3}}\n"
        "task: {start_sampling: tank}\n", "her.yaml");
    const Flight f = fly(cfg, 21, 0, true);
    const auto& steps = f.her.steps();
    std::vector<int> segment(steps.size());
    int seg = 0;
    for (std::size_t i = 0; i < steps.size(); ++i) {
      segment[i] = seg;
      seg += steps[i].arrived;
    }
    ASSERT_GE(seg, 2) << "the flight needs real arrivals";
    Rng rng(7);
    const std::vector<HerTransition> out = f.her.relabel(rng);
    const std::size_t per_step = strategy == "final" ? 1 : 3;
    // Every step has goals in its segment: per_step copies each, in step order.
    ASSERT_EQ(out.size(), steps.size() * per_step);
    for (std::size_t n = 0; n < out.size(); ++n) {
      const std::size_t t = n / per_step;
      EXPECT_TRUE(same_bits(out[n].s, f.her.relabel_step(static_cast<int>(t), out[n].goal).s));
      // The goal is the achieved position of a step j of t's segment: j >= t for future, its last
      // step for final.
      int j = -1;
      for (std::size_t i = 0; i < steps.size(); ++i)
        if (steps[i].position_after == out[n].goal) j = static_cast<int>(i);
      ASSERT_GE(j, 0);
      EXPECT_EQ(segment[static_cast<std::size_t>(j)], segment[t]);
      if (strategy == "future" && !steps[t].collision) EXPECT_GE(j, static_cast<int>(t));
      if (strategy == "final")
        EXPECT_TRUE(j + 1 == static_cast<int>(steps.size()) || steps[static_cast<std::size_t>(j)].arrived);
    }
  }
}

namespace {
// Records what the trainer pushes.
class RecordingAgent : public rl::Agent {
 public:
  struct Push {
    Observation s, s2;
    std::array<float, 3> a;
    float r;
    bool terminal;
  };
  std::vector<Push> pushes;
  void act(const float*, float* a, bool) override { a[0] = a[1] = a[2] = 0; }
  void store(const float* s, const float* a, float r, const float* s2, bool terminal) override {
    Push p{};
    // Every pointer stored here is an Observation's (a relabelled transition or its mirror image).
    std::copy_n(s, kMaxObsDim, p.s.begin());
    std::copy_n(s2, kMaxObsDim, p.s2.begin());
    std::copy_n(a, 3, p.a.begin());
    p.r = r;
    p.terminal = terminal;
    pushes.push_back(p);
  }
  std::size_t buffer_size() const override { return pushes.size(); }
  rl::UpdateStats update() override { return {}; }
  void end_episode() override {}
  void reset_exploration(std::uint64_t, double) override {}
  void save(ByteWriter&) const override {}
  void load(ByteReader&) override {}
  void load_networks_from(const Agent&) override {}
  Method method() const override { return Method::ddpg; }
  void set_threads(int) override {}
  void set_lr_scale(double) override {}
};
}  // namespace

TEST(Her, ComposesWithArrivalRepeatsAndMirror) {
  for (const std::string obs : {"", ", observe_depth: true, observe_velocity: true"}) {
    SCOPED_TRACE(obs);
    const ExperimentConfig cfg = config("scenario: env2\ntask: {start_sampling: tank" + obs + "}\n");
    const Flight f = fly(cfg, 4, 1);
    const YMirror mirror(cfg);
    for (int repeats : {1, 3})
      for (bool with_mirror : {false, true}) {
        SCOPED_TRACE(std::to_string(repeats) + (with_mirror ? " mirror" : ""));
        Rng rng(2);
        const std::vector<HerTransition> out = f.her.relabel(rng);
        RecordingAgent agent;
        std::size_t expected = 0;
        const std::optional<YMirror> m = with_mirror ? std::optional<YMirror>(cfg) : std::nullopt;
        for (const HerTransition& t : out) {
          const std::size_t before = agent.pushes.size();
          store_relabelled(agent, repeats, m, t);
          const std::size_t copies = t.arrived ? repeats : 1;
          expected += copies * (with_mirror ? 2 : 1);
          ASSERT_EQ(agent.pushes.size(), expected);
          for (std::size_t c = 0; c < copies; ++c) {
            EXPECT_TRUE(same_bits(agent.pushes[before + c].s, t.s));
            EXPECT_EQ(agent.pushes[before + c].r, t.r);
          }
          if (with_mirror) {  // the mirror image follows, as the trainer stores real transitions
            const auto& p = agent.pushes[before + copies];
            EXPECT_TRUE(same_bits(p.s, mirror.observation(t.s)));
            EXPECT_TRUE(same_bits(p.s2, mirror.observation(t.s2)));
            EXPECT_EQ(p.a[2], 0.0f - t.a[2]);
            EXPECT_EQ(p.terminal, t.terminal);
          }
        }
        int arrived = 0;
        for (const HerTransition& t : out) arrived += t.arrived;
        EXPECT_GT(arrived, 0);
      }
  }
}

TEST(Her, TrainingResumesBitIdentically) {
  // Relabelling, tank starts, mirror and arrival repeats together: N + resume + N == 2N.
  const ExperimentConfig c = parse_config(
      "scenario: env2\nmethod: sac\n"
      "agent: {actor_hidden: [16], critic_hidden: [16], batch_size: 16, buffer_size: 4000, warmup: 32,\n"
      "        mirror_augmentation: true, her: {strategy: future, k: 2}}\n"
      "task: {max_steps: 40, start_sampling: tank, train_arrival_radius: 1.0}\n"
      "train: {eval_every: 3, checkpoint_every: 1}\n", "her.yaml");
  const fs::path root = fs::temp_directory_path() / ("huauv_her_" + std::to_string(::getpid()));
  fs::remove_all(root);
  std::atomic<bool> no_stop{false};
  run_training(c, test::train_opts(c, root / "full", 6, false), no_stop);
  run_training(c, test::train_opts(c, root / "split", 3, false), no_stop);
  run_training(c, test::train_opts(c, root / "split", 6, true), no_stop);
  EXPECT_EQ(test::agent_bytes(c, root / "full"), test::agent_bytes(c, root / "split"));
  test::expect_same_episodes(root / "full", root / "split");
  // Relabelling did store: more than the real transitions (2 mirror images each, plus repeats).
  auto a = rl::make_agent(c.method, c.agent, kObsDim, kActDim, 0);
  load_agent_from_checkpoint(checkpoint_path((root / "full").string()), *a);
  io::H5Reader f((root / "full" / "train.h5").string());
  const auto env_steps = f.read_i64("/episodes/env_steps").back();
  EXPECT_GE(static_cast<std::int64_t>(a->buffer_size()), 2 * env_steps * (1 + 2));
  fs::remove_all(root);
}

TEST(TankStarts, KeepTheirClearanceInBothMedia) {
  const ExperimentConfig cfg = parse_config("scenario: env2\nmethod: ddpg\ntask: {start_sampling: tank}\n", "t.yaml");
  NavEnv env(cfg);
  const double clear = cfg.task.tank_clearance, half = cfg.scenario.tank_half_width;
  int air = 0, water = 0, negative_x = 0, yaw_pos = 0, yaw_neg = 0;
  for (std::uint64_t e = 0; e < 400; ++e) {
    env.reset_training(Rng::derive(9, e), e);
    const Vector3 p = env.episode().start, g = env.episode().target;
    for (const Vector3& q : {p, g}) {
      EXPECT_LE(std::fabs(q.x()), half - clear);
      EXPECT_LE(std::fabs(q.y()), half - clear);
      for (const Riser& r : cfg.scenario.risers) EXPECT_GE(std::hypot(q.x() - r.x, q.y() - r.y), r.radius + clear);
      // The pose check of config/geometry.hpp, whose riser rule the sampler shares, agrees.
      EXPECT_FALSE(check_pose(cfg.scenario, {q.x(), q.y(), q.z()}, clear)) << q.transpose();
    }
    // The first leg crosses the surface: even episodes start in air towards a water target.
    EXPECT_EQ(p.z() > 0, e % 2 == 0);
    EXPECT_EQ(g.z() < 0, e % 2 == 0);
    EXPECT_GE(std::hypot(g.x() - p.x(), g.y() - p.y()), cfg.task.goal_clear_previous);
    EXPECT_EQ(env.vehicle().position, p);
    EXPECT_GE(env.episode().scan.min(), cfg.task.collision_range);  // no collision at the first scan
    (p.z() > 0 ? air : water) += 1;
    negative_x += p.x() < 0;
    (env.vehicle().yaw() > 0 ? yaw_pos : yaw_neg) += 1;
  }
  EXPECT_EQ(air, 200);
  EXPECT_EQ(water, 200);
  EXPECT_GT(negative_x, 150);  // the whole tank, not x >= 0
  EXPECT_GT(yaw_pos, 150);
  EXPECT_GT(yaw_neg, 150);
}

// task.tank_edge_fraction: that fraction of the points is drawn in the band along the walls'
// clearance limit, the rest uniformly, so the share of points in the band is
// f + (1 - f) (1 - ((h - b) / h)^2) in a tank without risers (h: half width less the clearance).
TEST(TankStarts, EdgeFractionDrawsTheBandAtItsRate) {
  const ExperimentConfig cfg =
      parse_config("scenario: env1\nmethod: ddpg\ntask: {start_sampling: tank, tank_edge_fraction: 0.5}\n", "t.yaml");
  ASSERT_TRUE(cfg.scenario.risers.empty());
  const NavEnv env(cfg);
  const double h = cfg.scenario.tank_half_width - cfg.task.tank_clearance, b = cfg.task.tank_edge_band;
  const double expected = 0.5 + 0.5 * (1.0 - std::pow((h - b) / h, 2));
  Rng rng(5);
  const int n = 20000;
  int in_band = 0, walls[4] = {0, 0, 0, 0};
  for (int i = 0; i < n; ++i) {
    const Vector3 q = env.sample_tank_point(i % 2 == 0, {}, 0.0, rng);
    ASSERT_LE(std::max(std::fabs(q.x()), std::fabs(q.y())), h);
    in_band += std::max(std::fabs(q.x()), std::fabs(q.y())) >= h - b;
    walls[(std::fabs(q.x()) > std::fabs(q.y()) ? 0 : 2) + (std::fabs(q.x()) > std::fabs(q.y()) ? q.x() < 0 : q.y() < 0)]++;
  }
  const double sd = std::sqrt(expected * (1 - expected) / n);
  EXPECT_NEAR(static_cast<double>(in_band) / n, expected, 5 * sd);
  for (const int w : walls) EXPECT_NEAR(w, n / 4.0, 5 * std::sqrt(n * 0.25 * 0.75)) << "each wall a quarter";
}

// Edge draws keep the risers' clearance; the validation pairs of huauv select follow the select
// spec's edge fraction (default 0: uniform), whatever the run trained with.
TEST(TankStarts, EdgeDrawsKeepRiserClearanceAndLeaveValidationAlone) {
  const ExperimentConfig plain = parse_config("scenario: env2\nmethod: ddpg\ntask: {start_sampling: tank}\n", "t.yaml");
  const ExperimentConfig edge = parse_config(
      "scenario: env2\nmethod: ddpg\ntask: {start_sampling: tank, tank_edge_fraction: 1, tank_edge_band: 2.5}\n", "t.yaml");
  const NavEnv env(edge);
  const double clear = edge.task.tank_clearance;
  Rng rng(6);
  for (int i = 0; i < 4000; ++i) {
    const Vector3 q = env.sample_tank_point(i % 2 == 0, {}, 0.0, rng);
    EXPECT_FALSE(check_pose(edge.scenario, {q.x(), q.y(), q.z()}, clear)) << q.transpose();
  }
  const ValidationSpec spec;
  const auto a = validation_pairs(plain, spec), b = validation_pairs(edge, spec);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(a[i].start == b[i].start && a[i].target == b[i].target) << i;
  // select --edge-fraction 1: every end of every pair in the 1 m band, whatever the run's band.
  ValidationSpec along_walls;
  along_walls.edge_fraction = 1.0;
  const double h = edge.scenario.tank_half_width - clear;
  for (const ValidationPair& p : validation_pairs(edge, along_walls))
    for (const Vector3& q : {p.start, p.target}) EXPECT_GE(std::max(std::fabs(q.x()), std::fabs(q.y())), h - 1.0);
}

TEST(HerConfig, BadValuesNameTheKey) {
  auto message = [](const std::string& text) {
    try {
      parse_config(text, "bad.yaml");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message("method: sac\nagent: {her: {strategy: later}}\n").find("agent.her.strategy"), std::string::npos);
  EXPECT_NE(message("method: sac\nagent: {her: {k: 0}}\n").find("agent.her.k"), std::string::npos);
  EXPECT_NE(message("method: sac\nagent: {her: {strategy: future}}\ntask: {teleport_on_arrival: true}\n")
                .find("agent.her.strategy"), std::string::npos);
  EXPECT_NE(message("method: sac\ntask: {start_sampling: tank, tank_clearance: 0.3}\n").find("task.tank_clearance"),
            std::string::npos);
  EXPECT_NE(message("method: sac\ntask: {start_sampling: anywhere}\n").find("task.start_sampling"), std::string::npos);
}
