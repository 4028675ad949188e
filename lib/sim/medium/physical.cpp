// The physical medium model (docs/medium.md): the same "fossen" terms, acting in proportion to
// the submerged fraction (none in air), with damping that dissipates: -frac (D_lin + D_quad |nu|) nu.
#include "sim/medium/fossen.hpp"

namespace huauv {

namespace {

class Physical final : public FossenModel {
 public:
  using FossenModel::FossenModel;

  MediumWrench wrench(const BodyState& body, MediumState& state) const override {
    const Kinematics k = advance(body, state);
    MediumWrench w;
    w.buoyancy_world = buoyancy(k.frac);
    const double scale = k.frac;
    if (scale == 0.0) return w;  // in air
    if (medium_.added_mass) w.added_mass = added_mass_term(scale, k.acc);
    if (medium_.coriolis) w.coriolis = coriolis_term(scale, k.nu);
    if (medium_.damping) w.damping = -scale * damping_term(k.nu);
    return w;
  }
};

}  // namespace

std::unique_ptr<const MediumModel> make_medium_physical(const MediumParams& medium, const SimParams& sim) {
  return std::make_unique<Physical>(medium, sim);
}

}  // namespace huauv
