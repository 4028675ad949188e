#include "common/fewseed_stats.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <iterator>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "common/rng.hpp"

namespace huauv::stats {

namespace {

void check_values(std::span<const double> x, const char* what) {
  if (x.empty()) throw std::invalid_argument(std::string(what) + ": no values");
  for (double v : x)
    if (!std::isfinite(v)) throw std::invalid_argument(std::string(what) + ": non-finite value");
}

void check_confidence(double c) {
  if (!(c > 0.0 && c < 1.0)) throw std::invalid_argument("confidence must lie in (0, 1)");
}

std::vector<double> sorted_copy(std::span<const double> x) {
  std::vector<double> s(x.begin(), x.end());
  std::sort(s.begin(), s.end());
  return s;
}

// Sum in index order, so the result depends on the input order only as the input does.
double mean_unchecked(std::span<const double> x) {
  double s = 0.0;
  for (double v : x) s += v;
  return s / static_cast<double>(x.size());
}

double trimmed_mean_sorted(std::span<const double> s, double proportion) {
  const std::size_t n = s.size();
  // int(proportion * n) as scipy: truncation, not rounding.
  const auto cut = static_cast<std::size_t>(proportion * static_cast<double>(n));
  return mean_unchecked(s.subspan(cut, n - 2 * cut));
}

double iqm_unchecked(std::span<const double> x) {
  std::vector<double> s = sorted_copy(x);
  return trimmed_mean_sorted(s, 0.25);
}

// Percentile interval of bootstrap replicates (sorted in place).
Interval percentile_interval(std::vector<double>& reps, double confidence) {
  std::sort(reps.begin(), reps.end());
  const double tail = 0.5 * (1.0 - confidence);
  return {quantile_sorted(reps, tail), quantile_sorted(reps, 1.0 - tail)};
}

void check_options(const BootstrapOptions& opt) {
  if (opt.resamples < 1) throw std::invalid_argument("bootstrap: resamples must be >= 1");
  check_confidence(opt.confidence);
}

// Bootstrap over one sample with several statistics on the same resamples.
std::vector<Interval> bootstrap_many(std::span<const double> x, std::span<const Statistic> stats,
                                     const BootstrapOptions& opt) {
  check_values(x, "bootstrap");
  check_options(opt);
  const std::size_t n = x.size();
  Rng rng(opt.seed);
  std::vector<double> resample(n);
  std::vector<std::vector<double>> reps(stats.size(), std::vector<double>(opt.resamples));
  for (int b = 0; b < opt.resamples; ++b) {
    for (auto& v : resample) v = x[rng.below(n)];
    for (std::size_t k = 0; k < stats.size(); ++k) reps[k][b] = stats[k](resample);
  }
  std::vector<Interval> out;
  for (auto& r : reps) out.push_back(percentile_interval(r, opt.confidence));
  return out;
}

}  // namespace

double mean(std::span<const double> x) {
  check_values(x, "mean");
  return mean_unchecked(x);
}

double trimmed_mean(std::span<const double> x, double proportion) {
  check_values(x, "trimmed_mean");
  if (!(proportion >= 0.0 && proportion < 0.5))
    throw std::invalid_argument("trimmed_mean: proportion must lie in [0, 0.5)");
  std::vector<double> s = sorted_copy(x);
  return trimmed_mean_sorted(s, proportion);
}

double interquartile_mean(std::span<const double> x) {
  check_values(x, "interquartile_mean");
  return iqm_unchecked(x);
}

double interquartile_mean_fractional(std::span<const double> x) {
  check_values(x, "interquartile_mean_fractional");
  const std::vector<double> s = sorted_copy(x);
  const std::int64_t n = static_cast<std::int64_t>(s.size());
  // Value i (0-based) holds the quantile range [i/n, (i+1)/n); its overlap with [1/4, 3/4],
  // in units of 1/(4n), is an integer W_i, and the W_i sum to 2n.
  double acc = 0.0;
  for (std::int64_t i = 0; i < n; ++i) {
    const std::int64_t w = std::min(4 * (i + 1), 3 * n) - std::max(4 * i, n);
    if (w > 0) acc += static_cast<double>(w) * s[i];
  }
  return acc / static_cast<double>(2 * n);
}

double quantile_sorted(std::span<const double> sorted, double p) {
  if (sorted.empty()) throw std::invalid_argument("quantile: no values");
  if (!(p >= 0.0 && p <= 1.0)) throw std::invalid_argument("quantile: p must lie in [0, 1]");
  const double h = p * static_cast<double>(sorted.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  if (lo + 1 >= sorted.size()) return sorted.back();
  const double frac = h - static_cast<double>(lo);
  // numpy's _lerp: a + (b - a) t, with the upper form for t >= 0.5 so the ends are exact.
  const double a = sorted[lo], b = sorted[lo + 1], d = b - a;
  return frac >= 0.5 ? b - d * (1.0 - frac) : a + d * frac;
}

double normal_quantile(double p) {
  if (!(p > 0.0 && p < 1.0)) throw std::invalid_argument("normal_quantile: p must lie in (0, 1)");
  // By symmetry from the lower half: 1 - p is exact for p > 0.5, while Phi(x) near 1 is not.
  if (p > 0.5) return -normal_quantile(1.0 - p);
  // Acklam's rational approximation (relative error < 1.2e-9), then one Halley step on
  // Phi(x) - p with Phi from erfc, which brings it to machine precision.
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02, -2.759285104469687e+02,
                                 1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                                 6.680131188771972e+01,  -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                                 -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                                 3.754408661907416e+00};
  double x;
  if (p < 0.02425) {
    const double q = std::sqrt(-2.0 * std::log(p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  } else {
    const double q = p - 0.5, r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
  }
  const double e = 0.5 * std::erfc(-x / std::numbers::sqrt2) - p;
  const double u = e * std::sqrt(2.0 * std::numbers::pi) * std::exp(0.5 * x * x);
  return x - u / (1.0 + 0.5 * x * u);
}

Interval wilson_interval(std::uint64_t k, std::uint64_t n, double confidence) {
  if (n == 0) throw std::invalid_argument("wilson_interval: no trials");
  if (k > n) throw std::invalid_argument("wilson_interval: more successes than trials");
  check_confidence(confidence);
  // Newcombe (1998) form, as scipy's _binom_wilson_conf_int.
  const double z = normal_quantile(0.5 + 0.5 * confidence);
  const double nd = static_cast<double>(n), p = static_cast<double>(k) / nd, q = 1.0 - p;
  const double denom = 2.0 * (nd + z * z);
  const double center = (2.0 * nd * p + z * z) / denom;
  const double delta = z / denom * std::sqrt(4.0 * nd * p * q + z * z);
  return {k == 0 ? 0.0 : center - delta, k == n ? 1.0 : center + delta};
}

double probability_of_improvement(std::span<const double> x, std::span<const double> y) {
  check_values(x, "probability_of_improvement (x)");
  check_values(y, "probability_of_improvement (y)");
  // Counted in half-units so the sum is an exact integer: 2 per win, 1 per tie.
  std::uint64_t halves = 0;
  for (double a : x)
    for (double b : y) halves += a > b ? 2 : (a == b ? 1 : 0);
  return static_cast<double>(halves) / (2.0 * static_cast<double>(x.size()) * static_cast<double>(y.size()));
}

std::uint64_t distinct_resamples(std::size_t n) {
  if (n == 0) return 1;
  // C(n-1+i, i) for i = 1..n; each step's division is exact.
  unsigned __int128 c = 1;
  const auto cap = static_cast<unsigned __int128>(std::numeric_limits<std::uint64_t>::max());
  for (std::size_t i = 1; i <= n; ++i) {
    c = c * (n - 1 + i) / i;
    if (c > cap) return std::numeric_limits<std::uint64_t>::max();
  }
  return static_cast<std::uint64_t>(c);
}

Interval bootstrap_interval(std::span<const double> x, const Statistic& statistic, const BootstrapOptions& opt) {
  const Statistic s[] = {statistic};
  return bootstrap_many(x, s, opt)[0];
}

Interval bootstrap_improvement_interval(std::span<const double> x, std::span<const double> y,
                                        const BootstrapOptions& opt) {
  check_values(x, "bootstrap_improvement_interval (x)");
  check_values(y, "bootstrap_improvement_interval (y)");
  check_options(opt);
  Rng rng(opt.seed);
  std::vector<double> rx(x.size()), ry(y.size()), reps(opt.resamples);
  for (int b = 0; b < opt.resamples; ++b) {
    for (auto& v : rx) v = x[rng.below(x.size())];
    for (auto& v : ry) v = y[rng.below(y.size())];
    reps[b] = probability_of_improvement(rx, ry);
  }
  return percentile_interval(reps, opt.confidence);
}

SeedCount classify_seed_count(std::size_t n) {
  if (n < kMinSeedsForBootstrap) return SeedCount::kTooFew;
  if (n < kEnoughSeeds) return SeedCount::kFew;
  return SeedCount::kEnough;
}

std::string seed_count_note(std::size_t n) {
  // Coverage of the nominal 95 % percentile interval of the mean for normally distributed seeds,
  // simulated with 20000 data sets per n (docs/statistics.md).
  static constexpr int coverage[] = {0, 0, 50, 76, 80, 84, 86, 87, 88, 89};
  static_assert(std::size(coverage) == kEnoughSeeds, "one coverage figure per flagged seed count");
  const std::string ns = std::to_string(n);
  switch (classify_seed_count(n)) {
    case SeedCount::kTooFew:
      if (n < 2) return ns + " seed: no interval";
      return ns + " seeds: too few for a bootstrap interval to mean much (" +
             std::to_string(distinct_resamples(n)) + " distinct resamples; a nominal 95 % interval covers about " +
             std::to_string(coverage[n]) + " %); no IQM";
    case SeedCount::kFew:
      return ns + " seeds: few; the nominal 95 % interval is too narrow (covers about " +
             std::to_string(coverage[n]) + " % for normal seeds)";
    case SeedCount::kEnough:
      break;
  }
  return ns + " seeds";
}

SeedSummary summarize_seeds(std::span<const double> x, const BootstrapOptions& opt) {
  check_values(x, "summarize_seeds");
  SeedSummary s;
  s.n = x.size();
  s.mean = mean_unchecked(x);
  s.seed_count = classify_seed_count(s.n);
  s.note = seed_count_note(s.n);
  const bool with_iqm = s.n >= kMinSeedsForIqm;
  if (with_iqm) s.iqm = iqm_unchecked(x);
  if (s.n >= 2) {
    std::vector<Statistic> stats = {mean_unchecked};
    if (with_iqm) stats.push_back(iqm_unchecked);
    const std::vector<Interval> ci = bootstrap_many(x, stats, opt);
    s.mean_ci = ci[0];
    if (with_iqm) s.iqm_ci = ci[1];
  }
  return s;
}

}  // namespace huauv::stats
