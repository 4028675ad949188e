// Medium models as pure functions of state -> wrench (docs/medium.md): no ODE world, analytic
// expectations for buoyancy, damping, added mass, Coriolis, partial submersion, current and the
// Airy wave surface.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <iterator>

#include "config/config.hpp"
#include "sim/medium/fossen.hpp"
#include "sim/medium/medium_model.hpp"
#include "sim/medium/waves.hpp"

namespace {

using namespace huauv;

const double kRho = 1028.0, kV = 1e-4, kG = 9.81;
const double kFull = kRho * kG * kV;  // 1.00847 N

std::unique_ptr<const MediumModel> make(MediumProfile p, const MediumParams& base = {}) {
  MediumParams m = base;
  m.profile = p;
  return make_medium_model(m, SimParams{});
}

// A body at `z` below a flat surface, moving with body-axes velocity nu = [v; w], identity attitude.
BodyState at(double z, const Vector6& nu = Vector6::Zero()) {
  BodyState b;
  b.position = Vector3(0.3, -0.2, z);
  b.velocity = nu.head<3>();
  b.angular_velocity = nu.tail<3>();
  return b;
}

Vector6 d_coeffs() {
  Vector6 d;
  d << 0.0125, 0.0125, 0.0499, 0.0125, 0.0125, 0.0499;
  return d;
}

template <class V>
bool bits(const V& a, const V& b) {
  return std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}
bool bits(const MediumWrench& a, const MediumWrench& b) {
  return bits(a.buoyancy_world, b.buoyancy_world) && bits(a.added_mass, b.added_mass) &&
         bits(a.coriolis, b.coriolis) && bits(a.damping, b.damping);
}

// The filter is at rest (reset with no current) before the first wrench.
MediumWrench first_wrench(const MediumModel& m, const BodyState& b) {
  MediumState s;
  BodyState rest = b;
  rest.velocity.setZero();
  rest.angular_velocity.setZero();
  m.reset(rest, s);
  return m.wrench(b, s);
}

TEST(SimMediumModels, RegistryBuildsEveryConfigName) {
  // Every name the config accepts for medium.profile has a model, and names round-trip.
  const MediumProfile registered[] = {
#define HUAUV_MEDIUM_VALUE(name) MediumProfile::name,
      HUAUV_MEDIUM_MODELS(HUAUV_MEDIUM_VALUE)
#undef HUAUV_MEDIUM_VALUE
  };
  EXPECT_EQ(std::size(registered), 2u);  // as_published, physical
  for (MediumProfile p : registered) {
    auto m = make(p);
    ASSERT_NE(m, nullptr) << medium_profile_name(p);
    EXPECT_EQ(m->surface_height(1.0, 2.0, 3.0), 0.0);
    const ExperimentConfig c = parse_config(std::string("medium: {profile: ") + medium_profile_name(p) + "}\n", "t.yaml");
    EXPECT_EQ(c.medium.profile, p);
  }
}

TEST(SimMediumModels, BuoyancyIsRhoGVsubmerged) {
  for (MediumProfile p : {MediumProfile::as_published, MediumProfile::physical}) {
    auto m = make(p);
    EXPECT_EQ(first_wrench(*m, at(-0.7)).buoyancy_world, Vector3(0.0, 0.0, kFull));
    EXPECT_EQ(first_wrench(*m, at(1.0)).buoyancy_world, Vector3::Zero());
    EXPECT_EQ(first_wrench(*m, at(0.0)).buoyancy_world.z(), 0.0);
    // Ramp over the box height h = 0.1: z = -0.02 -> (0.02 + 0.05) / 0.1 = 0.7 submerged.
    EXPECT_NEAR(first_wrench(*m, at(-0.02)).buoyancy_world.z(), 0.7 * kFull, 1e-14);
    EXPECT_NEAR(m->submerged_fraction(-0.02), 0.7, 1e-15);
    EXPECT_EQ(m->submerged_fraction(-0.05), 1.0);
    EXPECT_EQ(m->submerged_fraction(0.05), 0.0);
    MediumParams off;
    off.buoyancy = false;
    EXPECT_EQ(first_wrench(*make(p, off), at(-0.7)).buoyancy_world.z(), 0.0);
  }
}

TEST(SimMediumModels, DampingSignAndMagnitude) {
  Vector6 nu;
  nu << 0.3, -0.2, 0.1, 0.5, -0.4, 0.25;
  const Vector6 D = d_coeffs();
  const Vector6 dn = (D + D.cwiseProduct(nu.cwiseAbs())).cwiseProduct(nu);  // (D + D|nu|) nu
  // Surge by hand: (0.0125 + 0.0125 * 0.3) * 0.3 = 0.004875.
  EXPECT_NEAR(dn[0], 0.004875, 1e-15);
  MediumParams no_am;
  no_am.added_mass = false;
  no_am.coriolis = false;
  for (double z : {-0.7, -0.02, 1.0}) {
    const double frac = submerged_fraction_ramp(z, 0.1);
    const MediumWrench pub = first_wrench(*make(MediumProfile::as_published, no_am), at(z, nu));
    const MediumWrench phy = first_wrench(*make(MediumProfile::physical, no_am), at(z, nu));
    for (int i = 0; i < 6; ++i) {
      // As published: along nu at full strength in air and water (adds energy).
      EXPECT_NEAR(pub.damping[i], dn[i], 1e-15) << z;
      // Physical: against nu, in proportion to submersion, none in air.
      EXPECT_NEAR(phy.damping[i], -frac * dn[i], 1e-15) << z;
    }
    EXPECT_GT(nu.dot(pub.damping), 0.0);
    if (frac > 0.0) EXPECT_LT(nu.dot(phy.damping), 0.0);
    else EXPECT_EQ(phy.damping, Vector6::Zero());
  }
}

TEST(SimMediumModels, AddedMassFollowsTheFilter) {
  // Surge from rest to 0.1 m/s: a_f = (1 - 0.7) 0.1 / 0.01 = 3 m/s^2, force -M_A a_f = -5.79 N;
  // held at 0.1 m/s, a_f decays by 0.7 per step: -4.053 N.
  MediumParams m;
  m.damping = false;
  m.coriolis = false;
  for (MediumProfile p : {MediumProfile::as_published, MediumProfile::physical}) {
    auto model = make(p, m);
    for (double z : {-0.7, -0.02}) {
      const double scale = p == MediumProfile::physical ? submerged_fraction_ramp(z, 0.1) : 1.0;
      Vector6 nu = Vector6::Zero();
      nu[0] = 0.1;
      MediumState s;
      model->reset(at(z), s);
      const MediumWrench w1 = model->wrench(at(z, nu), s);
      EXPECT_NEAR(w1.added_mass[0], -scale * 5.79, 1e-12);
      const MediumWrench w2 = model->wrench(at(z, nu), s);
      EXPECT_NEAR(w2.added_mass[0], -scale * 4.053, 1e-12);
      for (int i = 1; i < 6; ++i) EXPECT_EQ(w2.added_mass[i], 0.0);
    }
  }
  // Yaw from rest to 1 rad/s: the FLU torque is -M_A,FLU(:, yaw) a_f with a_f = 30 rad/s^2, and
  // the published FRD couplings (0.0004, 0.0011) flip sign to (-0.0004, 0.0011) in FLU.
  auto model = make(MediumProfile::as_published, m);
  Vector6 nu = Vector6::Zero();
  nu[5] = 1.0;
  const MediumWrench w = first_wrench(*model, at(-0.7, nu));
  EXPECT_NEAR(w.added_mass[3], -30.0 * -0.0004, 1e-14);
  EXPECT_NEAR(w.added_mass[4], -30.0 * 0.0011, 1e-14);
  EXPECT_NEAR(w.added_mass[5], -30.0 * 0.0166, 1e-14);
}

TEST(SimMediumModels, CoriolisIsFossenAndPowerless) {
  // Surge 0.2 m/s while yawing at 0.5 rad/s: a1 = M_A v = (0.386, 0, 0), force a1 x w =
  // (0, -0.193, 0) (the sway force of a turning hull); torque a1 x v + a2 x w.
  MediumParams m;
  m.damping = false;
  m.added_mass = false;
  Vector6 nu = Vector6::Zero();
  nu[0] = 0.2;
  nu[5] = 0.5;
  const MediumWrench w = first_wrench(*make(MediumProfile::as_published, m), at(-0.7, nu));
  EXPECT_NEAR(w.coriolis[0], 0.0, 1e-15);
  EXPECT_NEAR(w.coriolis[1], -0.193, 1e-15);
  EXPECT_NEAR(w.coriolis[2], 0.0, 1e-15);
  // a2 = M_A,rot w = 0.5 (-0.0004, 0.0011, 0.0166); a2 x w = (0.0011 * 0.5 * 0.5, 0.0004 * 0.25, 0).
  EXPECT_NEAR(w.coriolis[3], 0.000275, 1e-15);
  EXPECT_NEAR(w.coriolis[4], 0.0001, 1e-15);
  EXPECT_NEAR(w.coriolis[5], 0.0, 1e-15);
  // Skew-symmetric C_A does no work, for any nu.
  Vector6 n2;
  n2 << 0.3, -0.1, 0.2, 0.7, -0.5, 0.4;
  const MediumWrench w2 = first_wrench(*make(MediumProfile::physical, m), at(-0.02, n2));
  EXPECT_GT(w2.coriolis.norm(), 1e-3);
  EXPECT_NEAR(n2.dot(w2.coriolis), 0.0, 1e-17);
}

TEST(SimMediumModels, CurrentIsRelativeAndNoFirstStepKick) {
  // A body at rest in a 0.2 m/s current: nu = -0.2 x, physical damping pushes it downstream
  // with (d + d 0.2) 0.2; the reset filter gives no added-mass kick.
  auto model = make(MediumProfile::physical);
  BodyState b = at(-0.7);
  b.current_world = Vector3(0.2, 0.0, 0.0);
  b.current = b.current_world;
  MediumState s;
  model->reset(b, s);
  const MediumWrench w = model->wrench(b, s);
  EXPECT_NEAR(w.damping[0], (0.0125 + 0.0125 * 0.2) * 0.2, 1e-15);
  EXPECT_EQ(w.added_mass, Vector6::Zero());
  // 70 % submerged: 70 % of the current acts, on 70 % of the damping.
  b.position.z() = -0.02;
  model->reset(b, s);
  const MediumWrench h = model->wrench(b, s);
  EXPECT_NEAR(h.damping[0], 0.7 * (0.0125 + 0.0125 * 0.14) * 0.14, 1e-15);
}

TEST(SimMediumModels, ModelStateIsPlainData) {
  // Replaying from a copied state gives the same wrench bit for bit.
  auto model = make(MediumProfile::as_published);
  MediumState s;
  model->reset(at(-0.7), s);
  Vector6 nu;
  nu << 0.1, 0.0, -0.2, 0.3, 0.0, 0.1;
  model->wrench(at(-0.7, nu), s);
  const MediumState copy = s;
  const MediumWrench a = model->wrench(at(-0.7, 2.0 * nu), s);
  MediumState t = copy;
  const MediumWrench b = model->wrench(at(-0.7, 2.0 * nu), t);
  EXPECT_EQ(s, t);
  EXPECT_TRUE(bits(a, b));
}

// --- Surface waves -------------------------------------------------------------------------

MediumParams waves(double amplitude, double period, double direction, MediumProfile p = MediumProfile::physical) {
  MediumParams m;
  m.profile = p;
  m.waves.amplitude = amplitude;
  m.waves.period = period;
  m.waves.direction = direction;
  return m;
}

TEST(SimMediumModels, WaveSurfaceIsAiry) {
  const double A = 0.1, T = 2.0, d = 0.4;
  auto model = make_medium_model(waves(A, T, d), SimParams{});
  const double w = 2.0 * M_PI / T, k = w * w / kG;  // deep water: w^2 = g k
  const double lambda = kG * T * T / (2.0 * M_PI);  // 6.245 m
  EXPECT_NEAR(2.0 * M_PI / k, lambda, 1e-12);
  for (double x : {-3.0, 0.0, 1.7})
    for (double y : {-2.0, 0.5})
      for (double t : {0.0, 0.3, 1.25, 7.9}) {
        const double eta = A * std::cos(k * (x * std::cos(d) + y * std::sin(d)) - w * t);
        EXPECT_NEAR(model->surface_height(x, y, t), eta, 1e-15);
        // Periodic in time (T) and along the direction of travel (lambda); constant across it.
        EXPECT_NEAR(model->surface_height(x, y, t + T), eta, 1e-14);
        EXPECT_NEAR(model->surface_height(x + lambda * std::cos(d), y + lambda * std::sin(d), t), eta, 1e-14);
        EXPECT_NEAR(model->surface_height(x - 2.0 * std::sin(d), y + 2.0 * std::cos(d), t), eta, 1e-14);
      }
  // Crest at the origin at t = 0, trough half a period later; phase speed lambda / T.
  EXPECT_EQ(model->surface_height(0.0, 0.0, 0.0), A);
  EXPECT_NEAR(model->surface_height(0.0, 0.0, 0.5 * T), -A, 1e-15);
  EXPECT_NEAR(model->surface_height(0.25 * lambda * std::cos(d), 0.25 * lambda * std::sin(d), 0.25 * T), A, 1e-15);
}

TEST(SimMediumModels, HeldBodyBuoyancyFollowsTheWave) {
  // A body held at z = -0.02 under waves of A = 0.1 m, T = 2 s travelling along +x sees
  // rho g V ramp(z - eta(x, t)): full at a crest (eta >= z + 0.05), none at a trough
  // (eta <= z), the ramp in between, and the same value one period later.
  const double A = 0.1, T = 2.0, z = -0.02;
  auto model = make_medium_model(waves(A, T, 0.0), SimParams{});
  const double w = 2.0 * M_PI / T, k = w * w / kG;
  BodyState b = at(z);
  b.position.x() = 1.3;
  MediumState s;
  b.surface = model->surface_height(b.position.x(), b.position.y(), 0.0);
  model->reset(b, s);
  double lo = kFull, hi = 0.0;
  int full = 0, none = 0;
  std::vector<double> buoy;
  for (int n = 0; n < 400; ++n) {  // two periods at dt = 0.01
    b.time = 0.01 * n;
    b.surface = model->surface_height(b.position.x(), b.position.y(), b.time);
    const double eta = A * std::cos(k * b.position.x() - w * b.time);
    const double frac = submerged_fraction_ramp(z - eta, 0.1);
    const double fb = model->wrench(b, s).buoyancy_world.z();
    ASSERT_NEAR(fb, kRho * kV * frac * kG, 1e-13) << n;
    buoy.push_back(fb);
    lo = std::min(lo, fb);
    hi = std::max(hi, fb);
    full += frac == 1.0;
    none += frac == 0.0;
  }
  EXPECT_EQ(hi, kFull);
  EXPECT_EQ(lo, 0.0);
  // Time shares per period: fully under while eta >= 0.03 (acos(0.3) / pi), dry while eta <= -0.02.
  EXPECT_NEAR(full / 400.0, std::acos(0.3) / M_PI, 0.015);
  EXPECT_NEAR(none / 400.0, 1.0 - std::acos(-0.2) / M_PI, 0.015);
  for (int n = 0; n < 200; ++n) EXPECT_NEAR(buoy[n + 200], buoy[n], 1e-12) << n;
}

TEST(SimMediumModels, ZeroAmplitudeWavesAreTheFlatModel) {
  // Waves of amplitude 0 over a model give its wrenches bit for bit (the registry skips the
  // wrapper then, so the default path is the paper's code path).
  for (MediumProfile p : {MediumProfile::as_published, MediumProfile::physical}) {
    auto flat = make(p);
    auto zero = make_waves(make(p), WavesParams{0.0, 1.5, 0.7}, kG);
    MediumState sf, sz;
    BodyState b = at(-0.01);
    flat->reset(b, sf);
    b.surface = zero->surface_height(b.position.x(), b.position.y(), 0.0);
    zero->reset(b, sz);
    for (int n = 0; n < 100; ++n) {
      BodyState bf = at(-0.06 + 0.0012 * n);  // through the surface
      bf.time = 0.01 * n;
      bf.velocity = Vector3(0.1 * std::sin(0.3 * n), 0.05, 0.12 * std::cos(0.2 * n));
      bf.angular_velocity = Vector3(0.2, -0.1 * std::sin(0.1 * n), 0.3);
      BodyState bz = bf;
      bz.surface = zero->surface_height(bz.position.x(), bz.position.y(), bz.time);
      ASSERT_EQ(bz.surface, 0.0);
      const MediumWrench a = flat->wrench(bf, sf), c = zero->wrench(bz, sz);
      ASSERT_TRUE(bits(a, c)) << n;
    }
    EXPECT_EQ(sf, sz);
  }
}

}  // namespace
