// HUAUV rigid-body simulator on ODE (docs/model.md §1-§3). `Simulator` owns one ODE world with the tank,
// floor and risers of a Scenario, one vehicle body and a medium model (lib/sim/medium/,
// docs/medium.md). Parameters are immutable after construction; `VehicleState` is the mutable
// data, readable at any time, and `SimSnapshot` all of it, for snapshot() / restore().
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <memory>

#include "common/rng.hpp"
#include "config/params.hpp"
#include "sim/medium/medium_model.hpp"

namespace huauv {

using Vector3 = Eigen::Vector3d;
using Vector4 = Eigen::Vector4d;
using Vector6 = Eigen::Matrix<double, 6, 1>;
using Quaternion = Eigen::Quaterniond;

constexpr int kNumRotors = 4;
constexpr int kMaxBeams = 64;

enum class Medium : int { air = 0, water = 1 };

struct VehicleState {
  double time = 0.0;                  // simulated s since reset
  Vector3 position = Vector3::Zero(); // world ENU, body origin (= CoM)
  Quaternion orientation = Quaternion::Identity();  // body FLU -> world
  Vector3 linear_velocity = Vector3::Zero();        // world frame
  Vector3 angular_velocity = Vector3::Zero();       // body frame
  Vector4 rotor_speed = Vector4::Zero();            // actual (lagged) rotor speeds, rad/s
  double submerged_fraction = 0.0;                  // 0 (air) .. 1 (fully under water), docs/model.md §2
  double surface = 0.0;  // free-surface height at the body's (x, y), world z (0 without waves)
  Eigen::Vector2d wind = Eigen::Vector2d::Zero();   // current OU wind sample, world x-y, m/s
  Vector3 current = Vector3::Zero();                // water current, world, m/s
  // Air above the local surface, water at or below it.
  Medium medium() const { return position.z() > surface ? Medium::air : Medium::water; }
  double yaw() const;
};

struct RangeScan {
  int count = 0;
  std::array<double, kMaxBeams> range{};  // m; no return -> sensor.no_return; < range_min -> 0
  double min() const;
};

// Every mutable quantity of a Simulator (MuJoCo's mjData): restore(snapshot()) continues the
// run bit-identically, on the same simulator or on another one built from the same parameters.
struct SimSnapshot {
  // The ODE body as ODE stores it; the rotation matrix too, so that restoring does not
  // re-normalise the quaternion (which can change its last bit).
  std::array<double, 3> body_position{};
  std::array<double, 4> body_quaternion{};
  std::array<double, 12> body_rotation{};
  std::array<double, 3> body_linear_velocity{}, body_angular_velocity{};  // world
  Vector4 rotor_speed = Vector4::Zero();  // motor filter state
  MediumState medium;
  Eigen::Vector2d wind = Eigen::Vector2d::Zero();
  Vector3 current = Vector3::Zero();
  Rng::State wind_rng, current_rng, sensor_rng;
  long step_count = 0;
  bool contact = false;
  VehicleState state;
  MediumWrench wrench;
};

class Simulator {
 public:
  Simulator(const Scenario& scenario, const SimParams& sim, const VehicleParams& vehicle,
            const MediumParams& medium, const WindParams& wind, const CurrentParams& current,
            const SensorParams& sensor);
  ~Simulator();
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  // Places the body at `position` with yaw `yaw`, at rest, rotors at hover speed
  // sqrt(m g / (4 k_f)), filters cleared, and reseeds wind/current/sensor noise from `seed`.
  void reset(const Vector3& position, double yaw, std::uint64_t seed);

  // One physics step of SimParams::physics_dt with the given commanded rotor speeds: the stages
  // disturbances, medium, rotors, integrate, contacts (see simulator.cpp).
  void step(const Vector4& rotor_speed_command);

  SimSnapshot snapshot() const;
  void restore(const SimSnapshot& snapshot);

  const VehicleState& state() const { return state_; }
  // True when the vehicle's collision box touched a wall, the floor or a riser during any
  // physics step since the last reset.
  bool contact() const { return contact_; }
  // The range scan (sensor.beams, up to kMaxBeams) at the current pose (docs/model.md §3).
  RangeScan range_scan();
  const MediumWrench& last_medium_wrench() const { return wrench_; }

  // Submerged volume of docs/model.md §2 for body-origin height z above a flat surface.
  static double submerged_volume(double z, const MediumParams& medium);
  const MediumModel& medium_model() const { return *medium_model_; }
  double hover_rotor_speed() const;

  const Scenario& scenario() const { return scenario_; }
  const VehicleParams& vehicle() const { return vehicle_; }

 private:
  struct Impl;
  struct Frame;
  // The stages of step().
  void advance_disturbances();
  Frame read_body() const;
  void medium_stage(const Frame& f);
  void rotor_stage(const Vector4& rotor_speed_command, const Frame& f, Vector3& force_b, Vector3& torque_b);
  void integrate(const Vector3& force_b, const Vector3& torque_b);
  void detect_contacts();
  void refresh_state();

  std::unique_ptr<Impl> impl_;
  std::unique_ptr<const MediumModel> medium_model_;
  Scenario scenario_;
  SimParams sim_;
  VehicleParams vehicle_;
  MediumParams medium_;
  WindParams wind_;
  CurrentParams current_;
  SensorParams sensor_;
  VehicleState state_;
  MediumWrench wrench_;
  bool contact_ = false;
};

}  // namespace huauv
