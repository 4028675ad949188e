// Medium model (docs/model.md §2): added mass, Coriolis, damping, profiles, thrust factor, current.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/simulator.hpp"
#include "sim_test_util.hpp"

namespace {

using namespace huauv;
using Matrix6 = Eigen::Matrix<double, 6, 6>;

using Cfg = test::CalmCfg;

using test::all;

// Body 6-vector [v; w] in body axes from the public state.
Vector6 nu_of(const VehicleState& s) {
  Vector6 n;
  n.head<3>() = s.orientation.toRotationMatrix().transpose() * s.linear_velocity;
  n.tail<3>() = s.angular_velocity;
  return n;
}

// Added mass in body FLU axes: the published rotational block (FRD) with the xy and xz
// couplings negated by T = diag(1, -1, -1).
Matrix6 added_mass_flu() {
  Matrix6 m = Matrix6::Zero();
  m.diagonal().head<3>().setConstant(1.93);
  m.block<3, 3>(3, 3) << 0.0156, -0.0014, -0.0004,  //
      -0.0014, 0.03, 0.0011,                        //
      -0.0004, 0.0011, 0.0166;
  return m;
}

Vector6 damping_coeffs() {
  Vector6 d;
  d << 0.0125, 0.0125, 0.0499, 0.0125, 0.0125, 0.0499;
  return d;
}

// A wobbling command pattern that makes the body translate and rotate about all axes.
Vector4 wobble(double h, int k) {
  const double a = 15.0 * std::sin(0.11 * k), b = 12.0 * std::cos(0.07 * k), c = 20.0 * std::sin(0.05 * k);
  return Vector4(h - a + b + c, h + a - b + c, h - a - b - c, h + a + b - c);
}

double kinetic_energy(const VehicleState& s) {
  const Eigen::Vector3d J(0.0347563, 0.0458929, 0.0977);
  return 0.5 * 2.079 * s.linear_velocity.squaredNorm() +
         0.5 * s.angular_velocity.cwiseProduct(s.angular_velocity).dot(J);
}

TEST(SimMedium, BuoyancyAcceleratesEffectiveMass) {
  // Hover thrust cancels weight; the net force is buoyancy, and with the added-mass filter
  // converged the heave acceleration is F_b / (m + M_A) = 1.00847 / 4.009.
  for (auto profile : {MediumProfile::as_published, MediumProfile::physical}) {
    Cfg c;
    c.medium.profile = profile;
    c.medium.damping = false;
    Simulator sim = c.make();
    sim.reset(Vector3(0, 0, -1.0), 0.0, 1);
    const double h = sim.hover_rotor_speed();
    double vz_prev = 0.0;
    for (int k = 0; k < 100; ++k) {
      vz_prev = sim.state().linear_velocity.z();
      sim.step(all(h));
    }
    const double a = (sim.state().linear_velocity.z() - vz_prev) / c.sim.physics_dt;
    EXPECT_NEAR(a, 1028.0 * 1e-4 * 9.81 / (2.079 + 1.93), 1e-9);
    EXPECT_LT(sim.state().position.z(), -0.05);
  }
}

TEST(SimMedium, AddedMassFollowsFilterAndFrdConversion) {
  Cfg c;
  Simulator sim = c.make();
  sim.reset(Vector3(0, 0, -0.8), 0.3, 1);
  const double h = sim.hover_rotor_speed(), dt = c.sim.physics_dt;
  const Matrix6 MA = added_mass_flu();
  Vector6 af = Vector6::Zero(), last = Vector6::Zero();
  double max_rot = 0.0;
  for (int k = 0; k < 150; ++k) {
    const Vector6 nu = nu_of(sim.state());
    af = 0.7 * af + 0.3 * (nu - last) / dt;
    last = nu;
    sim.step(wobble(h, k));
    const Vector6 expect = -MA * af;
    const Vector6 got = sim.last_medium_wrench().added_mass;
    for (int i = 0; i < 6; ++i) ASSERT_NEAR(got[i], expect[i], 1e-9 * (1.0 + expect.norm())) << k << " " << i;
    max_rot = std::max(max_rot, got.tail<3>().norm());
  }
  EXPECT_GT(max_rot, 1e-4);  // the rotational block was exercised
}

TEST(SimMedium, CoriolisIsFossenAndPowerless) {
  Cfg c;
  Simulator sim = c.make();
  sim.reset(Vector3(0, 0, -0.8), 0.0, 1);
  const double h = sim.hover_rotor_speed();
  const Matrix6 MA = added_mass_flu();
  double max_c = 0.0;
  for (int k = 0; k < 150; ++k) {
    const Vector6 nu = nu_of(sim.state());
    sim.step(wobble(h, k));
    const Vector6 tc = sim.last_medium_wrench().coriolis;
    // tau_C = -C_A(nu) nu, C_A = [0, -S(a1); -S(a1), -S(a2)], [a1; a2] = M_A nu.
    const Vector6 ab = MA * nu;
    const Eigen::Vector3d a1 = ab.head<3>(), a2 = ab.tail<3>(), v = nu.head<3>(), w = nu.tail<3>();
    Vector6 expect;
    expect.head<3>() = a1.cross(w);
    expect.tail<3>() = a1.cross(v) + a2.cross(w);
    for (int i = 0; i < 6; ++i) ASSERT_NEAR(tc[i], expect[i], 1e-12) << k;
    // C_A is skew-symmetric: it does no work.
    EXPECT_NEAR(nu.dot(tc), 0.0, 1e-15 + 1e-12 * nu.norm() * tc.norm());
    max_c = std::max(max_c, tc.norm());
  }
  EXPECT_GT(max_c, 1e-5);
}

TEST(SimMedium, DampingSignsAndScaling) {
  const Vector6 D = damping_coeffs();
  for (auto profile : {MediumProfile::as_published, MediumProfile::physical}) {
    for (double z0 : {-0.8, -0.03, 2.0}) {
      Cfg c;
      c.medium.profile = profile;
      Simulator sim = c.make();
      sim.reset(Vector3(0, 0, z0), 0.0, 1);
      const double h = sim.hover_rotor_speed();
      bool partial = false;
      for (int k = 0; k < 40; ++k) {
        const Vector6 nu = nu_of(sim.state());
        const double frac = sim.state().submerged_fraction;
        partial = partial || (frac > 0.0 && frac < 1.0);
        sim.step(wobble(h, k) + Vector4::Constant(k < 20 ? -30.0 : 30.0));
        const Vector6 dn = (D + D.cwiseProduct(nu.cwiseAbs())).cwiseProduct(nu);
        const Vector6 expect = profile == MediumProfile::physical ? Vector6(-frac * dn) : dn;
        const Vector6 got = sim.last_medium_wrench().damping;
        for (int i = 0; i < 6; ++i) ASSERT_NEAR(got[i], expect[i], 1e-14) << z0 << " " << k;
      }
      EXPECT_EQ(partial, z0 == -0.03);
      if (profile == MediumProfile::physical && z0 > 0) {
        EXPECT_EQ(sim.last_medium_wrench().damping.norm(), 0.0);
        EXPECT_EQ(sim.last_medium_wrench().added_mass.norm(), 0.0);
        EXPECT_EQ(sim.last_medium_wrench().coriolis.norm(), 0.0);
      } else {
        EXPECT_GT(sim.last_medium_wrench().damping.norm(), 1e-6);  // moving: nonzero
      }
    }
  }
}

// Rise under thrust with gravity and buoyancy off, then coast: returns the kinetic energy every
// 0.1 s of the 2 s coast.
std::vector<double> coast(MediumProfile profile) {
  Cfg c;
  c.sim.gravity = 0.0;
  c.medium.buoyancy = false;
  c.medium.profile = profile;
  Simulator sim = c.make();
  sim.reset(Vector3(0, 0, -1.0), 0.0, 1);
  for (int k = 0; k < 20; ++k) sim.step(all(400.0));
  for (int k = 0; k < 30; ++k) sim.step(all(0.0));  // rotors spin down (tau 0.025 s)
  std::vector<double> ke;
  for (int k = 0; k <= 200; ++k) {
    if (k % 10 == 0) ke.push_back(kinetic_energy(sim.state()));
    sim.step(all(0.0));
  }
  EXPECT_LT(sim.state().position.z(), -0.05);  // stayed fully submerged
  EXPECT_GT(sim.state().linear_velocity.z(), 0.1);
  return ke;
}

TEST(SimMedium, PhysicalDissipatesAsPublishedAddsEnergy) {
  const auto phys = coast(MediumProfile::physical);
  const auto publ = coast(MediumProfile::as_published);
  for (std::size_t i = 1; i < phys.size(); ++i) {
    EXPECT_LT(phys[i], phys[i - 1]) << i;
    EXPECT_GT(publ[i], publ[i - 1]) << i;
  }
  // Heave: (m + M_A) dw/dt = -(d + d|w|) w, so over 2 s at w ~ 0.25 m/s the speed falls by
  // about 2 * 0.0499 * 1.25 / 4.009 = 3.1 %, i.e. the energy by about 6 %.
  const double r = phys.back() / phys.front();
  EXPECT_GT(r, 0.92);
  EXPECT_LT(r, 0.96);
  EXPECT_GT(publ.back() / publ.front(), 1.04);
}

TEST(SimMedium, SwitchesTurnTermsOff) {
  Cfg c;
  c.medium.added_mass = false;
  c.medium.coriolis = false;
  c.medium.damping = false;
  Simulator sim = c.make();
  sim.reset(Vector3(0, 0, -0.8), 0.0, 1);
  const double h = sim.hover_rotor_speed();
  for (int k = 0; k < 50; ++k) sim.step(wobble(h, k));
  const MediumWrench& w = sim.last_medium_wrench();
  EXPECT_EQ(w.added_mass.norm(), 0.0);
  EXPECT_EQ(w.coriolis.norm(), 0.0);
  EXPECT_EQ(w.damping.norm(), 0.0);
  EXPECT_GT(w.buoyancy_world.z(), 1.0);
}

TEST(SimMedium, WaterThrustFactor) {
  // First step from rest: no added mass yet (a_f = 0), no damping or Coriolis at rest, so
  // v1 = dt (T_total + F_b - m g) / m exactly.
  Cfg c;
  c.medium.water_thrust_factor = 0.5;
  Simulator sim = c.make();
  const double h = sim.hover_rotor_speed(), m = 2.079, g = 9.81, dt = 0.01;
  sim.reset(Vector3(0, 0, -0.8), 0.0, 1);
  sim.step(all(h));
  const double fb = 1028.0 * 1e-4 * g;
  EXPECT_NEAR(sim.state().linear_velocity.z(), dt * (0.5 * m * g + fb - m * g) / m, 1e-12);
  // In air the factor does not apply.
  sim.reset(Vector3(0, 0, 2.0), 0.0, 1);
  sim.step(all(h));
  EXPECT_NEAR(sim.state().linear_velocity.z(), 0.0, 1e-12);
}

TEST(SimMedium, ConstantCurrentDragsTheBody) {
  Cfg c;
  c.medium.profile = MediumProfile::physical;
  c.current.model = CurrentModel::constant;
  c.current.velocity = {0.2, 0.0, 0.0};
  Simulator sim = c.make();
  sim.reset(Vector3(0, 0, -0.8), 0.0, 1);
  EXPECT_EQ(sim.state().current, Vector3(0.2, 0.0, 0.0));
  const double h = sim.hover_rotor_speed();
  sim.step(all(h));
  // Fluid-relative velocity (-0.2, 0, 0): physical damping pushes +x with (d + d 0.2) 0.2.
  EXPECT_NEAR(sim.last_medium_wrench().damping.x(), (0.0125 + 0.0125 * 0.2) * 0.2, 1e-15);
  EXPECT_NEAR(sim.last_medium_wrench().added_mass.norm(), 0.0, 1e-15);  // no first-step kick
  for (int k = 0; k < 100; ++k) sim.step(all(h));
  EXPECT_GT(sim.state().linear_velocity.x(), 0.0);
  EXPECT_LT(sim.state().linear_velocity.x(), 0.2);
  // The current does not act in air.
  sim.reset(Vector3(0, 0, 2.0), 0.0, 1);
  for (int k = 0; k < 50; ++k) sim.step(all(h));
  EXPECT_NEAR(sim.state().linear_velocity.x(), 0.0, 1e-12);
}

TEST(SimMedium, OuCurrentIsHeldPerPeriodAndSeeded) {
  Cfg c;
  c.current.model = CurrentModel::ou;
  c.current.velocity = {0.1, 0.0, 0.0};
  c.current.sigma = 0.02;
  Simulator a = c.make(), b = c.make();
  a.reset(Vector3(0, 0, -0.8), 0.0, 5);
  b.reset(Vector3(0, 0, -0.8), 0.0, 6);
  EXPECT_NE(a.state().current, b.state().current);
  const Vector3 c0 = a.state().current;
  for (int k = 0; k < 100; ++k) {
    a.step(all(a.hover_rotor_speed()));
    ASSERT_EQ(a.state().current, c0);
  }
  a.step(all(a.hover_rotor_speed()));  // starts the second period
  EXPECT_NE(a.state().current, c0);
}

}  // namespace
