// Linear (Airy) surface waves (docs/medium.md): a medium model that puts a moving free surface
// under any other model. Not in the paper; the proof that the medium hook is general.
#pragma once
#include <cmath>

#include "sim/medium/medium_model.hpp"

namespace huauv {

// eta(x, y, t) = A cos(k (x cos d + y sin d) - w t), w = 2 pi / T, deep water: k = w^2 / g.
struct AiryWave {
  double amplitude = 0.0, omega = 0.0, wavenumber = 0.0, cos_d = 1.0, sin_d = 0.0;
  AiryWave(const WavesParams& waves, double gravity);  // throws unless T > 0 and g > 0
  double height(double x, double y, double t) const {
    return amplitude * std::cos(wavenumber * (x * cos_d + y * sin_d) - omega * t);
  }
  double wavelength() const;  // 2 pi / k = g T^2 / (2 pi)
};

class WavesModel final : public MediumModel {
 public:
  WavesModel(std::unique_ptr<const MediumModel> base, const WavesParams& waves, double gravity)
      : base_(std::move(base)), wave_(waves, gravity) {}

  // The base model sees the body's height above the wave surface instead of above z = 0.
  double surface_height(double x, double y, double t) const override { return wave_.height(x, y, t); }
  double submerged_fraction(double height) const override { return base_->submerged_fraction(height); }
  void reset(const BodyState& body, MediumState& state) const override { base_->reset(body, state); }
  MediumWrench wrench(const BodyState& body, MediumState& state) const override {
    return base_->wrench(body, state);
  }
  const AiryWave& wave() const { return wave_; }

 private:
  std::unique_ptr<const MediumModel> base_;
  AiryWave wave_;
};

}  // namespace huauv
