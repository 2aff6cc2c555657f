// Descriptive statistics on hand-computed cases; the Weibull fit recovers
// known parameters from seeded samples.
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "stats/descriptive.h"
#include "stats/weibull.h"

namespace mearm::stats {
namespace {

TEST(Describe, HandComputedCase) {
  const std::vector<double> x = {2, 4, 4, 4, 5, 5, 7, 9};  // mean 5, Σ(x−5)² = 32
  const Summary s = Describe(x);
  EXPECT_EQ(s.n, 8u);
  EXPECT_DOUBLE_EQ(s.mean, 5.0);
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(32.0 / 7.0));  // n − 1, as Table 8
  EXPECT_DOUBLE_EQ(s.min, 2.0);
  EXPECT_DOUBLE_EQ(s.max, 9.0);
  EXPECT_DOUBLE_EQ(Describe(std::vector<double>{3.5}).std, 0.0);
  EXPECT_DOUBLE_EQ(FractionBelow(x, 5.0), 0.5);  // strictly below
}

TEST(Describe, LargeOffsetDoesNotCancel) {
  const std::vector<double> x = {1e9 + 1, 1e9 + 2, 1e9 + 3};
  EXPECT_NEAR(Describe(x).std, 1.0, 1e-9);
}

TEST(Describe, BadSamplesAreErrors) {
  EXPECT_THROW(Describe(std::vector<double>{}), StatsError);
  EXPECT_THROW(Describe(std::vector<double>{1.0, NAN}), StatsError);
  EXPECT_THROW(MakeHistogram(std::vector<double>{1.0}, 0.0), StatsError);
  EXPECT_THROW(MakeHistogram(std::vector<double>{-0.1}, 0.05), StatsError);
}

TEST(Histogram, CountsAndDensityIntegratesToOne) {
  const std::vector<double> x = {0.01, 0.04, 0.05, 0.12, 0.149, 0.31};
  const Histogram h = MakeHistogram(x, 0.05);
  ASSERT_EQ(h.count.size(), 7u);  // [0, 0.35)
  EXPECT_EQ(h.count[0], 2u);
  EXPECT_EQ(h.count[1], 1u);
  EXPECT_EQ(h.count[2], 2u);
  EXPECT_EQ(h.count[6], 1u);
  double area = 0;
  for (double d : h.density) area += d * h.bin_width;
  EXPECT_NEAR(area, 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(h.BinCentre(2), 0.125);
}

TEST(SuccessAgainstError, RatesPerBin) {
  const std::vector<double> e = {0.1, 0.2, 0.3, 1.3, 1.4, 1.45};
  const bool ok[] = {true, true, true, true, false, false};
  const std::vector<SuccessBin> bins = SuccessAgainstError(e, ok, 0.5);
  ASSERT_EQ(bins.size(), 2u);  // [0, 0.5) and [1, 1.5); the empty bin is left out
  EXPECT_EQ(bins[0].n, 3u);
  EXPECT_DOUBLE_EQ(bins[0].rate(), 1.0);
  EXPECT_DOUBLE_EQ(bins[1].error_lo, 1.0);
  EXPECT_NEAR(bins[1].rate(), 1.0 / 3.0, 1e-12);
}

TEST(Weibull, FitRecoversThePapersParametersFromTenThousandSamples) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    std::mt19937_64 rng(seed);
    std::weibull_distribution<double> w(2.045, 0.706);
    std::vector<double> x(10000);
    for (double& v : x) v = w(rng);
    const WeibullFit f = FitWeibull(x);
    EXPECT_NEAR(f.shape, 2.045, 0.03 * 2.045) << seed;
    EXPECT_NEAR(f.scale, 0.706, 0.03 * 0.706) << seed;
    EXPECT_LT(f.shape_ci.lo, f.shape);
    EXPECT_GT(f.shape_ci.hi, f.shape);
    // The 95% interval on k spans about 2 · 1.96 · 0.78 k/√n: 3% of k at n = 10,000.
    EXPECT_NEAR(f.shape_ci.hi - f.shape_ci.lo, 2 * 1.96 * std::sqrt(6.0 / 1e4) / M_PI * f.shape, 1e-3);
    EXPECT_LT(f.iterations, 20);
  }
}

TEST(Weibull, IntervalsCoverTheTruthAtAboutTheirLevel) {
  // 200 fits of 100 samples: a 95% interval misses the true shape about 10 times.
  int shape_misses = 0, scale_misses = 0;
  std::mt19937_64 rng(42);
  std::weibull_distribution<double> w(1.5, 2.0);
  for (int t = 0; t < 200; ++t) {
    std::vector<double> x(100);
    for (double& v : x) v = w(rng);
    const WeibullFit f = FitWeibull(x);
    shape_misses += (1.5 < f.shape_ci.lo || 1.5 > f.shape_ci.hi);
    scale_misses += (2.0 < f.scale_ci.lo || 2.0 > f.scale_ci.hi);
  }
  EXPECT_LE(shape_misses, 22);  // binomial(200, 0.05): mean 10, P(> 22) < 1e-3
  EXPECT_LE(scale_misses, 22);
  EXPECT_GE(shape_misses + scale_misses, 4);  // not vacuous: the intervals are not absurdly wide
}

TEST(Weibull, PapersFitAgreesWithItsTable8Moments) {
  // FACTS.md: shape 2.045, scale 0.7059 give mean 0.625 and std 0.320, P(< 1.2) = 94.8%.
  EXPECT_NEAR(WeibullMean(2.045, 0.7059), 0.625, 0.001);
  EXPECT_NEAR(WeibullStd(2.045, 0.7059), 0.320, 0.001);
  EXPECT_NEAR(WeibullCdf(1.2, 2.045, 0.7059), 0.948, 0.001);
  // The pdf integrates to the cdf.
  double area = 0;
  for (double x = 0.0005; x < 1.2; x += 0.001) area += WeibullPdf(x, 2.045, 0.7059) * 0.001;
  EXPECT_NEAR(area, WeibullCdf(1.2, 2.045, 0.7059), 1e-5);
}

TEST(Weibull, BadSamplesAreErrors) {
  EXPECT_THROW(FitWeibull(std::vector<double>{1.0}), StatsError);
  EXPECT_THROW(FitWeibull(std::vector<double>{1.0, 0.0}), StatsError);
  EXPECT_THROW(FitWeibull(std::vector<double>{0.5, 0.5, 0.5}), StatsError);
  EXPECT_THROW(FitWeibull(std::vector<double>{0.5, 0.7}, 1.5), StatsError);
}

}  // namespace
}  // namespace mearm::stats
