#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "config/config.hpp"
#include "env/nav_env.hpp"

using namespace huauv;

namespace {
ExperimentConfig cfg_env(int env, const std::string& extra = "") {
  return parse_config(std::string(env == 1 ? "scenario: env1\n" : "scenario: env2\n") + "method: lee\n" + extra, "t.yaml");
}
// Distance from (0,0) to the square wall |x|,|y| = 4.9 along a horizontal beam at angle a.
double wall_distance(double a) {
  const double c = std::fabs(std::cos(a)), s = std::fabs(std::sin(a));
  return std::min(c > 1e-12 ? 4.9 / c : 1e9, s > 1e-12 ? 4.9 / s : 1e9);
}
}  // namespace

TEST(NavEnv, ObservationLayoutAtReset) {
  NavEnv env(cfg_env(1));
  env.reset({0, 0, 2.5}, 0.0, {2, 3, -1}, 1);
  const Observation& o = env.observation();
  for (int i = 0; i < 20; ++i) {
    const double a = (-135.0 + i * 270.0 / 19.0) * M_PI / 180.0;
    const double d = wall_distance(a);
    EXPECT_NEAR(o[i], d > 10.0 ? 20.0 : d, 1e-4) << "beam " << i;
  }
  for (int i = 20; i < 23; ++i) EXPECT_EQ(o[i], 0.0f);
  EXPECT_NEAR(o[23], std::atan2(3.0, 2.0), 1e-6);                  // heading error, yaw 0
  EXPECT_NEAR(o[24], std::atan2(-3.5, std::sqrt(13.0)), 1e-6);     // elevation
  EXPECT_NEAR(o[25], std::sqrt(4.0 + 9.0 + 12.25), 1e-5);          // 3-D distance
}

TEST(NavEnv, HeadingErrorIsWrappedToPi) {
  NavEnv env(cfg_env(1));
  // Target behind-left of a vehicle yawed +170 deg: raw difference 135 - 170 ... wraps within [-pi, pi].
  env.reset({0, 0, 2.5}, 170.0 * M_PI / 180.0, {-1, -1, 2.5}, 1);
  const double expect = std::remainder(std::atan2(-1.0, -1.0) - 170.0 * M_PI / 180.0, 2 * M_PI);
  EXPECT_NEAR(env.observation()[23], expect, 1e-5);
  EXPECT_LE(std::fabs(env.observation()[23]), M_PI);
}

TEST(NavEnv, GoalSamplerHonoursEveryRejectionRule) {
  for (int e : {1, 2}) {
    NavEnv env(cfg_env(e));
    const TaskParams& t = env.config().task;
    Rng rng(42);
    Vector3 prev(0, 0, 2.5);
    for (int i = 0; i < 5000; ++i) {
      const bool water = i % 2 == 0;
      const Vector3 g = env.sample_goal(water, prev, rng);
      ASSERT_GE(g.x(), 0.0);
      ASSERT_LE(g.x(), 3.9);
      ASSERT_GE(g.y(), -4.0);
      ASSERT_LE(g.y(), 3.9);
      if (water) {
        ASSERT_GE(g.z(), -1.2);
        ASSERT_LE(g.z(), -0.2);
      } else {
        ASSERT_GE(g.z(), 0.5);
        ASSERT_LE(g.z(), 3.9);
      }
      ASSERT_FALSE(std::fabs(g.x()) < 0.6 && std::fabs(g.y()) < 0.6);
      ASSERT_FALSE(std::fabs(g.x() - prev.x()) < 1.0 && std::fabs(g.y() - prev.y()) < 1.0);
      for (const Riser& r : env.config().scenario.risers)
        ASSERT_FALSE(std::fabs(g.x() - r.x) < t.goal_clear_riser && std::fabs(g.y() - r.y) < t.goal_clear_riser);
      prev = g;
    }
  }
}

TEST(NavEnv, TrainingTargetsAlternateMedium) {
  NavEnv env(cfg_env(1));
  env.reset_training(3, 0);
  EXPECT_LT(env.episode().target.z(), 0.0);  // even episode: first target under water
  env.reset_training(3, 1);
  EXPECT_GT(env.episode().target.z(), 0.0);  // odd episode: first target in air
  // Same seed and episode -> same target.
  env.reset_training(9, 4);
  const Vector3 a = env.episode().target;
  env.reset_training(9, 4);
  EXPECT_EQ(a, env.episode().target);
}

TEST(NavEnv, TimeInAirPlusUnderIsElapsedTime) {
  NavEnv env(cfg_env(1));
  env.reset({0, 0, 0.4}, 0.0, {3, 3, -1}, 5);
  for (int k = 0; k < 30; ++k) {
    const StepResult r = env.step(Eigen::Vector3d(-1, -1, 0));  // descend at 0.25 m/s through the surface
    ASSERT_FALSE(r.done());
  }
  const auto& ep = env.episode();
  EXPECT_NEAR(ep.t_air + ep.t_under, 30 * 0.2, 1e-9);
  EXPECT_GT(ep.t_air, 1.0);
  EXPECT_GT(ep.t_under, 1.0);
  EXPECT_NEAR(env.vehicle().time, 6.0, 1e-9);
}

TEST(NavEnv, CeilingEndsTheEpisodeWithCollisionReward) {
  NavEnv env(cfg_env(1));
  env.reset({0, 0, 4.6}, 0.0, {3, 3, -1}, 1);
  StepResult r;
  int steps = 0;
  while (!(r = env.step(Eigen::Vector3d(-1, 1, 0))).done() && steps < 50) ++steps;
  EXPECT_TRUE(r.collision);
  EXPECT_EQ(r.cause, CollisionCause::ceiling);
  EXPECT_EQ(r.reward, -10.0);
  EXPECT_GT(env.vehicle().position.z(), 4.8);
  // Rising 0.2 m at 0.25 m/s takes about 0.8 s plus the velocity-loop lag: 4 .. 10 env steps.
  EXPECT_GE(steps, 3);
  EXPECT_LE(steps, 10);
}

TEST(NavEnv, ApproachingAWallIsARangeCollisionBeforeContact) {
  NavEnv env(cfg_env(1));
  env.reset({3.8, 0, 2.5}, 0.0, {-3, 0, 2.5}, 1);
  StepResult r;
  int steps = 0;
  while (!(r = env.step(Eigen::Vector3d(1, 0, 0))).done() && steps < 100) ++steps;
  EXPECT_EQ(r.cause, CollisionCause::range);
  // The beams nearest +x (+-7.1 deg) read 0.6 when the body is about 4.9 - 0.6 cos(7.1 deg) from the wall.
  EXPECT_GT(env.vehicle().position.x(), 4.9 - 0.6 - 0.06);
  EXPECT_LT(env.vehicle().position.x(), 4.9 - 0.235);  // box half-width: no contact yet
}

TEST(NavEnv, LeeBaselineArrivesAndFloorIsACollision) {
  NavEnv env(cfg_env(1));
  env.reset({0, 0, 2.5}, 0.0, {1.0, 0.0, 2.5}, 1);
  StepResult r;
  int steps = 0;
  while (!(r = env.step_lee_baseline()).arrived && !r.done()) ++steps;
  EXPECT_TRUE(r.arrived);
  EXPECT_EQ(r.reward, 100.0);
  EXPECT_LT(env.distance_to_target(), 0.25);
  // A target below the floor (the env accepts any target; configs reject it): the floor margin
  // (floor top + 0.1 = -1.3) ends the episode first.
  env.reset({1, 1, -0.8}, 0.0, {1, 1, -1.6}, 1);
  while (!(r = env.step_lee_baseline()).done() && !r.arrived) {}
  EXPECT_TRUE(r.collision);
  EXPECT_EQ(r.cause, CollisionCause::floor);
  EXPECT_LT(env.vehicle().position.z(), -1.3);
  EXPECT_GT(env.vehicle().position.z(), -1.4 + 0.045);  // box half-height: margin hit before contact
}

// Table II env 1 air -> water for the Lee baseline. The docs/model.md §4 step reference asks for a 3.5 m
// descent at once: thrust saturates at zero and the z loop (k_p 6, k_v 4.7, with the in-air added
// mass) overshoots the target at z = -1.0 past the floor bound -1.3. A 0.25 m/s trajectory
// reference tracks the segment and arrives; the vehicle lags the reference, so it arrives after
// the reference is within the arrival radius, (L - 0.25) / v, and not long after it stops, L / v.
TEST(NavEnv, LeeStepReferenceOvershootsTheFloorTrajectoryReferenceArrives) {
  ExperimentConfig cfg = cfg_env(1);
  cfg.wind.enabled = false;
  const Vector3 start(0, 0, 2.5), target(2, 3, -1);
  const double length = (target - start).norm();
  for (const double speed : {0.0, 0.25}) {
    cfg.lee.reference_speed = speed;
    NavEnv env(cfg);
    env.reset(start, 0.0, target, 1);
    StepResult r;
    double min_z = start.z();
    while (!(r = env.step_lee_baseline()).arrived && !r.done()) min_z = std::min(min_z, env.vehicle().position.z());
    if (speed == 0.0) {
      EXPECT_TRUE(r.collision);
      EXPECT_LT(env.vehicle().position.z(), -1.0 - 0.25);  // past the arrival sphere, below the target
      EXPECT_TRUE(r.cause == CollisionCause::floor || r.cause == CollisionCause::contact);
    } else {
      EXPECT_TRUE(r.arrived);
      EXPECT_GT(min_z, -1.3);
      const double t = env.episode().t_air + env.episode().t_under;
      EXPECT_GT(t, (length - 0.25) / speed);
      EXPECT_LT(t, length / speed + 2.0);
    }
  }
}

TEST(NavEnv, TimeoutAfterMaxSteps) {
  auto cfg = parse_config("scenario: env1\nmethod: lee\ntask: {max_steps: 7}\n", "t.yaml");
  NavEnv env(cfg);
  env.reset({0, 0, 2.5}, 0.0, {3, 3, 2.5}, 1);
  StepResult r;
  int steps = 0;
  do {
    r = env.step(Eigen::Vector3d(-1, 0, 0));  // hover in place
    ++steps;
  } while (!r.done());
  EXPECT_TRUE(r.timeout);
  EXPECT_FALSE(r.collision);
  EXPECT_EQ(steps, 7);
  EXPECT_EQ(r.reward, 0.0);
}

TEST(NavEnv, PreviousActionIsObserved) {
  NavEnv env(cfg_env(1));
  env.reset({0, 0, 2.5}, 0.0, {3, 3, 2.5}, 1);
  env.step(Eigen::Vector3d(0.5, -0.25, 2.0));  // clamped to 1
  EXPECT_FLOAT_EQ(env.observation()[20], 0.5f);
  EXPECT_FLOAT_EQ(env.observation()[21], -0.25f);
  EXPECT_FLOAT_EQ(env.observation()[22], 1.0f);
}

// task.observe_depth and observe_velocity append z and the velocity in the yaw frame
// (docs/navigator.md), and change nothing else: the first 26 floats, the rewards and the
// flight are bit for bit those of the paper's observation, and the floats past it stay 0.
TEST(NavEnv, ObservedStateIsAppendedAndChangesNothingElse) {
  const std::string both = "task: {observe_depth: true, observe_velocity: true}\n";
  EXPECT_EQ(NavEnv(cfg_env(2)).obs_dim(), 26);
  EXPECT_EQ(NavEnv(cfg_env(2, "task: {observe_depth: true}\n")).obs_dim(), 27);
  EXPECT_EQ(NavEnv(cfg_env(2, "task: {observe_velocity: true}\n")).obs_dim(), 29);
  NavEnv paper(cfg_env(2)), ext(cfg_env(2, both)), vel(cfg_env(2, "task: {observe_velocity: true}\n"));
  for (NavEnv* e : {&paper, &ext, &vel}) e->reset({3.6, -2.4, -1.0}, 0.7, {-1.0, 1.5, 2.5}, 7);
  bool air = false, water = false;
  for (int k = 0; k < 120; ++k) {
    const Observation &o = paper.observation(), &x = ext.observation(), &v = vel.observation();
    ASSERT_EQ(std::memcmp(o.data(), x.data(), kObsDim * sizeof(float)), 0) << "step " << k;
    for (int i = kObsDim; i < kMaxObsDim; ++i) ASSERT_EQ(o[i], 0.0f) << i;
    const VehicleState& st = ext.vehicle();
    EXPECT_EQ(x[26], static_cast<float>(st.position.z())) << "step " << k;
    // The world velocity turned by -yaw about z (Eigen's rotation, not the env's formula).
    const Vector3 yaw_frame = Eigen::AngleAxisd(-st.yaw(), Vector3::UnitZ()) * st.linear_velocity;
    for (int j = 0; j < 3; ++j) {
      EXPECT_NEAR(x[27 + j], yaw_frame[j], 1e-6 + 1e-6 * std::fabs(yaw_frame[j])) << "step " << k << " axis " << j;
      EXPECT_EQ(v[26 + j], x[27 + j]) << "step " << k;  // without depth the velocity starts at 26
    }
    (st.position.z() > 0 ? air : water) = true;
    const Eigen::Vector3d a(std::sin(0.31 * k), 0.8 * std::cos(0.17 * k) + 0.3, 0.9 * std::sin(0.05 * k + 1.0));
    const StepResult rp = paper.step(a), rx = ext.step(a);
    vel.step(a);
    ASSERT_EQ(rp.reward, rx.reward) << "step " << k;
    ASSERT_EQ(rp.done(), rx.done()) << "step " << k;
    ASSERT_EQ(paper.vehicle().position, ext.vehicle().position) << "step " << k;
    if (rp.done()) break;
  }
  EXPECT_TRUE(air);
  EXPECT_TRUE(water);
}

// The velocity is the vehicle's own, in its yaw frame: at rest it is 0; flying at full forward
// speed, with no vertical speed or yaw change, it is the displacement over a step (finite
// difference, in the yaw frame) to the step's small change of speed, and it points forward
// whatever the yaw.
TEST(NavEnv, ObservedVelocityIsTheFlightsInTheYawFrame) {
  for (double yaw : {0.0, 2.2, -1.3}) {
    SCOPED_TRACE("yaw " + std::to_string(yaw));
    NavEnv env(cfg_env(1, "wind: {enabled: false}\ntask: {observe_velocity: true}\n"));
    env.reset({0, 0, 2.5}, yaw, {3, 3, 2.5}, 1);
    for (int j = 26; j < 29; ++j) EXPECT_EQ(env.observation()[j], 0.0f);
    for (int k = 0; k < 40; ++k) env.step(Eigen::Vector3d(1.0, 0.0, 0.0));  // 8 s: near steady
    const Vector3 p0 = env.vehicle().position;
    const Observation o0 = env.observation();
    env.step(Eigen::Vector3d(1.0, 0.0, 0.0));
    const Observation& o1 = env.observation();
    const double dt = env.config().task.step_duration;
    const Vector3 fd = Eigen::AngleAxisd(-env.vehicle().yaw(), Vector3::UnitZ()) * (env.vehicle().position - p0) / dt;
    for (int j = 0; j < 3; ++j) {
      const double mid = 0.5 * (o0[26 + j] + o1[26 + j]), change = std::fabs(o1[26 + j] - o0[26 + j]);
      EXPECT_NEAR(mid, fd[j], 1e-3 + change) << "axis " << j;
    }
    const double v_max = env.config().task.v_max;
    EXPECT_GT(o1[26], 0.8 * v_max);  // forward, near the commanded speed
    EXPECT_NEAR(o1[27], 0.0, 0.02 * v_max);
    EXPECT_NEAR(o1[28], 0.0, 0.02 * v_max);
  }
}

TEST(NavEnv, SameSeedSameTrajectoryBitForBit) {
  NavEnv a(cfg_env(2)), b(cfg_env(2));
  a.reset({0, 0, 2.5}, 0.0, {3.6, -2.4, -1.0}, 11);
  b.reset({0, 0, 2.5}, 0.0, {3.6, -2.4, -1.0}, 11);
  for (int k = 0; k < 40; ++k) {
    const Eigen::Vector3d act(std::sin(k * 0.3), std::cos(k * 0.2), 0.3);
    a.step(act);
    b.step(act);
  }
  EXPECT_EQ(a.vehicle().position, b.vehicle().position);
  EXPECT_EQ(a.vehicle().orientation.coeffs(), b.vehicle().orientation.coeffs());
  EXPECT_EQ(a.observation(), b.observation());
}

TEST(NavEnv, ResetLeavesNoStateFromThePreviousEpisode) {
  // A reused env must behave exactly like a fresh one (training reuses one env per run and a
  // resumed run starts with a fresh one).
  NavEnv used(cfg_env(2)), fresh(cfg_env(2));
  used.reset_training(5, 0);
  for (int k = 0; k < 60; ++k) used.step(Eigen::Vector3d(std::sin(k * 0.7), std::cos(k * 0.3), 0.5));
  used.reset_training(6, 1);
  fresh.reset_training(6, 1);
  for (int k = 0; k < 60; ++k) {
    const Eigen::Vector3d act(std::cos(k * 0.2), std::sin(k * 0.5), -0.3);
    const StepResult a = used.step(act), b = fresh.step(act);
    ASSERT_EQ(a.reward, b.reward) << k;
    ASSERT_EQ(used.observation(), fresh.observation()) << k;
  }
  EXPECT_EQ(used.vehicle().position, fresh.vehicle().position);
  EXPECT_EQ(used.vehicle().rotor_speed, fresh.vehicle().rotor_speed);
}

// task.action_latency is a pure time shift of the command sequence: with two control steps per
// env step and a latency of one, env step i drives [a_{i-1}, a_i], which must give, bit for
// bit, the motion of an env with one control step per env step fed [a_0, a_1, a_1, a_2, ...].
TEST(NavEnv, ActionLatencyShiftsTheCommandSequence) {
  ExperimentConfig delayed = parse_config(
      "scenario: env1\nmethod: lee\ntask: {step_duration: 0.02, action_latency: 0.01}\n", "t.yaml");
  ExperimentConfig plain = parse_config("scenario: env1\nmethod: lee\ntask: {step_duration: 0.01}\n", "t.yaml");
  NavEnv a(delayed), b(plain);
  a.reset({0, 0, 2.5}, 0.0, {3, 3, 2.5}, 7);
  b.reset({0, 0, 2.5}, 0.0, {3, 3, 2.5}, 7);
  Eigen::Vector3d previous = Eigen::Vector3d::Zero();  // the observed previous action after reset
  for (int i = 1; i <= 40; ++i) {
    const Eigen::Vector3d act(std::sin(i * 0.4), std::cos(i * 0.3), 0.8 * std::sin(i * 0.7));
    ASSERT_FALSE(a.step(act).collision) << i;
    b.step(previous);
    b.step(act);
    previous = act;
  }
  EXPECT_EQ(a.vehicle().position, b.vehicle().position);
  EXPECT_EQ(a.vehicle().orientation.coeffs(), b.vehicle().orientation.coeffs());
  EXPECT_EQ(a.vehicle().linear_velocity, b.vehicle().linear_velocity);
  // And the latency matters: without it the same actions end elsewhere.
  ExperimentConfig no_delay = delayed;
  no_delay.task.action_latency = 0.0;
  NavEnv c(no_delay);
  c.reset({0, 0, 2.5}, 0.0, {3, 3, 2.5}, 7);
  for (int i = 1; i <= 40; ++i) c.step(Eigen::Vector3d(std::sin(i * 0.4), std::cos(i * 0.3), 0.8 * std::sin(i * 0.7)));
  EXPECT_GT((c.vehicle().position - a.vehicle().position).norm(), 1e-4);
}

TEST(NavEnv, ActionLatencyMustBeWholeControlStepsBelowTheStep) {
  for (const char* bad : {"task: {action_latency: 0.015}\n", "task: {action_latency: 0.2}\n", "task: {action_latency: -0.01}\n"}) {
    try {
      parse_config(std::string("scenario: env1\nmethod: lee\n") + bad, "lat.yaml");
      ADD_FAILURE() << "accepted " << bad;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("lat.yaml:3:"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("action_latency"), std::string::npos) << e.what();
    }
  }
}

namespace {
// Flies the env-2 water -> air test start and its mirror image (y -> -y) with mirrored actions
// (delta yaw negated) and returns the largest mirror error of position (m), yaw and observation.
struct MirrorError {
  double position = 0.0, yaw = 0.0, observation = 0.0;
  int steps = 0;
  bool ended_together = true;
};
MirrorError fly_mirrored(const std::string& extra) {
  const ExperimentConfig cfg = cfg_env(2, "wind: {enabled: false}\n" + extra);
  NavEnv a(cfg), b(cfg);
  a.reset({3.6, -2.4, -1.0}, 0.0, {0, 0, 2.5}, 7);
  b.reset({3.6, 2.4, -1.0}, 0.0, {0, 0, 2.5}, 7);
  MirrorError e;
  for (int k = 0; k < 150; ++k) {
    const Eigen::Vector3d u(std::sin(0.31 * k), 0.8 * std::cos(0.17 * k) + 0.3, 0.9 * std::sin(0.05 * k + 1.0));
    const StepResult ra = a.step(u), rb = b.step(Eigen::Vector3d(u.x(), u.y(), -u.z()));
    const Vector3& pa = a.vehicle().position;
    const Vector3& pb = b.vehicle().position;
    e.position = std::max(e.position, (pa - Vector3(pb.x(), -pb.y(), pb.z())).norm());
    e.yaw = std::max(e.yaw, std::fabs(a.vehicle().yaw() + b.vehicle().yaw()));
    const Observation& oa = a.observation();
    const Observation& ob = b.observation();
    for (int i = 0; i < 20; ++i) e.observation = std::max(e.observation, double(std::fabs(oa[i] - ob[19 - i])));
    // Previous action (delta yaw negated), heading error negated; elevation and distance equal.
    for (int i : {20, 21, 24, 25}) e.observation = std::max(e.observation, double(std::fabs(oa[i] - ob[i])));
    for (int i : {22, 23}) e.observation = std::max(e.observation, double(std::fabs(oa[i] + ob[i])));
    e.steps = k + 1;
    e.ended_together = ra.done() == rb.done();
    if (ra.done() || rb.done()) break;
  }
  return e;
}
}  // namespace

// The tank, the risers, the start pose, the rotor layout, the sensor fan, the Lee controller and
// the medium model are symmetric under y -> -y, except two terms of the original vehicle: RotorS's
// rotor rolling moment, which has no spin sign, and the off-diagonal added mass (docs/model.md §2). Without
// them a mirrored flight is the mirror image to rounding (results/sensitivity.md, "Mirror test").
TEST(NavEnv, MirrorImageFlightIsMirroredExceptTheChiralTerms) {
  const MirrorError sym = fly_mirrored(
      "vehicle: {rolling_moment_coefficient: 0.0}\n"
      "medium: {added_mass_rotational: [0.0156, 0, 0, 0, 0.03, 0, 0, 0, 0.0166]}\n");
  EXPECT_GT(sym.steps, 50);  // the flight crosses the surface (about step 25) before it ends
  EXPECT_LT(sym.position, 1e-9);
  EXPECT_LT(sym.yaw, 1e-9);
  EXPECT_LT(sym.observation, 1e-5);  // float observations
  EXPECT_TRUE(sym.ended_together);
  // The default (original) vehicle is slightly chiral: a few cm over a 17 s flight, far below
  // the 0.6 m collision range.
  const MirrorError def = fly_mirrored("");
  EXPECT_GT(def.position, 1e-3);
  EXPECT_LT(def.position, 0.1);
}
