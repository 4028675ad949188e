// Lee geometric tracking controller, RotorS LeePositionController form (docs/model.md §4).
#include "control/lee_controller.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace huauv {
namespace {

Vector3 to_vec(const Vec3d& v) { return Vector3(v[0], v[1], v[2]); }

// ZYX yaw of a body->world quaternion (same convention as VehicleState::yaw()). Computed here
// so the control library does not depend on lib/sim object code for this one helper.
double quaternion_yaw(const Quaternion& q) {
  return std::atan2(2.0 * (q.w() * q.z() + q.x() * q.y()),
                    1.0 - 2.0 * (q.y() * q.y() + q.z() * q.z()));
}

}  // namespace

LeeController::LeeController(const LeeParams& lee, const VehicleParams& vehicle)
    : lee_(lee), vehicle_(vehicle) {
  if (static_cast<int>(vehicle.rotors.size()) != kNumRotors) {
    throw std::invalid_argument("LeeController: exactly 4 rotors are supported");
  }
  if (!(lee.mass > 0.0)) throw std::invalid_argument("LeeController: mass must be > 0");
  const Vector3 inertia = to_vec(vehicle.inertia);
  if ((inertia.array() <= 0.0).any()) {
    throw std::invalid_argument("LeeController: inertia must be positive");
  }

  // RotorS calculateAllocationMatrix: column i =
  // [sin(angle) arm k_f, -cos(angle) arm k_f, -dir k_f k_m, k_f] = [y k_f, -x k_f, -dir k_f k_m, k_f].
  const double kf = vehicle.force_constant;
  const double km = vehicle.moment_constant;
  for (int i = 0; i < kNumRotors; ++i) {
    const Rotor& r = vehicle.rotors[static_cast<std::size_t>(i)];
    allocation_(0, i) = r.position[1] * kf;
    allocation_(1, i) = -r.position[0] * kf;
    allocation_(2, i) = -static_cast<double>(r.direction) * kf * km;
    allocation_(3, i) = kf;
  }

  // RotorS: A^+ = A^T (A A^T)^-1, then right-multiplied by diag(J, 1).
  const Eigen::Matrix4d aat = allocation_ * allocation_.transpose();
  if (std::abs(aat.determinant()) < 1e-300) {
    throw std::invalid_argument("LeeController: singular allocation matrix");
  }
  Eigen::Matrix4d inertia_thrust = Eigen::Matrix4d::Zero();
  inertia_thrust.diagonal() << inertia, 1.0;
  accel_to_omega_sq_ = allocation_.transpose() * aat.inverse() * inertia_thrust;

  normalized_attitude_gain_ = to_vec(lee.attitude_gain).cwiseQuotient(inertia);
  normalized_rate_gain_ = to_vec(lee.angular_rate_gain).cwiseQuotient(inertia);
}

Vector4 LeeController::rotor_speeds(const VehicleState& state, const LeeReference& ref) const {
  const Vector3 kp(lee_.position_gain[0], lee_.position_gain[1], lee_.position_gain[2]);
  const Vector3 kv(lee_.velocity_gain[0], lee_.velocity_gain[1], lee_.velocity_gain[2]);

  // Desired acceleration (world): a = (kp.e_p + kv.e_v)/m - g e3 - a_ref.
  const Vector3 e_p = state.position - ref.position;
  const Vector3 e_v = state.linear_velocity - ref.velocity;
  Vector3 a = (kp.cwiseProduct(e_p) + kv.cwiseProduct(e_v)) / lee_.mass - ref.acceleration;
  a.z() -= lee_.gravity;

  const Eigen::Matrix3d R = state.orientation.toRotationMatrix();
  const double thrust = -lee_.mass * a.dot(R.col(2));

  // Desired frame.
  const Vector3 b1d(std::cos(ref.yaw), std::sin(ref.yaw), 0.0);
  const Vector3 b3d = -a / a.norm();
  const Vector3 b2d = b3d.cross(b1d).normalized();
  Eigen::Matrix3d Rd;
  Rd.col(0) = b2d.cross(b3d);
  Rd.col(1) = b2d;
  Rd.col(2) = b3d;

  // e_R = 1/2 vee(Rd^T R - R^T Rd); e_w = w - Rd^T R (0,0,yaw_rate) (as RotorS writes it).
  const Eigen::Matrix3d RdtR = Rd.transpose() * R;
  const Eigen::Matrix3d E = 0.5 * (RdtR - RdtR.transpose());
  const Vector3 e_R(E(2, 1), E(0, 2), E(1, 0));
  const Vector3 e_w = state.angular_velocity - RdtR.col(2) * ref.yaw_rate;

  // RotorS also adds w x w, identically zero.
  const Vector3 alpha =
      -normalized_attitude_gain_.cwiseProduct(e_R) - normalized_rate_gain_.cwiseProduct(e_w);

  Vector4 demand;
  demand << alpha, thrust;
  Vector4 omega_sq = accel_to_omega_sq_ * demand;
  omega_sq = omega_sq.cwiseMax(0.0);
  return omega_sq.cwiseSqrt().cwiseMin(vehicle_.max_rotor_speed);
}

LeeReference velocity_command_reference(const Eigen::Vector3d& action, const VehicleState& state,
                                        const TaskParams& task) {
  const double a0 = std::clamp(action[0], -1.0, 1.0);
  const double a1 = std::clamp(action[1], -1.0, 1.0);
  const double a2 = std::clamp(action[2], -1.0, 1.0);
  const double v = 0.5 * (a0 + 1.0) * task.v_max;
  const double vz = task.vz_max * a1;
  const double delta = task.yaw_max * a2;
  const double yaw = quaternion_yaw(state.orientation);

  LeeReference ref;
  ref.position = state.position;
  ref.velocity = Vector3(v * std::cos(yaw + delta), v * std::sin(yaw + delta), vz);
  ref.acceleration = Vector3::Zero();
  ref.yaw = yaw;
  ref.yaw_rate = delta;
  return ref;
}

LeeReference position_reference(const Vector3& target) {
  LeeReference ref;
  ref.position = target;
  return ref;
}

LeeReference trajectory_reference(const Vector3& start, const Vector3& target, double speed, double t) {
  const Vector3 d = target - start;
  const double length = d.norm();
  const double s = speed * t;
  if (!(speed > 0.0) || s >= length) return position_reference(target);
  const Vector3 u = d / length;
  LeeReference ref;
  ref.position = start + s * u;
  ref.velocity = speed * u;
  return ref;
}

}  // namespace huauv
