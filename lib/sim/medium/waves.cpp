#include "sim/medium/waves.hpp"

#include <cmath>
#include <stdexcept>

namespace huauv {

AiryWave::AiryWave(const WavesParams& waves, double gravity)
    : amplitude(waves.amplitude),
      omega(2.0 * M_PI / waves.period),
      wavenumber(omega * omega / gravity),
      cos_d(std::cos(waves.direction)),
      sin_d(std::sin(waves.direction)) {
  if (!(waves.period > 0.0) || !(gravity > 0.0) || !std::isfinite(amplitude) || !std::isfinite(waves.direction))
    throw std::invalid_argument("Simulator: medium.waves needs a finite amplitude and direction, period > 0 and gravity > 0");
}

double AiryWave::wavelength() const { return 2.0 * M_PI / wavenumber; }

std::unique_ptr<const MediumModel> make_waves(std::unique_ptr<const MediumModel> base,
                                              const WavesParams& waves, double gravity) {
  return std::make_unique<WavesModel>(std::move(base), waves, gravity);
}

}  // namespace huauv
