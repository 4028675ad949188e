// The medium-model registry: one factory per name of HUAUV_MEDIUM_MODELS (params.hpp).
#include <stdexcept>

#include "sim/medium/medium_model.hpp"

namespace huauv {

namespace {

using Factory = std::unique_ptr<const MediumModel> (*)(const MediumParams&, const SimParams&);

struct Entry {
  MediumProfile profile;
  Factory make;
};

constexpr Entry kModels[] = {
#define HUAUV_MEDIUM_ENTRY(name) {MediumProfile::name, &make_medium_##name},
    HUAUV_MEDIUM_MODELS(HUAUV_MEDIUM_ENTRY)
#undef HUAUV_MEDIUM_ENTRY
};

}  // namespace

std::unique_ptr<const MediumModel> make_medium_model(const MediumParams& medium, const SimParams& sim) {
  for (const Entry& e : kModels) {
    if (e.profile != medium.profile) continue;
    std::unique_ptr<const MediumModel> m = e.make(medium, sim);
    // Amplitude 0 keeps the flat surface z = 0 and the paper's code path, bit for bit.
    if (medium.waves.amplitude > 0.0) m = make_waves(std::move(m), medium.waves, sim.gravity);
    return m;
  }
  throw std::invalid_argument("Simulator: unknown medium.profile");
}

}  // namespace huauv
