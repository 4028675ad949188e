// Exploration noise for deterministic policies.
//  Ornstein-Uhlenbeck (Uhlenbeck & Ornstein 1930; Lillicrap 2015 Sec. 7), dt = 1, mean 0:
//    x <- x + theta (0 - x) + sigma N(0, 1)      (one state per action dimension)
//  whose stationary std is sigma / sqrt(1 - (1 - theta)^2).
//  Gaussian (Fujimoto 2018): x = sigma N(0, 1), independent per step.
// sigma decays per episode, sigma <- max(sigma * decay, sigma_min), in end_episode(), which also
// resets the OU state to 0.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "common/rng.hpp"
#include "common/serialize.hpp"

namespace huauv::rl {

enum class NoiseKind { ou, gaussian };

class ExplorationNoise {
 public:
  ExplorationNoise() = default;
  ExplorationNoise(NoiseKind kind, int dim, double theta, double sigma, double sigma_min, double decay)
      : kind_(kind), theta_(theta), sigma_(sigma), sigma_min_(sigma_min), decay_(decay), x_(dim, 0.0) {}

  // Next noise vector (dim values) from rng.
  void sample(Rng& rng, double* out) {
    for (std::size_t i = 0; i < x_.size(); ++i) {
      const double n = rng.normal();
      if (kind_ == NoiseKind::ou)
        x_[i] += theta_ * (0.0 - x_[i]) + sigma_ * n;
      else
        x_[i] = sigma_ * n;
      out[i] = x_[i];
    }
  }
  void reset() { std::fill(x_.begin(), x_.end(), 0.0); }
  // State 0 and sigma set, as at the start of an evaluation trial with explore.
  void restart(double sigma) {
    reset();
    sigma_ = sigma;
  }
  void end_episode() {
    reset();
    sigma_ = std::max(sigma_ * decay_, sigma_min_);
  }

  NoiseKind kind() const { return kind_; }
  double sigma() const { return sigma_; }
  double theta() const { return theta_; }
  int dim() const { return static_cast<int>(x_.size()); }
  const std::vector<double>& state() const { return x_; }
  // Stationary standard deviation of the process.
  double stationary_std() const {
    if (kind_ == NoiseKind::gaussian) return sigma_;
    const double a = 1.0 - theta_;
    return sigma_ / std::sqrt(1.0 - a * a);
  }

  void save(ByteWriter& w) const {
    w.put_string("noise");
    w.put<std::int32_t>(kind_ == NoiseKind::ou ? 0 : 1);
    w.put<double>(sigma_);
    w.put_vector(x_);
  }
  void load(ByteReader& r) {
    r.expect_tag("noise");
    const auto k = r.get<std::int32_t>("noise kind");
    if (k != (kind_ == NoiseKind::ou ? 0 : 1))
      throw FormatError(std::string("checkpoint exploration noise is ") + (k == 0 ? "ou" : "gaussian") +
                        " but config wants " + (kind_ == NoiseKind::ou ? "ou" : "gaussian"));
    const double sigma = r.get<double>("noise sigma");
    r.get_array(x_.data(), x_.size(), "noise state");
    sigma_ = sigma;
  }

 private:
  NoiseKind kind_ = NoiseKind::ou;
  double theta_ = 0.15, sigma_ = 0.3, sigma_min_ = 0.0, decay_ = 1.0;
  std::vector<double> x_;
};

}  // namespace huauv::rl
