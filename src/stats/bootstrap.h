#pragma once
/// @file
/// Intervals with the cluster as the unit (a campaign's trial, whose routes
/// share one layout and one draw of the errors): the percentile bootstrap
/// over clusters drawn with replacement (Efron & Tibshirani 1993, ch. 13;
/// Field & Welsh 2007 for clustered data). Seeded: the same seed, the same
/// interval.

#include <cstdint>
#include <functional>
#include <vector>

namespace mearm::stats {

struct BootstrapInterval {
  double estimate = 0;  ///< the statistic on the clusters as they are
  double lo = 0, hi = 0;
};

/// `statistic(picks)`: the figure computed from the clusters `picks` (indices
/// into 0..clusters-1, repeats allowed). `resamples` draws of `clusters`
/// clusters each; the interval holds the middle `level` of their figures.
/// One cluster (or none) gives lo = hi = the estimate.
BootstrapInterval ClusterBootstrap(int clusters, const std::function<double(const std::vector<int>&)>& statistic,
                                   std::uint64_t seed, int resamples = 2000, double level = 0.95);

/// The q-quantile (0..1) of `x` by linear interpolation between order
/// statistics (Hyndman & Fan type 7, R's default); NaN for no values.
double Quantile(std::vector<double> x, double q);

}  // namespace mearm::stats
