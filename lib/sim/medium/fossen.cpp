#include "sim/medium/fossen.hpp"

#include <cstring>

namespace huauv {

static_assert(2 * 6 <= MediumState::kSize, "FossenModel::Filter must fit in a MediumState");

FossenModel::FossenModel(const MediumParams& medium, const SimParams& sim)
    : medium_(medium), gravity_(sim.gravity) {
  // Added mass: linear block diagonal; the rotational block is published in FRD body axes
  // (UUV Simulator / Fossen convention) while this body frame is FLU, so it is converted with
  // T = diag(1, -1, -1): M_FLU = T M_FRD T (flips the sign of the xy and xz couplings).
  for (int a = 0; a < 3; ++a) added_mass_(a, a) = medium_.added_mass_linear[a];
  const Eigen::Vector3d t_frd(1.0, -1.0, -1.0);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      added_mass_(3 + r, 3 + c) = t_frd[r] * medium_.added_mass_rotational[3 * r + c] * t_frd[c];
  for (int a = 0; a < 6; ++a) {
    d_lin_[a] = medium_.linear_damping[a];
    d_quad_[a] = medium_.quadratic_damping[a];
  }
}

FossenModel::Filter FossenModel::load(const MediumState& s) {
  Filter f;
  std::memcpy(f.last_nu.data(), s.x.data(), 6 * sizeof(double));
  std::memcpy(f.acc.data(), s.x.data() + 6, 6 * sizeof(double));
  return f;
}

void FossenModel::store(const Filter& f, MediumState& s) {
  std::memcpy(s.x.data(), f.last_nu.data(), 6 * sizeof(double));
  std::memcpy(s.x.data() + 6, f.acc.data(), 6 * sizeof(double));
}

double FossenModel::submerged_fraction(double height) const {
  return submerged_fraction_ramp(height, medium_.box_height);
}

void FossenModel::reset(const BodyState& body, MediumState& state) const {
  const double frac0 = submerged_fraction(body.position.z() - body.surface);
  Filter f;
  f.last_nu.head<3>() = -frac0 * (body.rotation.transpose() * body.current_world);
  state = MediumState{};
  store(f, state);
}

FossenModel::Kinematics FossenModel::advance(const BodyState& body, MediumState& state) const {
  Kinematics k;
  k.frac = submerged_fraction(body.position.z() - body.surface);
  k.nu.head<3>() = body.velocity - k.frac * body.current;
  k.nu.tail<3>() = body.angular_velocity;
  Filter f = load(state);
  const double kf = medium_.accel_filter;
  f.acc = kf * f.acc + (1.0 - kf) * ((k.nu - f.last_nu) / body.dt);
  f.last_nu = k.nu;
  store(f, state);
  k.acc = f.acc;
  return k;
}

Vector3 FossenModel::buoyancy(double frac) const {
  const double vs = medium_.volume * frac;
  return Vector3(0.0, 0.0, medium_.buoyancy ? medium_.fluid_density * vs * gravity_ : 0.0);
}

Vector6 FossenModel::added_mass_term(double scale, const Vector6& acc) const {
  return -scale * (added_mass_ * acc);
}

Vector6 FossenModel::coriolis_term(double scale, const Vector6& nu) const {
  // Fossen's C_A(nu) = [0, -S(a1); -S(a1), -S(a2)], [a1; a2] = M_A nu, tau = -C_A nu.
  const Vector6 ab = added_mass_ * nu;
  const Vector3 a1 = ab.head<3>(), a2 = ab.tail<3>();
  const Vector3 v = nu.head<3>(), om = nu.tail<3>();
  Vector6 can;
  can.head<3>() = -a1.cross(om);
  can.tail<3>() = -a1.cross(v) - a2.cross(om);
  return -scale * can;
}

Vector6 FossenModel::damping_term(const Vector6& nu) const {
  return (d_lin_ + d_quad_.cwiseProduct(nu.cwiseAbs())).cwiseProduct(nu);
}

}  // namespace huauv
