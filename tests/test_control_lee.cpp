// Pure Lee controller tests (docs/model.md §4): no simulator object code needed.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>

#include "control/lee_controller.hpp"

namespace huauv {
namespace {

constexpr double kPi = 3.14159265358979323846;

VehicleState hover_state(const Vector3& p = Vector3(0.0, 0.0, 2.5), double yaw = 0.0) {
  VehicleState s;
  s.position = p;
  s.orientation = Quaternion(Eigen::AngleAxisd(yaw, Vector3::UnitZ()));
  return s;
}

Vector3 inertia_vec(const VehicleParams& v) {
  return Vector3(v.inertia[0], v.inertia[1], v.inertia[2]);
}

TEST(LeeController, HoverGivesEqualRotorSpeeds) {
  const LeeParams lee;
  const VehicleParams veh;
  const LeeController ctrl(lee, veh);
  const Vector3 p(0.3, -1.2, 2.5);
  const Vector4 w = ctrl.rotor_speeds(hover_state(p), position_reference(p));
  // sqrt(m_ctrl g / (4 k_f)) with m_ctrl = 2.07675, g = 9.81, k_f = 8.54858e-6.
  const double expected = std::sqrt(2.07675 * 9.81 / (4.0 * 8.54858e-6));
  EXPECT_NEAR(expected, 771.9, 0.05);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(w[i], expected, 1e-9 * expected) << "rotor " << i;
  std::printf("hover rotor speed %.6f rad/s\n", w[0]);
}

TEST(LeeController, HoverIsYawIndependent) {
  const LeeController ctrl(LeeParams{}, VehicleParams{});
  const double expected = std::sqrt(2.07675 * 9.81 / (4.0 * 8.54858e-6));
  for (double yaw : {0.5, -2.0, 3.0}) {
    LeeReference ref = position_reference(Vector3(0, 0, 2.5));
    ref.yaw = yaw;
    const Vector4 w = ctrl.rotor_speeds(hover_state(Vector3(0, 0, 2.5), yaw), ref);
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(w[i], expected, 1e-9 * expected);
  }
}

TEST(LeeController, AllocationMatrixMatchesRotorSLayout) {
  const VehicleParams veh;
  const LeeController ctrl(LeeParams{}, veh);
  const Eigen::Matrix4d& A = ctrl.allocation();
  const double kf = veh.force_constant, km = veh.moment_constant;
  for (int i = 0; i < 4; ++i) {
    const auto& r = veh.rotors[static_cast<std::size_t>(i)];
    // RotorS: sin(angle)*arm*kf = y kf; -cos(angle)*arm*kf = -x kf.
    const double angle = std::atan2(r.position[1], r.position[0]);
    const double arm = std::hypot(r.position[0], r.position[1]);
    EXPECT_NEAR(arm, 0.278954, 1e-6);
    EXPECT_NEAR(A(0, i), std::sin(angle) * arm * kf, 1e-18);
    EXPECT_NEAR(A(1, i), -std::cos(angle) * arm * kf, 1e-18);
    EXPECT_DOUBLE_EQ(A(2, i), -r.direction * kf * km);
    EXPECT_DOUBLE_EQ(A(3, i), kf);
  }
}

TEST(LeeController, AllocationReproducesDemand) {
  const VehicleParams veh;
  const LeeController ctrl(LeeParams{}, veh);
  const Eigen::Matrix4d& A = ctrl.allocation();
  const Eigen::Matrix4d& M = ctrl.accel_to_rotor_speed_sq();
  const Vector3 J = inertia_vec(veh);
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> omega(300.0, 1500.0);
  for (int trial = 0; trial < 20; ++trial) {
    // A feasible demand: the wrench produced by random positive rotor speeds.
    Vector4 w_sq;
    for (int i = 0; i < 4; ++i) w_sq[i] = std::pow(omega(rng), 2);
    const Vector4 wrench = A * w_sq;  // [tau; T]
    Vector4 demand;
    demand << wrench.head<3>().cwiseQuotient(J), wrench[3];  // [alpha; T]
    const Vector4 w_sq_solved = M * demand;
    Vector4 target;
    target << J.cwiseProduct(demand.head<3>()), demand[3];
    const Vector4 reproduced = A * w_sq_solved;
    for (int k = 0; k < 4; ++k) {
      EXPECT_NEAR(reproduced[k], target[k], 1e-9 * (std::abs(target[k]) + 1e-3));
    }
    // A is 4x4 invertible: the pseudo-inverse is the inverse, so w^2 is recovered exactly.
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(w_sq_solved[i], w_sq[i], 1e-7 * w_sq[i]);
  }
}

// Independent re-derivation of docs/model.md §4 for a generic state, then check that A w^2 of the
// controller's (unclamped) output equals [J alpha; T].
TEST(LeeController, FullPipelineMatchesSpecFormulas) {
  const LeeParams lee;
  const VehicleParams veh;
  const LeeController ctrl(lee, veh);
  VehicleState s;
  s.position = Vector3(0.1, -0.05, 2.45);
  s.orientation = Quaternion(Eigen::AngleAxisd(0.3, Vector3::UnitZ()) *
                             Eigen::AngleAxisd(0.04, Vector3::UnitY()) *
                             Eigen::AngleAxisd(-0.03, Vector3::UnitX()));
  s.linear_velocity = Vector3(0.05, 0.02, -0.03);
  s.angular_velocity = Vector3(0.1, -0.05, 0.08);
  LeeReference ref;
  ref.position = Vector3(0.0, 0.0, 2.5);
  ref.velocity = Vector3(0.1, 0.0, 0.05);
  ref.acceleration = Vector3(0.02, -0.01, 0.0);
  ref.yaw = 0.25;
  ref.yaw_rate = 0.15;

  const double m = 2.07675, g = 9.81;
  const Vector3 kp(4, 4, 6), kv(4.7, 4.7, 4.7), kR(2, 2.3, 0.15), kw(0.4, 0.52, 0.18);
  const Vector3 J = inertia_vec(veh);
  const Vector3 a = (kp.cwiseProduct(s.position - ref.position) +
                     kv.cwiseProduct(s.linear_velocity - ref.velocity)) / m -
                    g * Vector3::UnitZ() - ref.acceleration;
  const Eigen::Matrix3d R = s.orientation.toRotationMatrix();
  const double T = -m * a.dot(R * Vector3::UnitZ());
  const Vector3 b3 = -a / a.norm();
  const Vector3 b1(std::cos(ref.yaw), std::sin(ref.yaw), 0);
  const Vector3 b2 = b3.cross(b1).normalized();
  Eigen::Matrix3d Rd;
  Rd << b2.cross(b3), b2, b3;
  const Eigen::Matrix3d S = 0.5 * (Rd.transpose() * R - R.transpose() * Rd);
  const Vector3 eR(S(2, 1), S(0, 2), S(1, 0));
  const Vector3 ew = s.angular_velocity - Rd.transpose() * R * Vector3(0, 0, ref.yaw_rate);
  const Vector3 alpha = -kR.cwiseQuotient(J).cwiseProduct(eR) - kw.cwiseQuotient(J).cwiseProduct(ew);

  const Vector4 w = ctrl.rotor_speeds(s, ref);
  for (int i = 0; i < 4; ++i) {
    ASSERT_GT(w[i], 0.0);
    ASSERT_LT(w[i], veh.max_rotor_speed);
  }
  const Vector4 wrench = ctrl.allocation() * w.cwiseAbs2();
  EXPECT_NEAR(wrench[3], T, 1e-9 * T);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(wrench[k], J[k] * alpha[k], 1e-9 * (std::abs(J[k] * alpha[k]) + 1e-6)) << k;
  }
}

TEST(LeeController, PositiveXErrorTiltsThrustTowardMinusX) {
  const LeeController ctrl(LeeParams{}, VehicleParams{});
  // Vehicle 0.5 m ahead of the reference along +x, level, at rest.
  const VehicleState s = hover_state(Vector3(0.5, 0.0, 2.5));
  const LeeReference ref = position_reference(Vector3(0.0, 0.0, 2.5));
  // a = (kp e_p)/m - g e3 = (4*0.5/m, 0, -g); b3d = -a/|a| has negative x.
  const Vector3 a(4.0 * 0.5 / 2.07675, 0.0, -9.81);
  const Vector3 b3d = -a / a.norm();
  EXPECT_LT(b3d.x(), 0.0);
  // Turning +z toward -x is a negative rotation about +y: the controller must demand a
  // negative pitch torque, i.e. the front rotors (x > 0: rotors 0, 2) faster than the rear.
  const Vector4 w = ctrl.rotor_speeds(s, ref);
  const Vector4 tau = ctrl.allocation() * w.cwiseAbs2();
  EXPECT_LT(tau[1], 0.0);
  EXPECT_NEAR(tau[0], 0.0, 1e-12);
  EXPECT_NEAR(tau[2], 0.0, 1e-12);
  EXPECT_GT(w[0], w[1]);
  EXPECT_GT(w[2], w[3]);
  EXPECT_NEAR(w[0], w[2], 1e-9);
  EXPECT_NEAR(w[1], w[3], 1e-9);
  // Level body: T = -m a . e3 = m g, independent of the x error.
  EXPECT_NEAR(tau[3], 2.07675 * 9.81, 1e-9);
}

TEST(LeeController, PositiveYawRateRaisesClockwisePair) {
  const VehicleParams veh;
  const LeeController ctrl(LeeParams{}, veh);
  LeeReference ref = position_reference(Vector3(0, 0, 2.5));
  ref.yaw_rate = 0.2;
  const Vector4 w = ctrl.rotor_speeds(hover_state(), ref);
  // e_w,z = -0.2 -> alpha_z = +(k_w,z/J_z) 0.2 > 0. The yaw torque of rotor i is
  // -dir_i k_m k_f w_i^2, so positive yaw torque needs the cw (dir = -1) rotors 2, 3 faster.
  ASSERT_EQ(veh.rotors[2].direction, -1);
  ASSERT_EQ(veh.rotors[3].direction, -1);
  ASSERT_EQ(veh.rotors[0].direction, +1);
  EXPECT_GT(w[2], w[0]);
  EXPECT_GT(w[3], w[1]);
  EXPECT_NEAR(w[0], w[1], 1e-9);
  EXPECT_NEAR(w[2], w[3], 1e-9);
  const Vector4 tau = ctrl.allocation() * w.cwiseAbs2();
  EXPECT_NEAR(tau[2], 0.18 * 0.2, 1e-12);  // J_z alpha_z = k_w,z * 0.2
  // Negative rate: the ccw pair speeds up.
  ref.yaw_rate = -0.2;
  const Vector4 w2 = ctrl.rotor_speeds(hover_state(), ref);
  EXPECT_GT(w2[0], w2[2]);
  EXPECT_GT(w2[1], w2[3]);
}

TEST(LeeController, OutputClampedToZeroAndMax) {
  const VehicleParams veh;
  const LeeController ctrl(LeeParams{}, veh);
  // Huge upward demand: every rotor saturates at w_max.
  const Vector4 up = ctrl.rotor_speeds(hover_state(Vector3(0, 0, 0)),
                                       position_reference(Vector3(0, 0, 100)));
  for (int i = 0; i < 4; ++i) EXPECT_DOUBLE_EQ(up[i], veh.max_rotor_speed);
  // Huge roll-rate error with a light thrust: some w^2 < 0 clamp to 0, never NaN.
  VehicleState s = hover_state();
  s.angular_velocity = Vector3(50.0, 0.0, 0.0);
  s.linear_velocity = Vector3(0.0, 0.0, 3.0);
  const Vector4 w = ctrl.rotor_speeds(s, position_reference(Vector3(0, 0, 2.5)));
  bool any_zero = false;
  for (int i = 0; i < 4; ++i) {
    EXPECT_TRUE(std::isfinite(w[i]));
    EXPECT_GE(w[i], 0.0);
    EXPECT_LE(w[i], veh.max_rotor_speed);
    any_zero = any_zero || w[i] == 0.0;
  }
  EXPECT_TRUE(any_zero);
}

TEST(VelocityCommandReference, ExactMappingYawedState) {
  const TaskParams task;
  VehicleState s;
  s.position = Vector3(1.0, -2.0, 0.7);
  const double yaw = 0.7;
  // Small roll/pitch too: the yaw used is the ZYX yaw of the orientation.
  s.orientation = Quaternion(Eigen::AngleAxisd(yaw, Vector3::UnitZ()) *
                             Eigen::AngleAxisd(0.1, Vector3::UnitY()) *
                             Eigen::AngleAxisd(-0.05, Vector3::UnitX()));
  s.linear_velocity = Vector3(0.3, 0.1, -0.2);

  struct Case {
    Vector3 action;
    double v, vz, delta;
  };
  const Case cases[] = {
      {{0.5, -0.4, 0.8}, 1.5 / 2 * 0.25, -0.1, 0.2},
      {{-1.0, 0.0, 0.0}, 0.0, 0.0, 0.0},
      {{1.0, 1.0, -1.0}, 0.25, 0.25, -0.25},
      {{0.0, -1.0, 0.5}, 0.125, -0.25, 0.125},
      // Clamping to [-1, 1]
      {{2.0, -3.0, 1.5}, 0.25, -0.25, 0.25},
      {{-7.0, 4.0, -9.0}, 0.0, 0.25, -0.25},
  };
  for (const Case& c : cases) {
    const LeeReference r = velocity_command_reference(c.action, s, task);
    EXPECT_NEAR(r.velocity.x(), c.v * std::cos(yaw + c.delta), 1e-12);
    EXPECT_NEAR(r.velocity.y(), c.v * std::sin(yaw + c.delta), 1e-12);
    EXPECT_NEAR(r.velocity.z(), c.vz, 1e-12);
    EXPECT_NEAR(r.yaw_rate, c.delta, 1e-12);
    EXPECT_NEAR(r.yaw, yaw, 1e-12);
    EXPECT_EQ(r.position, s.position);
    EXPECT_EQ(r.acceleration, Vector3::Zero());
  }
}

TEST(VelocityCommandReference, YawWrapsAroundPi) {
  VehicleState s;
  s.orientation = Quaternion(Eigen::AngleAxisd(3.0, Vector3::UnitZ()));
  const LeeReference r = velocity_command_reference(Vector3(1.0, 0.0, 1.0), s, TaskParams{});
  EXPECT_NEAR(r.yaw, 3.0, 1e-12);
  EXPECT_NEAR(r.velocity.x(), 0.25 * std::cos(3.25), 1e-12);
  EXPECT_NEAR(r.velocity.y(), 0.25 * std::sin(3.25), 1e-12);
  s.orientation = Quaternion(Eigen::AngleAxisd(-kPi + 0.1, Vector3::UnitZ()));
  EXPECT_NEAR(velocity_command_reference(Vector3::Zero(), s, TaskParams{}).yaw, -kPi + 0.1, 1e-12);
}

TEST(VelocityCommandReference, ZeroActionErrorsGiveHoverAtCurrentPose) {
  // Action (-1, 0, 0): zero velocity reference, reference at the current pose -> a level,
  // resting vehicle gets exactly the hover command.
  const LeeController ctrl(LeeParams{}, VehicleParams{});
  const VehicleState s = hover_state(Vector3(0.4, 0.2, -0.7), 1.1);
  const LeeReference r = velocity_command_reference(Vector3(-1, 0, 0), s, TaskParams{});
  const Vector4 w = ctrl.rotor_speeds(s, r);
  const double expected = std::sqrt(2.07675 * 9.81 / (4.0 * 8.54858e-6));
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(w[i], expected, 1e-9 * expected);
}

TEST(PositionReference, TargetAtRestYawZero) {
  const LeeReference r = position_reference(Vector3(2.0, 3.0, -1.0));
  EXPECT_EQ(r.position, Vector3(2.0, 3.0, -1.0));
  EXPECT_EQ(r.velocity, Vector3::Zero());
  EXPECT_EQ(r.acceleration, Vector3::Zero());
  EXPECT_EQ(r.yaw, 0.0);
  EXPECT_EQ(r.yaw_rate, 0.0);
}

TEST(TrajectoryReference, ConstantSpeedAlongTheSegmentThenAtTarget) {
  const Vector3 a(1.0, 1.0, 2.0), b(4.0, 5.0, 2.0);  // length 5 along (0.6, 0.8, 0)
  const LeeReference r = trajectory_reference(a, b, 0.5, 2.0);
  EXPECT_NEAR((r.position - Vector3(1.6, 1.8, 2.0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((r.velocity - Vector3(0.3, 0.4, 0.0)).norm(), 0.0, 1e-15);
  EXPECT_EQ(r.acceleration, Vector3::Zero());
  EXPECT_EQ(r.yaw, 0.0);
  EXPECT_EQ(r.yaw_rate, 0.0);
  EXPECT_EQ(trajectory_reference(a, b, 0.5, 0.0).position, a);
  // From arrival (t = 5 / 0.5 = 10 s) on, and for speed 0, it is the docs/model.md §4 step reference.
  for (const LeeReference& q : {trajectory_reference(a, b, 0.5, 10.0), trajectory_reference(a, b, 0.5, 50.0),
                                trajectory_reference(a, b, 0.0, 1.0), trajectory_reference(b, b, 0.5, 1.0)}) {
    EXPECT_EQ(q.position, b);
    EXPECT_EQ(q.velocity, Vector3::Zero());
  }
}

TEST(LeeController, RotorSpeedsTiming) {
  const LeeController ctrl(LeeParams{}, VehicleParams{});
  VehicleState s = hover_state(Vector3(0.1, 0.0, 2.4), 0.2);
  s.angular_velocity = Vector3(0.01, -0.02, 0.03);
  const LeeReference ref = position_reference(Vector3(1.0, 0.0, 2.5));
  const int n = 2000000;
  double sink = 0.0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < n; ++i) {
    s.position.x() = 1e-7 * i;
    sink += ctrl.rotor_speeds(s, ref)[0];
  }
  const auto t1 = std::chrono::steady_clock::now();
  const double ns = std::chrono::duration<double, std::nano>(t1 - t0).count() / n;
  std::printf("rotor_speeds: %.1f ns/call (checksum %.3f)\n", ns, sink / n);
  EXPECT_GT(sink, 0.0);
}

}  // namespace
}  // namespace huauv
