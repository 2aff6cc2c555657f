#pragma once
/// @file
/// Two-parameter Weibull distribution and its maximum-likelihood fit (the
/// paper fits its xyz errors with shape 2.045 and scale 0.706 cm), with
/// asymptotic confidence intervals from the Fisher information.

#include <span>

namespace mearm::stats {

struct Interval {
  double lo = 0.0, hi = 0.0;
};

struct WeibullFit {
  double shape = 0.0;  ///< k
  double scale = 0.0;  ///< λ, in the sample's units
  Interval shape_ci, scale_ci;
  double confidence = 0.95;
  int iterations = 0;  ///< Newton steps on the shape equation
};

/// Maximum-likelihood fit to positive values. The intervals are Wald
/// intervals on log k and log λ (so they stay positive), from the expected
/// information: var(k̂) = 6k²/(π²n), var(λ̂) = (1 + 6(1−γ)²/π²) λ²/(k²n), and
/// the correlation between them. Throws StatsError for fewer than 2 values,
/// a value ≤ 0 or not finite, or all values equal.
WeibullFit FitWeibull(std::span<const double> x, double confidence = 0.95);

double WeibullPdf(double x, double shape, double scale);
double WeibullCdf(double x, double shape, double scale);
double WeibullMean(double shape, double scale);
double WeibullStd(double shape, double scale);

}  // namespace mearm::stats
