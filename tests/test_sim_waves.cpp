// Surface waves in the simulator (docs/medium.md): the local surface height decides the
// medium flag, the submerged fraction, buoyancy and the range sensor's medium, as the analytic
// Airy surface eta(x, y, t) = A cos(k (x cos d + y sin d) - w t), w^2 = g k, says.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/medium/medium_model.hpp"
#include "sim/simulator.hpp"
#include "sim_test_util.hpp"

namespace {

using namespace huauv;

struct Wave {
  double A, T, d, g = 9.81;
  double eta(double x, double y, double t) const {
    const double w = 2.0 * M_PI / T, k = w * w / g;
    return A * std::cos(k * (x * std::cos(d) + y * std::sin(d)) - w * t);
  }
};

test::CalmCfg waves_cfg(const Wave& w) {
  test::CalmCfg c;
  c.medium.waves.amplitude = w.A;
  c.medium.waves.period = w.T;
  c.medium.waves.direction = w.d;
  return c;
}

TEST(SimWaves, HeldBodyMediumFlagFlipsWithTheSurface) {
  // Hover thrust against weight and no buoyancy: the body stays at z = -0.02 (to 1e-6 m) while
  // the waves pass over it.
  const Wave wave{0.1, 1.6, 0.9};
  test::CalmCfg c = waves_cfg(wave);
  c.medium.buoyancy = false;
  c.sensor.range_max_water = 1.0;  // the sonar sees no wall 3.8 m ahead, the lidar does
  Simulator sim = c.make();
  const Vector3 p0(1.1, -0.7, -0.02);
  sim.reset(p0, 0.0, 1);
  const double h = sim.hover_rotor_speed();
  int water = 0, sonar = 0, lidar = 0;
  const int n_steps = 320;  // two periods
  for (int n = 1; n <= n_steps; ++n) {
    sim.step(test::all(h));
    const VehicleState& s = sim.state();
    ASSERT_LT((s.position - p0).norm(), 1e-6) << n;
    const Vector3& p = s.position;
    const double eta = wave.eta(p.x(), p.y(), s.time);
    ASSERT_NEAR(s.surface, eta, 1e-15);
    ASSERT_EQ(s.medium(), p.z() > s.surface ? Medium::air : Medium::water) << n;
    ASSERT_EQ(s.submerged_fraction, submerged_fraction_ramp(p.z() - s.surface, 0.1)) << n;
    if (std::fabs(p.z() - eta) > 1e-9) {
      ASSERT_EQ(s.medium(), p.z() > eta ? Medium::air : Medium::water) << n;
    }
    water += s.medium() == Medium::water;
    // The range sensor's mount point (0.05 m up) picks lidar or sonar by the same surface.
    const double r0 = sim.range_scan().range[10];  // 7.1 deg left of +x, wall x = 4.9 ahead
    if (p.z() + 0.05 <= wave.eta(p.x(), p.y(), s.time) - 1e-9) {
      EXPECT_EQ(r0, c.sensor.no_return) << n;
      ++sonar;
    } else if (p.z() + 0.05 > wave.eta(p.x(), p.y(), s.time) + 1e-9) {
      EXPECT_NEAR(r0, (4.9 - 1.1) / std::cos((-135.0 + 10 * 270.0 / 19) * M_PI / 180.0), 1e-5) << n;
      ++lidar;
    }
  }
  // Shares of the period: under water while eta >= z (acos(-0.2) / pi), sonar while eta >= 0.03
  // (acos(0.3) / pi).
  EXPECT_NEAR(water / double(n_steps), std::acos(-0.2) / M_PI, 0.01);
  EXPECT_NEAR(sonar / double(n_steps), std::acos(0.3) / M_PI, 0.01);
  EXPECT_GT(lidar, 0);
}

TEST(SimWaves, SurfaceIsTheAnalyticAiryWave) {
  const Wave wave{0.15, 2.5, -0.4};
  Simulator sim = waves_cfg(wave).make();
  for (double x : {-2.0, 0.0, 3.1})
    for (double t : {0.0, 0.4, 3.3}) EXPECT_NEAR(sim.medium_model().surface_height(x, 0.7, t), wave.eta(x, 0.7, t), 1e-15);
}

TEST(SimWaves, BuoyancyFollowsTheLocalSurface) {
  // A hovering body near the surface: every step's buoyancy is rho g V ramp(z - eta(x, y, t))
  // at the pose and time the step started from.
  const Wave wave{0.12, 1.2, 0.3};
  Simulator sim = waves_cfg(wave).make();
  sim.reset(Vector3(0.4, 0.2, 0.0), 0.0, 1);
  const double h = sim.hover_rotor_speed(), full = 1028.0 * 1e-4 * 9.81;
  double lo = full, hi = 0.0;
  for (int n = 0; n < 240; ++n) {
    const VehicleState before = sim.state();
    sim.step(test::all(h));
    const double eta = wave.eta(before.position.x(), before.position.y(), before.time);
    const double frac = submerged_fraction_ramp(before.position.z() - eta, 0.1);
    ASSERT_NEAR(sim.last_medium_wrench().buoyancy_world.z(), 1028.0 * 1e-4 * frac * 9.81, 1e-12) << n;
    lo = std::min(lo, sim.last_medium_wrench().buoyancy_world.z());
    hi = std::max(hi, sim.last_medium_wrench().buoyancy_world.z());
  }
  EXPECT_EQ(lo, 0.0);   // troughs leave it dry
  EXPECT_EQ(hi, full);  // crests cover it
}

TEST(SimWaves, ZeroAmplitudeIsTheFlatTank) {
  // The default path, bit for bit: amplitude 0 with any period and direction.
  test::Cfg flat, zero;
  zero.medium.waves = WavesParams{0.0, 0.7, 1.0};
  Simulator a = flat.make(), b = zero.make();
  a.reset(Vector3(0, 0, 0.03), 0.1, 4);
  b.reset(Vector3(0, 0, 0.03), 0.1, 4);
  const double h = a.hover_rotor_speed();
  for (int k = 0; k < 300; ++k) {
    const Vector4 u = Vector4(h - 30.0, h - 25.0, h - 35.0, h - 28.0) + Vector4::Constant(k < 150 ? 0.0 : 60.0);
    a.step(u);
    b.step(u);
    ASSERT_EQ(a.state().position, b.state().position) << k;
    ASSERT_EQ(a.state().linear_velocity, b.state().linear_velocity) << k;
    ASSERT_EQ(b.state().surface, 0.0);
  }
  EXPECT_LT(a.state().position.z(), 0.0);  // it went under
}

}  // namespace
