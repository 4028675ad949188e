// task.rng_streams (issue 31, section 4). With 1, a training episode's fixed-start goal sampler
// drew from the wind's stream (both derive(episode seed, 101)), so the first target and the
// initial wind were made of the same uniforms; with 2, the default, the sampler has a stream of
// its own and nothing else moves.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "common/rng_streams.hpp"
#include "config/config.hpp"
#include "env/nav_env.hpp"

using namespace huauv;
namespace rs = huauv::rng_stream;

namespace {
ExperimentConfig cfg(int streams, const std::string& task = "") {
  return parse_config("scenario: env1\nmethod: ddpg\ntask: {rng_streams: " + std::to_string(streams) + task + "}\n",
                      "t.yaml");
}
Vector3 start_of(const ExperimentConfig& c) { return {c.scenario.start[0], c.scenario.start[1], c.scenario.start[2]}; }
}  // namespace

TEST(RngStreams, NewConfigsUseVersionTwo) {
  EXPECT_EQ(parse_config("scenario: env1\nmethod: ddpg\n", "t.yaml").task.rng_streams, 2);
  ExperimentConfig bad = cfg(2);
  bad.task.rng_streams = 3;  // past the parser (a program building its config): refused, not guessed
  EXPECT_THROW(NavEnv{bad}, std::invalid_argument);
}

TEST(RngStreams, VersionOneFirstTargetIsTheWindsNumbersVersionTwoIsNot) {
  const ExperimentConfig c1 = cfg(1), c2 = cfg(2);
  NavEnv v1(c1), v2(c2);
  const TaskParams& t = c1.task;
  const WindParams& w = c1.wind;
  ASSERT_TRUE(w.enabled);
  const double phi = 1.0 - w.theta * w.period;
  const double wind_std0 = w.sigma / std::sqrt(1.0 - phi * phi);  // the OU's stationary spread
  int first_draw_kept = 0;
  for (int e = 0; e < 40; ++e) {
    const std::uint64_t seed = Rng::derive(17, rs::episode(e));
    v1.reset_training(seed, e);
    v2.reset_training(seed, e);
    const bool water = e % 2 == 0;
    Rng wind_stream(Rng::derive(seed, rs::kWind)), goal_stream(Rng::derive(seed, rs::kGoals));
    const Vector3 from_wind = v1.sample_goal(water, start_of(c1), wind_stream);
    const Vector3 from_goals = v1.sample_goal(water, start_of(c1), goal_stream);
    EXPECT_EQ(v1.episode().target, from_wind) << "episode " << e;
    EXPECT_EQ(v2.episode().target, from_goals) << "episode " << e;
    EXPECT_NE(v2.episode().target, from_wind) << "episode " << e;
    // Only the goal stream moved: the start and the wind are the same in both.
    EXPECT_EQ(v1.vehicle().position, v2.vehicle().position);
    EXPECT_EQ(v1.vehicle().wind, v2.vehicle().wind);

    // The coupling itself: when the sampler keeps its first draw, the target's x and y are the
    // uniforms u1, u2 whose Box-Muller normal is the initial wind's x (version 1 only).
    Rng r(Rng::derive(seed, rs::kWind));
    const double u1 = r.uniform(), u2 = r.uniform();
    if (from_wind.x() != t.goal_x[0] + (t.goal_x[1] - t.goal_x[0]) * u1) continue;  // first draw rejected
    ++first_draw_kept;
    EXPECT_EQ(from_wind.y(), t.goal_y[0] + (t.goal_y[1] - t.goal_y[0]) * u2);
    const double wind_x = w.mu + wind_std0 * std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
    EXPECT_DOUBLE_EQ(v1.vehicle().wind.x(), wind_x) << "episode " << e;
    // Version 2's first draw is other uniforms.
    Rng g(Rng::derive(seed, rs::kGoals));
    EXPECT_NE(g.uniform(), u1);
  }
  EXPECT_GE(first_draw_kept, 10);  // most first draws pass the rejection rules
}

TEST(RngStreams, TankSamplingHasItsOwnStreamInBothVersions) {
  NavEnv v1(cfg(1, ", start_sampling: tank")), v2(cfg(2, ", start_sampling: tank"));
  for (int e = 0; e < 10; ++e) {
    const std::uint64_t seed = Rng::derive(5, rs::episode(e));
    v1.reset_training(seed, e);
    v2.reset_training(seed, e);
    EXPECT_EQ(v1.episode().start, v2.episode().start);
    EXPECT_EQ(v1.episode().target, v2.episode().target);
  }
}
