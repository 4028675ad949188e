// Few-seed statistics (lib/common/fewseed_stats) against values worked by hand; the comparison
// with scipy.stats is tests/fewseed_stats_check.py.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <vector>

#include "common/fewseed_stats.hpp"
#include "common/rng.hpp"

using namespace huauv;
using namespace huauv::stats;

namespace {

// z = Phi^-1(0.975) to 16 digits (scipy.special.ndtri(0.975) = 1.959963984540054).
constexpr double kZ = 1.959963984540054;

bool bit_equal(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

std::vector<double> normal_sample(std::uint64_t seed, int n) {
  Rng rng(seed);
  std::vector<double> x(n);
  for (auto& v : x) v = rng.normal();
  return x;
}

// ---------------------------------------------------------------------------------------
// Mean and interquartile mean
// ---------------------------------------------------------------------------------------

TEST(FewSeedIqm, MultipleOfFourDropsAQuarterAtEachEnd) {
  // n = 4: cut int(0.25 * 4) = 1 at each end; mean(2, 3) = 2.5, whatever order.
  EXPECT_DOUBLE_EQ(interquartile_mean(std::vector<double>{4, 1, 3, 2}), 2.5);
  // n = 8: sorted 0 1 2 3 4 5 6 100, cut 2 each end; mean(2, 3, 4, 5) = 3.5. The outlier is gone,
  // while the mean is (0+1+...+6+100)/8 = 121/8 = 15.125.
  const std::vector<double> x = {100, 0, 6, 1, 5, 2, 4, 3};
  EXPECT_DOUBLE_EQ(interquartile_mean(x), 3.5);
  EXPECT_DOUBLE_EQ(mean(x), 15.125);
  // With n a multiple of 4 the fractional definition is the same.
  EXPECT_DOUBLE_EQ(interquartile_mean_fractional(x), 3.5);
}

TEST(FewSeedIqm, OtherSizesTruncateTheCutLikeScipyTrimMean) {
  // n = 5: sorted 0 1 2 6 100, cut int(1.25) = 1; mean(1, 2, 6) = 3.
  EXPECT_DOUBLE_EQ(interquartile_mean(std::vector<double>{6, 100, 0, 2, 1}), 3.0);
  // n = 6: sorted 1 2 3 4 8 60, cut int(1.5) = 1; mean(2, 3, 4, 8) = 17/4 = 4.25.
  EXPECT_DOUBLE_EQ(interquartile_mean(std::vector<double>{60, 1, 8, 2, 4, 3}), 4.25);
  // n = 9: 1..9, cut int(2.25) = 2; mean(3..7) = 5.
  EXPECT_DOUBLE_EQ(interquartile_mean(std::vector<double>{9, 8, 7, 6, 5, 4, 3, 2, 1}), 5.0);
  // n = 3: cut int(0.75) = 0, so rliable's IQM is the plain mean (1+2+9)/3 = 4: why the summary
  // reports it from 4 seeds up only.
  EXPECT_DOUBLE_EQ(interquartile_mean(std::vector<double>{1, 2, 9}), 4.0);
  // Ties: 1 1 1 5 5 5 5 5 (n = 8), cut 2: mean(1, 5, 5, 5) = 4.
  EXPECT_DOUBLE_EQ(interquartile_mean(std::vector<double>{5, 1, 5, 1, 5, 1, 5, 5}), 4.0);
}

TEST(FewSeedIqm, FractionalWeightsCutAQuarterEvenWhenItIsNotWhole) {
  // n = 5: cut 1.25 values at each end: weights 0, 0.75, 1, 0.75, 0 over 2.5 values.
  // Sorted 0 1 2 6 100: (0.75*1 + 2 + 0.75*6) / 2.5 = 7.25 / 2.5 = 2.9 (rliable's: 3).
  EXPECT_DOUBLE_EQ(interquartile_mean_fractional(std::vector<double>{6, 100, 0, 2, 1}), 2.9);
  // n = 6: cut 1.5: weights 0, 0.5, 1, 1, 0.5, 0 over 3 values.
  // Sorted 1 2 3 4 8 60: (0.5*2 + 3 + 4 + 0.5*8) / 3 = 12 / 3 = 4 (rliable's: 4.25).
  EXPECT_DOUBLE_EQ(interquartile_mean_fractional(std::vector<double>{60, 1, 8, 2, 4, 3}), 4.0);
  // n = 1: the single value.
  EXPECT_DOUBLE_EQ(interquartile_mean_fractional(std::vector<double>{7}), 7.0);
}

TEST(FewSeedIqm, TrimmedMeanAndBadInput) {
  // trim_mean(0..9, 0.1): cut 1 at each end; mean(1..8) = 4.5.
  const std::vector<double> x = {9, 0, 8, 1, 7, 2, 6, 3, 5, 4};
  EXPECT_DOUBLE_EQ(trimmed_mean(x, 0.1), 4.5);
  EXPECT_DOUBLE_EQ(trimmed_mean(x, 0.0), 4.5);
  EXPECT_THROW(mean(std::vector<double>{}), std::invalid_argument);
  EXPECT_THROW(interquartile_mean(std::vector<double>{1, std::nan("")}), std::invalid_argument);
  EXPECT_THROW(trimmed_mean(x, 0.5), std::invalid_argument);
}

TEST(FewSeedQuantile, LinearInterpolationLikeNumpy) {
  // numpy.percentile([1, 2, 4, 8], q) = x[h] interpolated at h = q/100 * 3.
  const std::vector<double> s = {1, 2, 4, 8};
  EXPECT_DOUBLE_EQ(quantile_sorted(s, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(quantile_sorted(s, 0.5), 3.0);    // h = 1.5: 2 + 0.5 * 2
  EXPECT_DOUBLE_EQ(quantile_sorted(s, 0.9), 6.8);    // h = 2.7: 4 + 0.7 * 4
  EXPECT_DOUBLE_EQ(quantile_sorted(s, 1.0), 8.0);
}

TEST(FewSeedQuantile, NormalQuantile) {
  EXPECT_NEAR(normal_quantile(0.975), kZ, 1e-15);
  EXPECT_NEAR(normal_quantile(0.5), 0.0, 1e-16);
  EXPECT_NEAR(normal_quantile(0.025), -kZ, 1e-15);
  // Phi(-3) = 0.5 erfc(3 / sqrt 2); tails go through the other branch of the approximation.
  EXPECT_NEAR(normal_quantile(0.5 * std::erfc(3.0 / std::sqrt(2.0))), -3.0, 1e-13);
  // Near p = 1 the input itself is only known to 1.1e-16, i.e. to 1.1e-16 / phi(5) = 7.5e-11 in x.
  EXPECT_NEAR(normal_quantile(0.5 * std::erfc(-5.0 / std::sqrt(2.0))), 5.0, 1e-10);
}

// ---------------------------------------------------------------------------------------
// Wilson score interval: center = (2 n p + z^2) / (2 (n + z^2)),
// half-width = z / (2 (n + z^2)) * sqrt(4 n p q + z^2), z^2 = 3.841458820694125.
// ---------------------------------------------------------------------------------------

TEST(FewSeedWilson, WorkedByHand) {
  // 0/100: lo = 0; hi = 2 z^2 / (2 (100 + z^2)) = 3.841458820694125 / 103.841458820694125
  //        = 0.036993498206986.
  Interval w = wilson_interval(0, 100);
  EXPECT_EQ(w.lo, 0.0);
  EXPECT_NEAR(w.hi, 0.036993498206986, 1e-14);
  // 50/100: center 0.5; half = 1.959963984540054 / 207.68291764138825 * sqrt(100 + z^2)
  //        = 0.0094373... * 10.190262... = 0.096168469634004 -> [0.403831530365996, 0.596168469634004].
  w = wilson_interval(50, 100);
  EXPECT_NEAR(w.lo, 0.403831530365996, 1e-14);
  EXPECT_NEAR(w.hi, 0.596168469634004, 1e-14);
  // 100/100: the mirror of 0/100.
  w = wilson_interval(100, 100);
  EXPECT_NEAR(w.lo, 1.0 - 0.036993498206986, 1e-14);
  EXPECT_EQ(w.hi, 1.0);
  // 8/10: center = (16 + z^2) / 27.68291764138825 = 0.716740160041133;
  //       half = z / 27.68291764138825 * sqrt(4*10*0.8*0.2 + z^2) = 0.0708005... * sqrt(10.241458...)
  //            = 0.226577688504492 -> [0.490162471536642, 0.943317848545625].
  w = wilson_interval(8, 10);
  EXPECT_NEAR(w.lo, 0.490162471536642, 1e-14);
  EXPECT_NEAR(w.hi, 0.943317848545625, 1e-14);
  EXPECT_TRUE(w.contains(0.5));
  EXPECT_FALSE(w.contains(0.95));
  EXPECT_THROW(wilson_interval(11, 10), std::invalid_argument);
  EXPECT_THROW(wilson_interval(0, 0), std::invalid_argument);
}

TEST(FewSeedWilson, ReferenceInsideIntervalIsInclusive) {
  const Interval i{0.4, 0.6};
  EXPECT_TRUE(i.contains(0.4));
  EXPECT_TRUE(i.contains(0.6));
  EXPECT_FALSE(i.contains(0.6000000000000001));
  EXPECT_FALSE(i.contains(0.39));
}

// ---------------------------------------------------------------------------------------
// Probability of improvement
// ---------------------------------------------------------------------------------------

TEST(FewSeedImprovement, WorkedByHandWithTies) {
  // x = {1, 2, 3}, y = {2, 2}: pairs (1,2) x2 lose, (2,2) x2 tie = 1, (3,2) x2 win = 2 -> 3/6 = 0.5.
  EXPECT_DOUBLE_EQ(probability_of_improvement(std::vector<double>{1, 2, 3}, std::vector<double>{2, 2}), 0.5);
  // x = {3, 3, 5}, y = {1, 3}: wins (3,1) (3,1) (5,1) (5,3) = 4, ties (3,3) (3,3) = 1 -> 5/6;
  // the other way round 1/6 (the two add up to 1).
  const std::vector<double> x = {3, 3, 5}, y = {1, 3};
  EXPECT_DOUBLE_EQ(probability_of_improvement(x, y), 5.0 / 6.0);
  EXPECT_DOUBLE_EQ(probability_of_improvement(y, x), 1.0 / 6.0);
  // All tied: 0.5; all better: 1.
  EXPECT_DOUBLE_EQ(probability_of_improvement(std::vector<double>{4, 4}, std::vector<double>{4}), 0.5);
  EXPECT_DOUBLE_EQ(probability_of_improvement(std::vector<double>{5, 6}, std::vector<double>{1, 2, 3}), 1.0);
  EXPECT_THROW(probability_of_improvement(std::vector<double>{}, y), std::invalid_argument);
}

TEST(FewSeedImprovement, BootstrapIntervalOfSeparatedMethodsIsOne) {
  // Every resample of x lies above every resample of y.
  const Interval i = bootstrap_improvement_interval(std::vector<double>{5, 6, 7}, std::vector<double>{1, 2, 3});
  EXPECT_EQ(i.lo, 1.0);
  EXPECT_EQ(i.hi, 1.0);
}

// ---------------------------------------------------------------------------------------
// Bootstrap
// ---------------------------------------------------------------------------------------

TEST(FewSeedBootstrap, DistinctResamplesAreMultisets) {
  // C(2n-1, n): 1, 3, 10, 35, 126, and C(19, 10) = 92378.
  EXPECT_EQ(distinct_resamples(1), 1u);
  EXPECT_EQ(distinct_resamples(2), 3u);
  EXPECT_EQ(distinct_resamples(3), 10u);
  EXPECT_EQ(distinct_resamples(4), 35u);
  EXPECT_EQ(distinct_resamples(5), 126u);
  EXPECT_EQ(distinct_resamples(10), 92378u);
  EXPECT_EQ(distinct_resamples(33), 3609714217008132870u);  // C(65, 33), still fits
  EXPECT_EQ(distinct_resamples(40), std::numeric_limits<std::uint64_t>::max());
}

TEST(FewSeedBootstrap, DiscreteCasesWorkedByHand) {
  const auto mean_fn = [](std::span<const double> v) { return mean(v); };
  // x = {0, 1}: resample means 0, 0.5, 1 with probabilities 1/4, 1/2, 1/4. A quarter of the
  // 50000 resamples sit at each end, far more than 2.5 %, so the interval is [0, 1].
  Interval i = bootstrap_interval(std::vector<double>{0, 1}, mean_fn);
  EXPECT_EQ(i.lo, 0.0);
  EXPECT_EQ(i.hi, 1.0);
  // x = {0, 0, 1}: the mean is k/3 with k ~ Binomial(3, 1/3): P(0) = 8/27, P(1) = 1/27 = 3.7 %.
  // 3.7 % > 2.5 %, so the upper end is 1 (a percentile interval, not mean +- 1.96 se).
  i = bootstrap_interval(std::vector<double>{0, 0, 1}, mean_fn);
  EXPECT_EQ(i.lo, 0.0);
  EXPECT_EQ(i.hi, 1.0);
  // Constant seeds: every resample has the same mean.
  i = bootstrap_interval(std::vector<double>{0.3, 0.3, 0.3, 0.3}, mean_fn);
  EXPECT_EQ(i.lo, 0.3);
  EXPECT_EQ(i.hi, 0.3);
}

TEST(FewSeedBootstrap, LargeSampleMatchesNormalApproximation) {
  // For n = 400 normal values the bootstrap distribution of the mean is close to normal with
  // sd = s_plugin / sqrt(n), so the interval is mean +- 1.96 sd up to O(1/sqrt(n)) skew and the
  // Monte-Carlo error of a 2.5 % quantile of 50000 resamples (~0.012 sd); allow 0.1 sd.
  const std::vector<double> x = normal_sample(7, 400);
  const double m = mean(x);
  double ss = 0.0;
  for (double v : x) ss += (v - m) * (v - m);
  const double sd = std::sqrt(ss / 400.0) / std::sqrt(400.0);
  const Interval i = bootstrap_interval(x, [](std::span<const double> v) { return mean(v); });
  EXPECT_NEAR(i.lo, m - kZ * sd, 0.1 * sd);
  EXPECT_NEAR(i.hi, m + kZ * sd, 0.1 * sd);
}

TEST(FewSeedBootstrap, SameSeedIsBitIdenticalAndOtherSeedsDiffer) {
  const std::vector<double> x = normal_sample(3, 10);
  BootstrapOptions a{.resamples = 2000, .seed = 11};
  const SeedSummary s1 = summarize_seeds(x, a), s2 = summarize_seeds(x, a);
  EXPECT_TRUE(bit_equal(s1.mean_ci->lo, s2.mean_ci->lo) && bit_equal(s1.mean_ci->hi, s2.mean_ci->hi));
  EXPECT_TRUE(bit_equal(s1.iqm_ci->lo, s2.iqm_ci->lo) && bit_equal(s1.iqm_ci->hi, s2.iqm_ci->hi));
  // The summary's mean interval is bootstrap_interval's on the same seed (the IQM shares the
  // resamples, it does not shift the stream).
  const Interval m = bootstrap_interval(x, [](std::span<const double> v) { return mean(v); }, a);
  EXPECT_TRUE(bit_equal(m.lo, s1.mean_ci->lo) && bit_equal(m.hi, s1.mean_ci->hi));
  const Interval q = bootstrap_interval(x, [](std::span<const double> v) { return interquartile_mean(v); }, a);
  EXPECT_TRUE(bit_equal(q.lo, s1.iqm_ci->lo) && bit_equal(q.hi, s1.iqm_ci->hi));
  BootstrapOptions b = a;
  b.seed = 12;
  const SeedSummary s3 = summarize_seeds(x, b);
  EXPECT_NE(s1.mean_ci->lo, s3.mean_ci->lo);
  EXPECT_THROW(summarize_seeds(x, BootstrapOptions{.resamples = 0}), std::invalid_argument);
  EXPECT_THROW(summarize_seeds(x, BootstrapOptions{.confidence = 1.0}), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------
// Summary and seed-count flags
// ---------------------------------------------------------------------------------------

TEST(FewSeedSummary, FlagsTooFewSeeds) {
  // Env-2 DDPG air -> water, 3 seeds: 8, 89, 78 % (issue 15). Mean 175/3; no IQM; flagged.
  const SeedSummary s3 = summarize_seeds(std::vector<double>{8, 89, 78});
  EXPECT_EQ(s3.n, 3u);
  EXPECT_DOUBLE_EQ(s3.mean, 175.0 / 3.0);
  EXPECT_FALSE(s3.iqm.has_value());
  EXPECT_FALSE(s3.iqm_ci.has_value());
  ASSERT_TRUE(s3.mean_ci.has_value());
  EXPECT_EQ(s3.seed_count, SeedCount::kTooFew);
  EXPECT_NE(s3.note.find("too few"), std::string::npos) << s3.note;
  EXPECT_NE(s3.note.find("10 distinct resamples"), std::string::npos) << s3.note;
  // The resample means lie in [8, 89], and the all-8 / all-89 resamples have probability
  // 1/27 = 3.7 % each, above 2.5 %, so the interval is the full range.
  EXPECT_EQ(s3.mean_ci->lo, 8.0);
  EXPECT_EQ(s3.mean_ci->hi, 89.0);

  const SeedSummary s1 = summarize_seeds(std::vector<double>{42});
  EXPECT_FALSE(s1.mean_ci.has_value());
  EXPECT_EQ(s1.seed_count, SeedCount::kTooFew);

  // 4 seeds: IQM = mean of the middle two; flagged as few, not too few.
  const SeedSummary s4 = summarize_seeds(std::vector<double>{10, 40, 20, 90});
  ASSERT_TRUE(s4.iqm.has_value());
  EXPECT_DOUBLE_EQ(*s4.iqm, 30.0);
  EXPECT_DOUBLE_EQ(s4.mean, 40.0);
  ASSERT_TRUE(s4.iqm_ci.has_value());
  EXPECT_LE(s4.iqm_ci->lo, *s4.iqm);
  EXPECT_GE(s4.iqm_ci->hi, *s4.iqm);
  EXPECT_EQ(s4.seed_count, SeedCount::kFew);
  EXPECT_NE(s4.note.find("80 %"), std::string::npos) << s4.note;

  EXPECT_EQ(classify_seed_count(9), SeedCount::kFew);
  EXPECT_EQ(classify_seed_count(10), SeedCount::kEnough);
  EXPECT_EQ(seed_count_note(10), "10 seeds");
}

}  // namespace
