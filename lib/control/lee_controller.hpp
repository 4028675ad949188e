// Lee geometric tracking controller in the form RotorS implements it (docs/model.md §4), and the
// velocity-command bridge that turns an agent action into Lee references. Plain classes,
// no I/O, no framework (RotorS style).
#pragma once
#include "config/params.hpp"
#include "sim/simulator.hpp"

namespace huauv {

struct LeeReference {
  Vector3 position = Vector3::Zero();      // world
  Vector3 velocity = Vector3::Zero();      // world
  Vector3 acceleration = Vector3::Zero();  // feed-forward, world
  double yaw = 0.0;
  double yaw_rate = 0.0;
};

class LeeController {
 public:
  LeeController(const LeeParams& lee, const VehicleParams& vehicle);
  // Rotor speed commands (rad/s), clamped to [0, max_rotor_speed].
  Vector4 rotor_speeds(const VehicleState& state, const LeeReference& ref) const;
  // Allocation matrix A (rows roll, pitch, yaw, thrust), A * omega^2 = [tau; T].
  const Eigen::Matrix4d& allocation() const { return allocation_; }
  // pinv(A) * diag(J, 1): maps [angular acceleration; thrust] to rotor speeds squared.
  const Eigen::Matrix4d& accel_to_rotor_speed_sq() const { return accel_to_omega_sq_; }

 private:
  LeeParams lee_;
  VehicleParams vehicle_;
  Eigen::Matrix4d allocation_;
  Eigen::Matrix4d accel_to_omega_sq_;  // pinv(A) * diag(J, 1)
  Vector3 normalized_attitude_gain_;   // k_R / J
  Vector3 normalized_rate_gain_;       // k_omega / J
};

// docs/model.md §4: action a in [-1,1]^3 -> Lee reference. Forward speed (a0+1)/2 v_max along yaw+delta,
// vertical speed a1 vz_max, yaw-rate reference delta = a2 yaw_max; position reference = current
// position (zero position error), yaw reference = current yaw, zero feed-forward acceleration.
LeeReference velocity_command_reference(const Eigen::Vector3d& action, const VehicleState& state,
                                        const TaskParams& task);

// docs/model.md §4 "Lee baseline": position reference at the target, yaw 0, zero velocity reference.
LeeReference position_reference(const Vector3& target);
// Lee baseline with lee.reference_speed > 0: the reference point leaves `start` at time 0 and
// moves to `target` in a straight line at `speed` (m/s), velocity reference speed along the
// segment while it moves; from arrival on it equals position_reference(target). Yaw 0.
LeeReference trajectory_reference(const Vector3& start, const Vector3& target, double speed, double t);

}  // namespace huauv
