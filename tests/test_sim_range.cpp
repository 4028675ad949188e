// Range sensor (docs/model.md §3) against analytic ray distances.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "sim/simulator.hpp"
#include "sim_test_util.hpp"

namespace {

using namespace huauv;

constexpr double kInf = std::numeric_limits<double>::infinity();

using Cfg = test::CalmCfg;

double beam_angle(int i) { return (-135.0 + i * 270.0 / 19.0) * M_PI / 180.0; }

// Ray vs axis-aligned box (slab method): entry distance, or inf.
double ray_box(const Vector3& o, const Vector3& d, const Vector3& lo, const Vector3& hi) {
  double t0 = 0.0, t1 = kInf;
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0.0) {
      if (o[a] < lo[a] || o[a] > hi[a]) return kInf;
      continue;
    }
    double ta = (lo[a] - o[a]) / d[a], tb = (hi[a] - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return kInf;
  }
  return t0;
}

// Ray vs vertical cylinder (side and top cap) from outside.
double ray_cylinder(const Vector3& o, const Vector3& d, const Riser& r) {
  double best = kInf;
  const double ox = o.x() - r.x, oy = o.y() - r.y;
  const double a = d.x() * d.x() + d.y() * d.y();
  const double b = 2.0 * (ox * d.x() + oy * d.y());
  const double c = ox * ox + oy * oy - r.radius * r.radius;
  const double disc = b * b - 4 * a * c;
  if (a > 0 && disc >= 0) {
    const double t = (-b - std::sqrt(disc)) / (2 * a);
    const double z = o.z() + t * d.z();
    if (t >= 0 && z >= r.z_min && z <= r.z_max) best = t;
  }
  if (d.z() != 0.0) {
    const double t = (r.z_max - o.z()) / d.z();
    const Vector3 p = o + t * d;
    if (t >= 0 && std::hypot(p.x() - r.x, p.y() - r.y) <= r.radius) best = std::min(best, t);
  }
  return best;
}

// Analytic distance along a ray in the tank of `sc` (walls, floor, risers).
double analytic(const Scenario& sc, const Vector3& o, const Vector3& d) {
  const double hw = sc.tank_half_width, th = sc.wall_thickness, L = hw + th;
  const double z0 = sc.wall_z_min, z1 = sc.wall_z_max;
  double t = kInf;
  t = std::min(t, ray_box(o, d, {hw, -L, z0}, {hw + th, L, z1}));
  t = std::min(t, ray_box(o, d, {-hw - th, -L, z0}, {-hw, L, z1}));
  t = std::min(t, ray_box(o, d, {-L, hw, z0}, {L, hw + th, z1}));
  t = std::min(t, ray_box(o, d, {-L, -hw - th, z0}, {L, -hw, z1}));
  t = std::min(t, ray_box(o, d, {-L, -L, z0}, {L, L, sc.floor_z}));
  for (const Riser& r : sc.risers) t = std::min(t, ray_cylinder(o, d, r));
  return t;
}

double expected_reading(const Scenario& sc, const SensorParams& sp, const VehicleState& s, int i) {
  const Eigen::Matrix3d R = s.orientation.toRotationMatrix();
  const Vector3 o = s.position + R * Vector3(0, 0, sp.mount_height);
  const Vector3 d = R * Vector3(std::cos(beam_angle(i)), std::sin(beam_angle(i)), 0.0);
  const double t = analytic(sc, o, d);
  if (t > sp.range_max) return sp.no_return;
  if (t < sp.range_min) return 0.0;
  return t;
}

void expect_all_beams(const Cfg& c, Simulator& sim, double tol = 1e-9) {
  const RangeScan scan = sim.range_scan();
  ASSERT_EQ(scan.count, 20);
  for (int i = 0; i < 20; ++i)
    EXPECT_NEAR(scan.range[i], expected_reading(c.scenario, c.sensor, sim.state(), i), tol) << "beam " << i;
}

// Tilt the body by differential thrust for `steps` physics steps (front/back for pitch,
// left/right for roll); the resulting pose is read back from the state.
void tilt(Simulator& sim, double pitch_cmd, double roll_cmd, int steps) {
  const double h = sim.hover_rotor_speed();
  // Rotors: 0 (+x,-y), 1 (-x,+y), 2 (+x,+y), 3 (-x,-y).
  const Vector4 cmd(h - pitch_cmd + roll_cmd, h + pitch_cmd - roll_cmd, h - pitch_cmd - roll_cmd,
                    h + pitch_cmd + roll_cmd);
  for (int k = 0; k < steps; ++k) sim.step(cmd);
}

TEST(SimRange, BeamGeometry) {
  EXPECT_NEAR(beam_angle(0), -135.0 * M_PI / 180.0, 1e-15);
  EXPECT_NEAR(beam_angle(19), 135.0 * M_PI / 180.0, 1e-15);
}

TEST(SimRange, LevelBeamTowardWall) {
  Cfg c;
  Simulator sim = c.make();
  // Yaw so that beam 9 points along world +x; the mount offset is vertical, so the range is
  // 4.9 - x exactly.
  sim.reset(Vector3(1.0, 0.5, 2.0), -beam_angle(9), 1);
  RangeScan s = sim.range_scan();
  EXPECT_NEAR(s.range[9], 3.9, 1e-9);
  // Beam 10 is 270/19 deg further left: 3.9 / cos(14.21 deg).
  EXPECT_NEAR(s.range[10], 3.9 / std::cos(270.0 / 19.0 * M_PI / 180.0), 1e-9);
  // Beam 0 hits the -y wall: (0.5 + 4.9) / sin(127.9 deg).
  const double a0 = beam_angle(0) - beam_angle(9);
  EXPECT_NEAR(s.range[0], (0.5 + 4.9) / -std::sin(a0), 1e-9);
  expect_all_beams(c, sim);
  // Yaw 0 at the origin: beams at +-(135 - k 270/19) deg, symmetric.
  sim.reset(Vector3(0, 0, 2.5), 0.0, 1);
  s = sim.range_scan();
  for (int i = 0; i < 10; ++i) EXPECT_NEAR(s.range[i], s.range[19 - i], 1e-9);
  EXPECT_NEAR(s.range[9], 4.9 / std::cos(beam_angle(9)), 1e-9);
  EXPECT_NEAR(s.range[0], 4.9 / std::cos(M_PI / 4), 1e-9);
  expect_all_beams(c, sim);
  // The closest wall is met by beams 3 and 16, 2.37 deg off the +-y axis.
  EXPECT_NEAR(s.min(), 4.9 / std::cos(beam_angle(3) + M_PI / 2), 1e-9);
}

TEST(SimRange, PitchedBeamHitsFloor) {
  Cfg c;
  Simulator sim = c.make();
  sim.reset(Vector3(0.0, 0.0, 0.3), 0.0, 1);
  tilt(sim, 60.0, 0.0, 30);  // nose down
  const VehicleState& st = sim.state();
  const Eigen::Matrix3d R = st.orientation.toRotationMatrix();
  const double pitch = std::asin(-R(2, 0));
  ASSERT_GT(pitch, 0.25) << "tilt produced too little pitch";
  // Beams 9 and 10 (forward) descend: distance to the floor h / sin(depression angle).
  for (int i : {9, 10}) {
    const Vector3 o = st.position + R * Vector3(0, 0, 0.05);
    const Vector3 d = R * Vector3(std::cos(beam_angle(i)), std::sin(beam_angle(i)), 0.0);
    const double floor_t = (o.z() + 1.4) / std::sin(std::asin(-d.z()));
    ASSERT_LT(o.x() + floor_t * d.x(), 4.9);  // hits the floor before the far wall
    EXPECT_NEAR(sim.range_scan().range[i], floor_t, 1e-9);
  }
  expect_all_beams(c, sim);
}

TEST(SimRange, RolledBody) {
  Cfg c;
  Simulator sim = c.make();
  sim.reset(Vector3(0.5, 0.0, 0.5), 0.3, 1);
  tilt(sim, 10.0, 30.0, 30);
  const Eigen::Matrix3d R = sim.state().orientation.toRotationMatrix();
  ASSERT_GT(std::abs(std::atan2(R(2, 1), R(2, 2))), 0.2);
  expect_all_beams(c, sim);
}

TEST(SimRange, BeamOverWallTopMisses) {
  Cfg c;
  Simulator sim = c.make();
  sim.reset(Vector3(3.0, 0.0, 5.0), -beam_angle(9), 1);
  tilt(sim, -60.0, 0.0, 30);  // nose up
  const Eigen::Matrix3d R = sim.state().orientation.toRotationMatrix();
  ASSERT_LT(std::asin(-R(2, 0)), -0.25);
  const RangeScan s = sim.range_scan();
  EXPECT_EQ(s.range[9], 20.0);
  EXPECT_EQ(s.range[10], 20.0);
  expect_all_beams(c, sim);
}

TEST(SimRange, BeyondRangeMaxReadsNoReturn) {
  Cfg c;
  Simulator sim = c.make();
  // From (-4, -4) along 45 deg: the corner (4.9, 4.9) is 8.9 sqrt(2) = 12.6 m away.
  sim.reset(Vector3(-4.0, -4.0, 2.0), M_PI / 4 - beam_angle(9), 1);
  RangeScan s = sim.range_scan();
  EXPECT_EQ(s.range[9], 20.0);
  expect_all_beams(c, sim);
  // Shorter sensor range.
  c.sensor.range_max = 3.0;
  Simulator sim2 = c.make();
  sim2.reset(Vector3(1.0, 0.0, 2.0), -beam_angle(9), 1);  // wall at 3.9 > 3
  s = sim2.range_scan();
  EXPECT_EQ(s.range[9], 20.0);
  expect_all_beams(c, sim2);
}

TEST(SimRange, RiserAtAxisDistanceMinusRadius) {
  Cfg c;
  c.scenario = scenario_env2();
  Simulator sim = c.make();
  sim.reset(Vector3(0.0, 0.0, 2.0), M_PI / 4 - beam_angle(9), 1);  // beam 9 toward (2, 2)
  RangeScan s = sim.range_scan();
  EXPECT_NEAR(s.range[9], 2.0 * std::sqrt(2.0) - 0.6, 1e-9);
  expect_all_beams(c, sim);
  // Off-axis beams tangent-ish to the risers, from the env-2 test start under water.
  sim.reset(Vector3(3.6, -2.4, -1.0), 0.7, 1);
  expect_all_beams(c, sim);
  sim.reset(Vector3(0.0, 0.0, 2.5), 0.0, 1);
  expect_all_beams(c, sim);
  for (double yaw = -3.0; yaw < 3.2; yaw += 0.37) {
    sim.reset(Vector3(-0.3, 0.8, 1.0), yaw, 1);
    expect_all_beams(c, sim);
  }
}

TEST(SimRange, CloserThanMinimumReadsZero) {
  Cfg c;
  Simulator sim = c.make();
  sim.reset(Vector3(4.6, 0.0, 2.0), -beam_angle(9), 1);  // wall 0.3 m ahead
  RangeScan s = sim.range_scan();
  EXPECT_EQ(s.range[9], 0.0);
  EXPECT_EQ(s.min(), 0.0);
  sim.reset(Vector3(4.35, 0.0, 2.0), -beam_angle(9), 1);  // 0.55 m: read as is
  EXPECT_NEAR(sim.range_scan().range[9], 0.55, 1e-9);
}

TEST(SimRange, NoiseAndPerMediumRange) {
  Cfg c;
  c.sensor.noise_std_air = 0.1;
  Simulator sim = c.make();
  Cfg clean;
  Simulator ref = clean.make();
  double sum = 0, sum2 = 0;
  int n = 0;
  for (int k = 0; k < 200; ++k) {
    sim.reset(Vector3(0, 0, 2.5), 0.01 * k, 7 + k);
    ref.reset(Vector3(0, 0, 2.5), 0.01 * k, 7 + k);
    const RangeScan a = sim.range_scan(), b = ref.range_scan();
    for (int i = 0; i < 20; ++i) {
      const double e = a.range[i] - b.range[i];
      sum += e;
      sum2 += e * e;
      ++n;
    }
  }
  // 4000 draws: the sample std has relative s.e. 1/sqrt(2n) = 1.1 %; the mean s.e. 0.0016.
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.1, 0.006);
  EXPECT_NEAR(sum / n, 0.0, 0.0064);
  // Water: shorter sonar range, no noise configured.
  Cfg w;
  w.sensor.range_max_water = 2.0;
  Simulator sw = w.make();
  sw.reset(Vector3(3.6, -2.4, -1.0), 0.0, 1);
  const RangeScan s = sw.range_scan();
  w.sensor.range_max = 2.0;  // the analytic model with the water range
  for (int i = 0; i < 20; ++i)
    EXPECT_NEAR(s.range[i], expected_reading(w.scenario, w.sensor, sw.state(), i), 1e-9);
}

}  // namespace
