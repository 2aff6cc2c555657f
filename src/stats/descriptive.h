#pragma once
/// @file
/// Descriptive statistics of error samples (the paper's Table 8), error
/// histograms as densities (Fig. 17), and success rate against error (Fig. 18).

#include <cstddef>
#include <span>
#include <stdexcept>
#include <vector>

namespace mearm::stats {

/// A sample that cannot be summarised (empty, not finite, bad bin width).
class StatsError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct Summary {
  std::size_t n = 0;
  double mean = 0.0;
  double std = 0.0;  ///< sample standard deviation (n − 1); 0 for n = 1
  double min = 0.0;
  double max = 0.0;
};

/// Throws StatsError for an empty sample or a non-finite value.
Summary Describe(std::span<const double> x);

/// Fraction of values strictly below `threshold` (0 for an empty sample).
double FractionBelow(std::span<const double> x, double threshold);

/// Bins [k·width, (k+1)·width) from 0 up to the largest value.
struct Histogram {
  double bin_width = 0.0;
  std::vector<std::size_t> count;
  std::vector<double> density;  ///< count / (n · width): integrates to 1
  double BinCentre(std::size_t k) const { return (static_cast<double>(k) + 0.5) * bin_width; }
};

/// Histogram of non-negative values. Throws StatsError for width ≤ 0 or a
/// negative or non-finite value.
Histogram MakeHistogram(std::span<const double> x, double bin_width);

/// Success rate in error bins of `bin_width` (Fig. 18).
struct SuccessBin {
  double error_lo = 0.0, error_hi = 0.0;
  std::size_t n = 0, succeeded = 0;
  double rate() const { return n ? static_cast<double>(succeeded) / static_cast<double>(n) : 0.0; }
};
/// `error` and `success` are parallel. Empty bins are left out.
std::vector<SuccessBin> SuccessAgainstError(std::span<const double> error, std::span<const bool> success,
                                            double bin_width);

}  // namespace mearm::stats
