// Closed-loop Lee controller + simulator tests (docs/model.md §2 "the effect that shapes the paper's
// timings", docs/model.md §4). Physics and control both at 100 Hz, controller called every step.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "control/lee_controller.hpp"
#include "sim/simulator.hpp"

namespace huauv {
namespace {

constexpr double kDt = 0.01;
constexpr double kG = 9.81;
const double kMassMismatch = VehicleParams{}.mass - LeeParams{}.mass;  // 2.079 - 2.07675 kg

struct Rig {
  explicit Rig(const MediumParams& medium = MediumParams{})
      : sim(scenario_env1(), SimParams{.physics_dt = kDt, .control_dt = kDt, .gravity = kG},
            VehicleParams{}, medium, WindParams{.enabled = false}, CurrentParams{},
            SensorParams{}),
        lee(LeeParams{}, VehicleParams{}) {}
  Simulator sim;
  LeeController lee;
};

// Peak overshoot (fraction of the step) of the linearised x loop of docs/model.md §4:
//   (m + m_A) x'' = m g theta - d x',  J_y theta'' = -k_R (theta - theta_d) - k_w theta',
//   theta_d = -(k_p (x - x_ref) + k_v x') / (m_ctrl g),
// with the motors as a first-order lag tau_m on the tilt and one control period of delay.
// attitude = false gives the ideal 2nd-order loop (theta = theta_d).
double predicted_overshoot(double m, double m_added, double j_y, double drag, bool attitude) {
  const LeeParams lee;
  const double kp = lee.position_gain[0], kv = lee.velocity_gain[0];
  const double kR = lee.attitude_gain[1], kw = lee.angular_rate_gain[1];
  const double tau_m = 0.5 * (0.0125 + 0.025);
  const double h = 1e-4;
  const int delay = static_cast<int>(kDt / h);
  std::vector<double> cmd_hist(static_cast<std::size_t>(delay) + 1, 0.0);
  double x = 0.0, v = 0.0, th = 0.0, w = 0.0, th_eff = 0.0, peak = 0.0;
  for (int i = 0; i < static_cast<int>(20.0 / h); ++i) {
    const double thd = -(kp * (x - 1.0) + kv * v) / (lee.mass * kG);
    if (attitude) {
      const double torque = -kR * (th - thd) - kw * w;  // desired torque
      cmd_hist[static_cast<std::size_t>(i % (delay + 1))] = torque;
      const double delayed = cmd_hist[static_cast<std::size_t>((i + 1) % (delay + 1))];
      th_eff += (delayed - th_eff) * h / tau_m;  // motor lag on the torque
      w += th_eff / j_y * h;
      th += w * h;
    } else {
      th = thd;
    }
    v += (m * kG * th - drag * v) / (m + m_added) * h;
    x += v * h;
    peak = std::max(peak, x);
  }
  return peak - 1.0;
}

// ---------------------------------------------------------------------------------------
TEST(ClosedLoop, HoverHoldsAltitude) {
  Rig rig;
  const Vector3 start(0.0, 0.0, 2.5);
  rig.sim.reset(start, 0.0, 1);
  const LeeReference ref = position_reference(start);
  double max_err = 0.0, max_xy = 0.0;
  for (int k = 0; k < 1000; ++k) {  // 10 s
    rig.sim.step(rig.lee.rotor_speeds(rig.sim.state(), ref));
    const VehicleState& s = rig.sim.state();
    max_err = std::max(max_err, std::abs(s.position.z() - 2.5));
    max_xy = std::max(max_xy, s.position.head<2>().norm());
  }
  const double z = rig.sim.state().position.z();
  // The controller model is 2.25 g lighter than the body: steady sag dm g / k_pz.
  const double sag = kMassMismatch * kG / LeeParams{}.position_gain[2];
  std::printf("hover: final z - 2.5 = %.6f m (predicted %.6f), max |z - 2.5| = %.6f m\n",
              z - 2.5, -sag, max_err);
  EXPECT_NEAR(sag, 0.00368, 1e-5);
  EXPECT_LT(max_err, 0.037);  // loose bound of the brief (0.0225 * 9.81 / 6)
  EXPECT_LT(max_err, 2.0 * sag);
  EXPECT_NEAR(z - 2.5, -sag, 0.15 * sag);
  EXPECT_LT(max_xy, 1e-6);
  EXPECT_LT(rig.sim.state().linear_velocity.norm(), 1e-4);
  EXPECT_FALSE(rig.sim.contact());
}

// ---------------------------------------------------------------------------------------
struct StepResult {
  double overshoot = 0.0;     // fraction of the 1 m step
  double settle_time = 0.0;   // last time |x - 1| >= 2 cm
  double final_error = 0.0;
  double max_z_dev = 0.0;
  double max_tilt = 0.0;
};

StepResult position_step(const MediumParams& medium) {
  Rig rig(medium);
  rig.sim.reset(Vector3(0.0, 0.0, 2.5), 0.0, 1);
  const LeeReference ref = position_reference(Vector3(1.0, 0.0, 2.5));
  StepResult r;
  for (int k = 0; k < 1500; ++k) {  // 15 s
    rig.sim.step(rig.lee.rotor_speeds(rig.sim.state(), ref));
    const VehicleState& s = rig.sim.state();
    r.overshoot = std::max(r.overshoot, s.position.x() - 1.0);
    if (std::abs(s.position.x() - 1.0) >= 0.02) r.settle_time = s.time;
    r.max_z_dev = std::max(r.max_z_dev, std::abs(s.position.z() - 2.5));
    const Vector3 b3 = s.orientation * Vector3::UnitZ();
    r.max_tilt = std::max(r.max_tilt, std::acos(std::clamp(b3.z(), -1.0, 1.0)));
  }
  r.final_error = (rig.sim.state().position - Vector3(1.0, 0.0, 2.5)).norm();
  EXPECT_FALSE(rig.sim.contact());
  return r;
}

// Physical medium: no hydrodynamics in air, so the x loop is m x'' = -k_p e - k_v x' through
// the attitude loop. Ideal 2nd order: zeta = 4.7 / (2 sqrt(4 * 2.07675)) = 0.815, overshoot
// exp(-zeta pi / sqrt(1 - zeta^2)) = 1.2 %. The step enters through k_p only (velocity ref 0),
// so there is no zero to add overshoot. The attitude loop (omega ~ 7 rad/s, zeta ~ 0.8), the
// motor lag and the 10 ms sample act to first order as a lag tau ~ 0.25 s, which turns
// m s^2 + k_v s + k_p into (m - tau k_v) s^2 + (k_v - tau k_p) s + k_p: damping *rises* (to
// ~0.94), and rotor drag (4 * 772 * 8.06e-5 = 0.25 N s/m) adds more. So 1.2 % is an upper
// estimate; the bound 3 % leaves margin for the 11 degree tilt (nonlinear thrust projection)
// and the discrete loop.
TEST(ClosedLoop, PositionStepInAirPhysicalMedium) {
  const double zeta = 4.7 / (2.0 * std::sqrt(4.0 * 2.07675));
  const double ideal = std::exp(-zeta * M_PI / std::sqrt(1.0 - zeta * zeta));
  EXPECT_NEAR(zeta, 0.815, 1e-3);
  EXPECT_NEAR(ideal, 0.012, 5e-4);
  const VehicleParams veh;
  const double drag = 4.0 * 771.88 * veh.rotor_drag_coefficient;
  const double pred = predicted_overshoot(veh.mass, 0.0, veh.inertia[1], drag, true);
  const StepResult r = position_step(MediumParams{.profile = MediumProfile::physical});
  std::printf("step (physical): overshoot %.3f %% (ideal 2nd order %.3f %%, linear model with "
              "attitude+motor %.3f %%), settled (2 cm) at %.2f s, final error %.2e m, "
              "max |dz| %.4f m, max tilt %.2f deg\n",
              100 * r.overshoot, 100 * ideal, 100 * pred, r.settle_time, r.final_error,
              r.max_z_dev, r.max_tilt * 180 / M_PI);
  EXPECT_LT(r.overshoot, 0.03);
  // 2 % settling of the ideal loop: 4 / (zeta omega_n) = 3.5 s; allow 6 s.
  EXPECT_LT(r.settle_time, 6.0);
  EXPECT_LT(r.final_error, 0.01);
  EXPECT_LT(r.max_z_dev, 0.05);
}

// As-published medium: docs/model.md §2 says the original applied added mass in air too, so the body
// is ~2.079 + 1.93 kg heavier to accelerate: zeta = 4.7 / (2 sqrt(4 * 4.009)) = 0.59, ideal
// overshoot ~10 %, and the attitude lag (now with the added rotational inertia) no longer
// helps. The linear model of predicted_overshoot() gives the reference; allow +4 points for
// the filtered added-mass acceleration and the cross terms of the rotational block.
TEST(ClosedLoop, PositionStepInAirAsPublishedMedium) {
  const VehicleParams veh;
  const MediumParams med;
  const double drag = 4.0 * 771.88 * veh.rotor_drag_coefficient;
  const double m_a = med.added_mass_linear[0];
  const double ideal = predicted_overshoot(veh.mass, m_a, 0.0, drag, false);
  const double pred =
      predicted_overshoot(veh.mass, m_a, veh.inertia[1] + med.added_mass_rotational[4], drag, true);
  const StepResult r = position_step(med);
  std::printf("step (as_published): overshoot %.3f %% (ideal 2nd order with added mass %.3f %%, "
              "linear model %.3f %%), settled (2 cm) at %.2f s, final error %.2e m, "
              "max |dz| %.4f m, max tilt %.2f deg\n",
              100 * r.overshoot, 100 * ideal, 100 * pred, r.settle_time, r.final_error,
              r.max_z_dev, r.max_tilt * 180 / M_PI);
  EXPECT_LT(r.overshoot, pred + 0.04);
  EXPECT_LT(r.settle_time, 12.0);
  EXPECT_LT(r.final_error, 0.02);
  EXPECT_LT(r.max_z_dev, 0.1);
}

// ---------------------------------------------------------------------------------------
// docs/model.md §2: buoyancy F_b = rho V g = 1028 * 1e-4 * 9.81 = 1.0085 N against a velocity loop with
// gain 4.7 and no integrator. With the zero-position-error bridge the vertical balance is
//   F_b - dm g - k_v (v_z - v_ref) = 0  ->  v_z = v_ref + (F_b - dm g) / k_v
// (quadratic/linear damping, 0.05 N s/m, is a 1 % correction; in the as-published model its
// sign adds energy, so the settled value is (F_b - dm g) / (k_v - d_l - d_q |v|) = 0.2126).
struct DiveResult {
  double mean_vz = 0.0;
  double z_end = 0.0;
  double max_xy = 0.0;
};

DiveResult underwater_hold(double a1, double settle_s, double window_s, double z0 = -0.7) {
  Rig rig;  // as_published medium
  rig.sim.reset(Vector3(0.0, 0.0, z0), 0.0, 1);
  const TaskParams task;
  const Eigen::Vector3d action(-1.0, a1, 0.0);
  DiveResult r;
  double sum = 0.0;
  int n = 0;
  const int steps = static_cast<int>(std::lround((settle_s + window_s) / kDt));
  for (int k = 0; k < steps; ++k) {
    const VehicleState& s = rig.sim.state();
    rig.sim.step(rig.lee.rotor_speeds(s, velocity_command_reference(action, s, task)));
    const VehicleState& s2 = rig.sim.state();
    EXPECT_LT(s2.position.z(), -0.05) << "left full submersion at t = " << s2.time;
    EXPECT_GE(s2.submerged_fraction, 1.0 - 1e-12);
    if (s2.time > settle_s - 1e-9) {
      sum += s2.linear_velocity.z();
      ++n;
    }
    r.max_xy = std::max(r.max_xy, s2.position.head<2>().norm());
  }
  r.mean_vz = sum / n;
  r.z_end = rig.sim.state().position.z();
  EXPECT_FALSE(rig.sim.contact());
  return r;
}

double buoyancy_bias() {
  const MediumParams med;
  const double fb = med.fluid_density * med.volume * kG;
  return (fb - kMassMismatch * kG) / LeeParams{}.velocity_gain[2];
}

TEST(ClosedLoop, BuoyancyBiasUnderWater) {
  const double bias = buoyancy_bias();
  EXPECT_NEAR(bias, (1.0085 - 0.0221) / 4.7, 1e-3);  // 0.2099 m/s
  // Time constant (m + m_A) / k_v = 4.01 / 4.7 = 0.85 s: settled after 2.5 s, and it must
  // still be fully submerged at 3 s (z(3) ~ -0.7 + 0.21 (3 - 0.85) ~ -0.25).
  const DiveResult r = underwater_hold(0.0, 2.5, 0.5);
  std::printf("buoyancy bias: v_z = %.4f m/s (formula %.4f), z = %.3f m after 3 s\n",
              r.mean_vz, bias, r.z_end);
  EXPECT_GT(r.mean_vz, 0.18);
  EXPECT_LT(r.mean_vz, 0.24);
  EXPECT_NEAR(r.mean_vz, bias, 0.01);  // 2.5 s is ~3 time constants: ~3 % short
  EXPECT_LT(r.max_xy, 1e-6);
  // Fully settled: start near the floor (-1.25) and average over 5.5 .. 6 s (z ~ -0.3 then).
  const DiveResult deep = underwater_hold(0.0, 5.5, 0.5, -1.25);
  std::printf("buoyancy bias (settled, from z = -1.25): v_z = %.4f m/s, z = %.3f m after 6 s\n",
              deep.mean_vz, deep.z_end);
  EXPECT_NEAR(deep.mean_vz, bias, 0.004);
}

TEST(ClosedLoop, CommandedDescentSinksSlowly) {
  const TaskParams task;
  const double v_ref = -task.vz_max;  // a1 = -1 -> -0.25 m/s
  const double expected = v_ref + buoyancy_bias();  // ~ -0.040 m/s
  EXPECT_NEAR(expected, -0.040, 2e-3);
  const DiveResult r = underwater_hold(-1.0, 5.0, 3.0);
  std::printf("commanded descent -0.25 m/s: v_z = %.4f m/s (formula %.4f), z = %.3f m after 8 s\n",
              r.mean_vz, expected, r.z_end);
  EXPECT_LT(r.mean_vz, -0.02);
  EXPECT_GT(r.mean_vz, -0.06);
  EXPECT_NEAR(r.mean_vz, expected, 0.01);
  EXPECT_LT(r.z_end, -0.7);
}

}  // namespace
}  // namespace huauv
