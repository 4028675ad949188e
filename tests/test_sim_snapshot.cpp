// Simulator snapshot / restore: every mutable quantity (ODE body, rotor filters, medium model
// state, wind and current, RNG streams, step counter) is captured, and a restored simulator
// continues bit for bit like the uninterrupted run.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "sim/simulator.hpp"
#include "sim_test_util.hpp"

namespace {

using namespace huauv;

template <class V>
bool bits(const V& a, const V& b) {
  return std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

// One step's observable record, compared bit for bit.
struct Record {
  VehicleState s;
  MediumWrench w;
  RangeScan scan;
  bool contact;
  bool operator==(const Record& o) const {
    return s.time == o.s.time && bits(s.position, o.s.position) && bits(s.orientation.coeffs(), o.s.orientation.coeffs()) &&
           bits(s.linear_velocity, o.s.linear_velocity) && bits(s.angular_velocity, o.s.angular_velocity) &&
           bits(s.rotor_speed, o.s.rotor_speed) && bits(s.wind, o.s.wind) && bits(s.current, o.s.current) &&
           s.submerged_fraction == o.s.submerged_fraction && s.surface == o.s.surface &&
           bits(w.buoyancy_world, o.w.buoyancy_world) && bits(w.added_mass, o.w.added_mass) &&
           bits(w.coriolis, o.w.coriolis) && bits(w.damping, o.w.damping) && scan.count == o.scan.count &&
           std::memcmp(scan.range.data(), o.scan.range.data(), sizeof(double) * scan.count) == 0 &&
           contact == o.contact;
  }
};

// Commands that make the body climb, tumble a little and cross the surface.
Vector4 command(double h, int k) {
  const double a = 25.0 * std::sin(0.13 * k), b = 18.0 * std::cos(0.09 * k), c = 40.0 * std::sin(0.031 * k);
  return Vector4(h - a + b + c, h + a - b + c, h - a - b - c, h + a + b - c);
}

std::vector<Record> run(Simulator& sim, int k0, int n) {
  std::vector<Record> out;
  const double h = sim.hover_rotor_speed();
  for (int k = k0; k < k0 + n; ++k) {
    sim.step(command(h, k));
    // A scan every 20 steps draws sensor noise (its RNG stream is part of the state).
    RangeScan scan;
    if (k % 20 == 0) scan = sim.range_scan();
    out.push_back({sim.state(), sim.last_medium_wrench(), scan, sim.contact()});
  }
  return out;
}

// Wind and an OU current on, sensor noise on, so every RNG stream and disturbance is live.
test::Cfg noisy(double wave_amplitude) {
  test::Cfg c;
  c.current.model = CurrentModel::ou;
  c.current.velocity = {0.05, -0.02, 0.0};
  c.current.sigma = 0.02;
  c.current.period = 0.5;
  c.wind.period = 0.3;
  c.sensor.noise_std_air = 0.05;
  c.sensor.noise_std_water = 0.08;
  c.medium.waves.amplitude = wave_amplitude;
  c.medium.waves.period = 1.7;
  c.medium.waves.direction = 0.6;
  return c;
}

class SimSnapshotTest : public ::testing::TestWithParam<double> {};

TEST_P(SimSnapshotTest, RestoredSimulatorContinuesBitIdentically) {
  const test::Cfg c = noisy(GetParam());
  Simulator a = c.make();
  a.reset(Vector3(0.5, -0.3, 0.04), 0.2, 11);  // at the surface: medium terms switch on and off
  run(a, 0, 137);
  const SimSnapshot snap = a.snapshot();
  const std::vector<Record> uninterrupted = run(a, 137, 300);

  // A second simulator, elsewhere in another episode, restored from the snapshot.
  Simulator b = c.make();
  b.reset(Vector3(-1.0, 1.0, 2.0), -0.5, 99);
  run(b, 0, 50);
  b.restore(snap);
  const std::vector<Record> restored = run(b, 137, 300);
  ASSERT_EQ(restored.size(), uninterrupted.size());
  for (std::size_t i = 0; i < restored.size(); ++i) ASSERT_TRUE(restored[i] == uninterrupted[i]) << "step " << i;

  // The first simulator rewound to the snapshot replays its own future.
  a.restore(snap);
  const std::vector<Record> replay = run(a, 137, 300);
  for (std::size_t i = 0; i < replay.size(); ++i) ASSERT_TRUE(replay[i] == uninterrupted[i]) << "step " << i;

  // The run crossed the surface, drew wind, current and sensor noise: the state was all live.
  bool air = false, water = false;
  for (const Record& r : uninterrupted) (r.s.medium() == Medium::air ? air : water) = true;
  EXPECT_TRUE(air && water);
  EXPECT_NE(uninterrupted.front().s.wind, uninterrupted.back().s.wind);
  EXPECT_NE(uninterrupted.front().s.current, uninterrupted.back().s.current);
}

TEST_P(SimSnapshotTest, SnapshotWithoutMediumStateDiverges) {
  // The medium model's filter is part of the state: restoring everything else is not enough.
  const test::Cfg c = noisy(GetParam());
  Simulator a = c.make();
  a.reset(Vector3(0.0, 0.0, -0.5), 0.0, 3);
  run(a, 0, 60);
  SimSnapshot snap = a.snapshot();
  const std::vector<Record> ref = run(a, 60, 20);
  snap.medium = MediumState{};
  a.restore(snap);
  const std::vector<Record> off = run(a, 60, 20);
  EXPECT_FALSE(off.front() == ref.front());
}

INSTANTIATE_TEST_SUITE_P(FlatAndWaves, SimSnapshotTest, ::testing::Values(0.0, 0.08));

}  // namespace
