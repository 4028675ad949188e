// The as-published medium model (docs/medium.md): UUV Simulator's "fossen" plugin as the
// authors' vehicle configured it. Every hydrodynamic term acts at full strength in air and water
// alike, and UUV Simulator's -D nu with D = -(params) on the authors' positive parameters gives
// +(D_lin + D_quad |nu|) nu: damping that adds energy. Buoyancy follows the submerged volume.
#include "sim/medium/fossen.hpp"

namespace huauv {

namespace {

class AsPublished final : public FossenModel {
 public:
  using FossenModel::FossenModel;

  MediumWrench wrench(const BodyState& body, MediumState& state) const override {
    const Kinematics k = advance(body, state);
    MediumWrench w;
    w.buoyancy_world = buoyancy(k.frac);
    const double scale = 1.0;
    if (medium_.added_mass) w.added_mass = added_mass_term(scale, k.acc);
    if (medium_.coriolis) w.coriolis = coriolis_term(scale, k.nu);
    if (medium_.damping) w.damping = scale * damping_term(k.nu);
    return w;
  }
};

}  // namespace

std::unique_ptr<const MediumModel> make_medium_as_published(const MediumParams& medium, const SimParams& sim) {
  return std::make_unique<AsPublished>(medium, sim);
}

}  // namespace huauv
