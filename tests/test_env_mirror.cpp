// YMirror, the reflection y -> -y of observations and actions (agent.mirror_augmentation): the
// reflected transition of a flight is the transition of the mirrored flight, and a world that
// is not symmetric in y is refused.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <string>

#include "config/config.hpp"
#include "env/nav_env.hpp"

using namespace huauv;

namespace {
ExperimentConfig cfg_env(int env, const std::string& extra = "") {
  return parse_config(std::string(env == 1 ? "scenario: env1\n" : "scenario: env2\n") + "method: lee\n" + extra, "t.yaml");
}
// The vehicle without its two chiral terms (RotorS's spin-less rolling moment and the
// off-diagonal added mass), as in NavEnv.MirrorImageFlightIsMirroredExceptTheChiralTerms.
const char* kSymmetricVehicle =
    "wind: {enabled: false}\n"
    "vehicle: {rolling_moment_coefficient: 0.0}\n"
    "medium: {added_mass_rotational: [0.0156, 0, 0, 0, 0.03, 0, 0, 0, 0.0166]}\n";

struct Transition {
  Observation s{}, s2{};
  std::array<float, kActDim> a{};
  float r = 0;
  bool arrived = false, collision = false;
};
}  // namespace

// The reflection of a state is an involution that reverses the beams and flips the two
// chiral entries only.
TEST(YMirror, ReversesTheFanAndFlipsTheYawTerms) {
  const YMirror m(cfg_env(2));
  Observation o;
  for (int i = 0; i < kObsDim; ++i) o[i] = 0.25f * static_cast<float>(i) - 3.0f;
  const Observation r = m.observation(o);
  for (int i = 0; i < 20; ++i) EXPECT_EQ(r[i], o[19 - i]) << "beam " << i;
  for (int i : {20, 21, 24, 25}) EXPECT_EQ(r[i], o[i]) << i;
  for (int i : {22, 23}) EXPECT_EQ(r[i], -o[i]) << i;
  EXPECT_EQ(m.observation(r), o);
  const float a[kActDim] = {0.5f, -0.25f, 0.75f};
  EXPECT_EQ(m.action(a), (std::array<float, kActDim>{0.5f, -0.25f, -0.75f}));
  // Fewer beams than the 20 slots: the fan is reversed within its own beams.
  const YMirror m7(cfg_env(1, "sensor: {beams: 7}\n"));
  const Observation r7 = m7.observation(o);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(r7[i], o[6 - i]) << "beam " << i;
  for (int i = 7; i < 20; ++i) EXPECT_EQ(r7[i], o[i]) << "slot " << i;
  // The vehicle's own state (task.observe_depth, observe_velocity): z, forward and up speed
  // kept, the left speed flipped.
  const YMirror mx(cfg_env(2, "task: {observe_depth: true, observe_velocity: true}\n"));
  Observation ox;
  for (int i = 0; i < kMaxObsDim; ++i) ox[i] = 0.25f * static_cast<float>(i) - 3.0f;
  const Observation rx = mx.observation(ox);
  for (int i : {26, 27, 29}) EXPECT_EQ(rx[i], ox[i]) << i;
  EXPECT_EQ(rx[28], -ox[28]);
  EXPECT_EQ(mx.observation(rx), ox);
  const YMirror mv(cfg_env(2, "task: {observe_velocity: true}\n"));
  const Observation rv = mv.observation(ox);
  for (int i : {26, 28}) EXPECT_EQ(rv[i], ox[i]) << i;
  EXPECT_EQ(rv[27], -ox[27]);
}

// Every env-step transition (s, a, r, s', arrived, collision) of a flight, reflected, is the
// transition of the flight from the mirrored start to the mirrored target under the mirrored
// actions, in env 2 (risers) through the surface and into a collision. The symmetric vehicle
// mirrors its flight to rounding (under 1e-9 m in double), far below the float resolution of
// the observation: every entry agrees bit for bit (measured over this 87-step flight), and so
// do the reward and the flags.
TEST(YMirror, ReflectedTransitionIsTheTransitionOfTheMirroredFlight) {
  for (const std::string obs : {"", "task: {observe_depth: true, observe_velocity: true}\n"}) {
    SCOPED_TRACE(obs.empty() ? "the paper's observation" : obs);
    const ExperimentConfig cfg = cfg_env(2, kSymmetricVehicle + obs);
    const YMirror m(cfg);
    NavEnv a(cfg), b(cfg);
    a.reset({3.6, -2.4, -1.0}, 0.0, {-1.0, 1.5, 2.5}, 7);
    b.reset({3.6, 2.4, -1.0}, 0.0, {-1.0, -1.5, 2.5}, 7);
    int steps = 0, entries = 0, bit_equal = 0;
    double worst = 0;
    bool collided = false, crossed = false;
    for (int k = 0; k < 200; ++k) {
      const float u[kActDim] = {static_cast<float>(std::sin(0.31 * k)), static_cast<float>(0.8 * std::cos(0.17 * k) + 0.3),
                                static_cast<float>(0.9 * std::sin(0.05 * k + 1.0))};
      const std::array<float, kActDim> mu = m.action(u);
      Transition ta, tb;
      ta.s = a.observation();
      tb.s = b.observation();
      ta.a = {u[0], u[1], u[2]};
      tb.a = mu;
      const StepResult ra = a.step(Eigen::Vector3d(u[0], u[1], u[2]));
      const StepResult rb = b.step(Eigen::Vector3d(mu[0], mu[1], mu[2]));
      ta.s2 = a.observation();
      tb.s2 = b.observation();
      ta.r = static_cast<float>(ra.reward);
      tb.r = static_cast<float>(rb.reward);
      ta.arrived = ra.arrived, tb.arrived = rb.arrived;
      ta.collision = ra.collision, tb.collision = rb.collision;

      // m(transition of a) against the transition of b.
      const Observation ms = m.observation(ta.s), ms2 = m.observation(ta.s2);
      for (int i = 0; i < a.obs_dim(); ++i)
        for (const auto& [x, y] : {std::pair{ms[i], tb.s[i]}, std::pair{ms2[i], tb.s2[i]}}) {
          ++entries;
          bit_equal += std::bit_cast<std::uint32_t>(x) == std::bit_cast<std::uint32_t>(y);
          worst = std::max(worst, double(std::fabs(x - y)));
        }
      EXPECT_EQ(m.action(ta.a.data()), tb.a) << "step " << k;
      EXPECT_EQ(std::bit_cast<std::uint32_t>(ta.r), std::bit_cast<std::uint32_t>(tb.r)) << "step " << k;
      EXPECT_EQ(ta.arrived, tb.arrived) << "step " << k;
      ASSERT_EQ(ta.collision, tb.collision) << "step " << k;
      ASSERT_EQ(ra.done(), rb.done()) << "step " << k;
      crossed |= a.vehicle().position.z() > 0.0;
      ++steps;
      if (ra.done()) {
        collided = ra.collision;
        break;
      }
    }
    EXPECT_GT(steps, 50);
    EXPECT_TRUE(crossed) << "the flight should leave the water";
    EXPECT_TRUE(collided) << "the flight should end in a collision (reward_collide)";
    EXPECT_EQ(bit_equal, entries) << "worst difference " << worst;
  }
}

// Worlds that are not symmetric in y are refused with the key named.
TEST(YMirror, RefusesAnAsymmetricWorld) {
  for (const char* extra : {"sensor: {fov_min_deg: -120.0}\n", "sensor: {beams: 24}\n",
                            "wind: {mu: 0.1}\n"}) {
    try {
      YMirror m(cfg_env(1, extra));
      ADD_FAILURE() << "accepted " << extra;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("agent.mirror_augmentation"), std::string::npos) << e.what();
    }
  }
  ExperimentConfig c = cfg_env(2);
  c.scenario.risers[0].y += 0.1;
  EXPECT_THROW(YMirror{c}, ConfigError);
  c = cfg_env(1);
  c.scenario.start = {0.0, 0.5, 2.5};
  EXPECT_THROW(YMirror{c}, ConfigError);
  EXPECT_NO_THROW(YMirror{cfg_env(1)});
  EXPECT_NO_THROW(YMirror{cfg_env(2)});
}
