// Wind (docs/model.md §2): discrete OU per horizontal axis, held per period, acting only via rotor drag
// in air.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/simulator.hpp"
#include "sim_test_util.hpp"

namespace {

using namespace huauv;

using test::Cfg;

using test::all;

bool same(const VehicleState& a, const VehicleState& b) {
  return a.position == b.position && a.orientation.coeffs() == b.orientation.coeffs() &&
         a.linear_velocity == b.linear_velocity && a.angular_velocity == b.angular_velocity;
}

TEST(SimWind, StationaryStatistics) {
  // Body at rest with no forces at all (g = 0, rotors off), so only the wind process runs.
  Cfg c;
  c.sim.gravity = 0.0;
  Simulator sim = c.make();
  sim.reset(Vector3(0, 0, 2.0), 0.0, 2021);
  const int periods = 20000;
  double s1[2] = {0, 0}, s2[2] = {0, 0}, s11[2] = {0, 0};
  Eigen::Vector2d prev = sim.state().wind;
  for (int p = 0; p < periods; ++p) {
    const Eigen::Vector2d w = sim.state().wind;
    for (int a = 0; a < 2; ++a) {
      s1[a] += w[a];
      s2[a] += w[a] * w[a];
      s11[a] += w[a] * prev[a];
    }
    prev = w;
    for (int k = 0; k < 100; ++k) sim.step(all(0.0));
  }
  EXPECT_EQ(sim.state().position, Vector3(0, 0, 2.0));
  const double expect_std = 0.075 / std::sqrt(1.0 - 0.85 * 0.85);  // 0.14237
  EXPECT_NEAR(expect_std, 0.1424, 1e-4);
  double var = 0, mean_abs = 0, rho = 0;
  for (int a = 0; a < 2; ++a) {
    const double m = s1[a] / periods;
    const double v = s2[a] / periods - m * m;
    var += 0.5 * v;
    mean_abs = std::max(mean_abs, std::abs(m));
    rho += 0.5 * (s11[a] / periods - m * m) / v;
  }
  // AR(1) with rho = 0.85 over N = 20000 samples per axis: the sample variance has relative
  // s.e. sqrt(2 (1 + rho^2) / ((1 - rho^2) N)) = 2.5 % per axis, 1.8 % pooled, so the std
  // has 0.9 %: 4 % is 4.5 s.e. The mean has s.e. sigma_st sqrt((1+rho)/((1-rho) N)) = 0.0035
  // per axis (tolerance 0.015); the lag-1 autocorrelation s.e. sqrt((1-rho^2)/2N) = 0.0026.
  EXPECT_NEAR(std::sqrt(var), expect_std, 0.04 * expect_std);
  EXPECT_LT(mean_abs, 0.015);
  EXPECT_NEAR(rho, 0.85, 0.012);
}

TEST(SimWind, HeldPerPeriodAndSeeded) {
  Cfg c;
  Simulator sim = c.make();
  sim.reset(Vector3(0, 0, 2.0), 0.0, 9);
  const Eigen::Vector2d w0 = sim.state().wind;
  EXPECT_NE(w0, Eigen::Vector2d::Zero());  // starts from a stationary draw
  const double h = sim.hover_rotor_speed();
  for (int k = 0; k < 100; ++k) {
    sim.step(all(h));
    ASSERT_EQ(sim.state().wind, w0) << k;
  }
  sim.step(all(h));  // t = 1.0: a new sample
  EXPECT_NE(sim.state().wind, w0);
  Simulator other = c.make();
  other.reset(Vector3(0, 0, 2.0), 0.0, 10);
  EXPECT_NE(other.state().wind, w0);
  other.reset(Vector3(0, 0, 2.0), 0.0, 9);
  EXPECT_EQ(other.state().wind, w0);
}

TEST(SimWind, DisabledHasNoEffect) {
  Cfg c;
  c.wind.enabled = false;
  Simulator a = c.make(), b = c.make();
  a.reset(Vector3(0, 0, 2.0), 0.1, 1);
  b.reset(Vector3(0, 0, 2.0), 0.1, 999);
  const double h = a.hover_rotor_speed();
  for (int k = 0; k < 300; ++k) {
    const Vector4 u(h + 2.0 * std::sin(0.1 * k), h - 1.0, h + 1.0, h - 2.0 * std::sin(0.1 * k));
    a.step(u);
    b.step(u);
    ASSERT_TRUE(same(a.state(), b.state())) << k;
    ASSERT_EQ(a.state().wind, Eigen::Vector2d::Zero());
  }
}

TEST(SimWind, RotorDragFromWindAtRest) {
  // Constant wind (sigma = 0 keeps the stationary start at mu): at rest the four rotor drags
  // sum to 4 |w_hover| c_d (mu, mu), so after the first step v = dt F / m.
  Cfg c;
  c.wind.mu = 0.5;
  c.wind.sigma = 0.0;
  Simulator sim = c.make();
  sim.reset(Vector3(0, 0, 2.0), 0.0, 1);
  EXPECT_EQ(sim.state().wind, Eigen::Vector2d(0.5, 0.5));
  const double h = sim.hover_rotor_speed();
  sim.step(all(h));
  const double f = 4.0 * h * 8.06428e-5 * 0.5;
  EXPECT_NEAR(sim.state().linear_velocity.x(), 0.01 * f / 2.079, 1e-13);
  EXPECT_NEAR(sim.state().linear_velocity.y(), 0.01 * f / 2.079, 1e-13);
  EXPECT_NEAR(sim.state().linear_velocity.z(), 0.0, 1e-13);
  for (int k = 0; k < 100; ++k) sim.step(all(h));
  EXPECT_GT(sim.state().position.x(), 0.0);  // blown downwind
  EXPECT_GT(sim.state().position.y(), 0.0);
}

TEST(SimWind, NoEffectUnderWater) {
  Cfg on, off;
  off.wind.enabled = false;
  on.wind.mu = 0.5;  // strong wind
  Simulator a = on.make(), b = off.make();
  a.reset(Vector3(0, 0, -0.7), 0.0, 3);
  b.reset(Vector3(0, 0, -0.7), 0.0, 4);
  const double h = a.hover_rotor_speed();
  for (int k = 0; k < 150; ++k) {
    const Vector4 u(h + 3.0, h - 3.0, h - 3.0, h + 3.0);
    a.step(u);
    b.step(u);
    ASSERT_TRUE(same(a.state(), b.state())) << k;
  }
  EXPECT_LT(a.state().position.z(), -0.05);
}

}  // namespace
