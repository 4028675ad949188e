// The medium hook (docs/medium.md): a medium model maps the vehicle's state and its own state to
// the hydrodynamic wrench of one physics step, in the spirit of MuJoCo's passive-force callback
// (mjcb_passive). Models are immutable (built once from MediumParams); their mutable data lives
// in a MediumState that the simulator owns, resets and snapshots without knowing its layout.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <memory>

#include "config/params.hpp"

namespace huauv {

using Vector3 = Eigen::Vector3d;
using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix3 = Eigen::Matrix3d;

// What a medium model sees of the vehicle at the start of a physics step (docs/model.md §2).
struct BodyState {
  double time = 0.0;                           // s since reset
  double dt = 0.01;                            // physics step, s
  Vector3 position = Vector3::Zero();          // world ENU, body origin (= CoM)
  Matrix3 rotation = Matrix3::Identity();      // body FLU -> world
  Vector3 velocity = Vector3::Zero();          // linear, body axes
  Vector3 angular_velocity = Vector3::Zero();  // body axes
  Vector3 current_world = Vector3::Zero();     // water current, world
  Vector3 current = Vector3::Zero();           // the same in body axes (rotation^T current_world)
  double surface = 0.0;                        // free-surface height at the body's (x, y), world z
};

// One step's medium wrench: buoyancy (world, at the CoM) and the hydrodynamic terms (body axes,
// [force; torque] about the CoM).
struct MediumWrench {
  Vector3 buoyancy_world = Vector3::Zero();
  Vector6 added_mass = Vector6::Zero();
  Vector6 coriolis = Vector6::Zero();
  Vector6 damping = Vector6::Zero();
  // The body-axes sum, in the order the simulator has always added it.
  Vector6 body() const { return added_mass + coriolis + damping; }
};

// A model's mutable data: a fixed block of doubles that the model lays out (MuJoCo's
// mjData.plugin_state), so that a snapshot is a plain copy.
struct MediumState {
  static constexpr int kSize = 32;
  std::array<double, kSize> x{};
  bool operator==(const MediumState&) const = default;
};

class MediumModel {
 public:
  virtual ~MediumModel() = default;

  // Height of the free surface at (x, y) and time t, world z (m). The paper's tank: flat, 0.
  virtual double surface_height(double x, double y, double t) const { return 0.0; }
  // Submerged fraction V_s / V of a body whose origin is `height` m above the local surface.
  virtual double submerged_fraction(double height) const = 0;
  // The model's state for a body at rest in `body` (a reset).
  virtual void reset(const BodyState& body, MediumState& state) const = 0;
  // The wrench of one physics step; advances `state`.
  virtual MediumWrench wrench(const BodyState& body, MediumState& state) const = 0;
};

// docs/model.md §2 ramp: V_s / V for a body origin `height` above the surface, over the box height h.
inline double submerged_fraction_ramp(double height, double h) {
  if (height >= 0.0) return 0.0;
  if (!(h > 0.0) || height <= -0.5 * h) return 1.0;
  return (-height + 0.5 * h) / h;
}

// The registry: the model `medium.profile` names, with `medium.waves` on its surface when the
// amplitude is positive (lib/sim/medium/registry.cpp).
std::unique_ptr<const MediumModel> make_medium_model(const MediumParams& medium, const SimParams& sim);

// The factories the registry lists, one per HUAUV_MEDIUM_MODELS entry (params.hpp).
#define HUAUV_MEDIUM_FACTORY(name) \
  std::unique_ptr<const MediumModel> make_medium_##name(const MediumParams& medium, const SimParams& sim);
HUAUV_MEDIUM_MODELS(HUAUV_MEDIUM_FACTORY)
#undef HUAUV_MEDIUM_FACTORY

// Surface waves over any model (lib/sim/medium/waves.cpp): `base` with the Airy surface of
// `waves` (gravity g sets the deep-water wavenumber).
std::unique_ptr<const MediumModel> make_waves(std::unique_ptr<const MediumModel> base,
                                              const WavesParams& waves, double gravity);

}  // namespace huauv
