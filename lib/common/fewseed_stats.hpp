// Statistics that fit a handful of training seeds, after Agarwal et al. (NeurIPS 2021, "Deep RL
// at the edge of the statistical precipice", the rliable library) and Colas et al. (2018). The
// definitions, the thresholds and why they were chosen are in docs/statistics.md.
//
// No I/O, no global state: every function is pure, and the bootstrap draws from its own Rng
// seeded by the caller, so the same input and resampling seed give bit-identical output.
#pragma once
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>

namespace huauv::stats {

// Closed interval [lo, hi].
struct Interval {
  double lo = 0.0;
  double hi = 0.0;
  // Whether a reference value (the paper's) lies inside, bounds included.
  bool contains(double v) const { return lo <= v && v <= hi; }
};

inline constexpr double kConfidence = 0.95;
// rliable's default number of bootstrap resamples (get_interval_estimates, reps=50000); the
// Monte-Carlo error of a 2.5 % percentile is then about 0.07 percentage points.
inline constexpr int kDefaultResamples = 50000;
inline constexpr std::uint64_t kDefaultResamplingSeed = 0;
// The IQM is reported from 4 seeds up: below that the 25 % trim removes nothing and it equals the mean.
inline constexpr std::size_t kMinSeedsForIqm = 4;
// Below 4 seeds the bootstrap has at most C(2n-1, n) = 10 distinct resamples and its nominal 95 %
// interval covers the truth about 76 % of the time or less; from 4 to 9 seeds, 80 to 89 %.
inline constexpr std::size_t kMinSeedsForBootstrap = 4;
inline constexpr std::size_t kEnoughSeeds = 10;

// Arithmetic mean. Throws std::invalid_argument on an empty or non-finite input (as do all below).
double mean(std::span<const double> x);

// scipy.stats.trim_mean(x, proportion): sort, drop floor(proportion * n) values at each end, and
// average the rest (whole values only, no fractional weights).
double trimmed_mean(std::span<const double> x, double proportion);

// Interquartile mean as rliable computes it (metrics.aggregate_iqm = trim_mean(x, 0.25)).
double interquartile_mean(std::span<const double> x);

// The interquartile mean with fractional end weights: the mean over the middle 50 % of the
// empirical distribution, n/4 values cut from each end even when n/4 is not whole. Equals
// interquartile_mean when n is a multiple of 4; not what rliable reports (docs/statistics.md).
double interquartile_mean_fractional(std::span<const double> x);

// numpy.percentile's default ("linear", Hyndman-Fan type 7) quantile of sorted values, p in [0, 1].
double quantile_sorted(std::span<const double> sorted, double p);

// Standard normal quantile Phi^-1(p), p in (0, 1), to about 1e-15 relative.
double normal_quantile(double p);

// Wilson score interval of k successes in n trials (scipy.stats.binomtest(k, n)
// .proportion_ci(method='wilson')), as fractions in [0, 1].
Interval wilson_interval(std::uint64_t k, std::uint64_t n, double confidence = kConfidence);

// Probability of improvement P(X > Y) + 0.5 P(X = Y) over the seeds of two methods on one row:
// the Mann-Whitney U statistic of x over n m (rliable's probability_of_improvement per task).
double probability_of_improvement(std::span<const double> x, std::span<const double> y);

// Number of distinct bootstrap resamples of n values (multisets of size n): C(2n-1, n),
// saturating at UINT64_MAX.
std::uint64_t distinct_resamples(std::size_t n);

struct BootstrapOptions {
  int resamples = kDefaultResamples;
  std::uint64_t seed = kDefaultResamplingSeed;
  double confidence = kConfidence;
};

using Statistic = std::function<double(std::span<const double>)>;

// Percentile bootstrap interval of a statistic over seeds: `resamples` resamples of n values drawn
// with replacement, the statistic of each, and their (1-c)/2 and (1+c)/2 quantiles (numpy's
// linear quantile, as scipy.stats.bootstrap(method='percentile') and rliable take them).
Interval bootstrap_interval(std::span<const double> x, const Statistic& statistic,
                            const BootstrapOptions& opt = {});

// Percentile bootstrap interval of the probability of improvement: x and y resampled
// independently (each method's seeds are its own sample, as in rliable and in
// scipy.stats.bootstrap with two samples).
Interval bootstrap_improvement_interval(std::span<const double> x, std::span<const double> y,
                                        const BootstrapOptions& opt = {});

enum class SeedCount { kTooFew, kFew, kEnough };

// The per-row summary over seeds.
struct SeedSummary {
  std::size_t n = 0;
  double mean = 0.0;
  std::optional<double> iqm;          // from kMinSeedsForIqm seeds up
  std::optional<Interval> mean_ci;    // from 2 seeds up (flagged below kMinSeedsForBootstrap)
  std::optional<Interval> iqm_ci;     // from kMinSeedsForIqm seeds up
  SeedCount seed_count = SeedCount::kTooFew;
  std::string note;                   // what the seed count means for the interval
};

SeedCount classify_seed_count(std::size_t n);
// A one-line explanation of what n seeds mean for the bootstrap interval, for reports.
std::string seed_count_note(std::size_t n);

// Mean, IQM and their bootstrap intervals. Both intervals use the same resamples.
SeedSummary summarize_seeds(std::span<const double> x, const BootstrapOptions& opt = {});

}  // namespace huauv::stats
