// The UUV Simulator "fossen" terms (HMFossen + BuoyantObject) that the as-published and the
// physical medium models share (docs/model.md §2, docs/medium.md): buoyancy, the filtered
// added-mass acceleration, Fossen's added-mass Coriolis and the linear + quadratic damping.
// Each term is written exactly as the simulator always computed it (bit-identical results).
#pragma once
#include "sim/medium/medium_model.hpp"

namespace huauv {

class FossenModel : public MediumModel {
 public:
  using Matrix6 = Eigen::Matrix<double, 6, 6>;

  FossenModel(const MediumParams& medium, const SimParams& sim);

  double submerged_fraction(double height) const override;
  // At rest the fluid-relative velocity is minus the submerged share of the current, so a
  // constant current does not kick the added-mass term on the first step.
  void reset(const BodyState& body, MediumState& state) const override;

  // The model state: nu of the last step and the filtered acceleration a_f.
  struct Filter {
    Vector6 last_nu = Vector6::Zero();
    Vector6 acc = Vector6::Zero();
  };
  static Filter load(const MediumState& s);
  static void store(const Filter& f, MediumState& s);

  const Matrix6& added_mass_matrix() const { return added_mass_; }  // M_A, body FLU axes

 protected:
  // One step of the shared kinematics: the submerged fraction, the fluid-relative body velocity
  // nu (the current acts in proportion to submersion) and a_f <- k a_f + (1 - k) dnu/dt.
  struct Kinematics {
    double frac = 0.0;
    Vector6 nu = Vector6::Zero();
    Vector6 acc = Vector6::Zero();
  };
  Kinematics advance(const BodyState& body, MediumState& state) const;

  Vector3 buoyancy(double frac) const;                                 // (0, 0, rho V_s g)
  Vector6 added_mass_term(double scale, const Vector6& acc) const;     // -scale M_A a_f
  Vector6 coriolis_term(double scale, const Vector6& nu) const;        // -scale C_A(nu) nu
  Vector6 damping_term(const Vector6& nu) const;                       // (D_lin + D_quad |nu|) nu

  MediumParams medium_;
  double gravity_;
  Matrix6 added_mass_ = Matrix6::Zero();
  Vector6 d_lin_ = Vector6::Zero(), d_quad_ = Vector6::Zero();
};

}  // namespace huauv
