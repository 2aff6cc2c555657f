#include "stats/bootstrap.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace mearm::stats {

double Quantile(std::vector<double> x, double q) {
  if (x.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(x.begin(), x.end());
  const double at = q * static_cast<double>(x.size() - 1);
  const std::size_t below = static_cast<std::size_t>(std::floor(at));
  const std::size_t above = std::min(below + 1, x.size() - 1);
  return x[below] + (at - static_cast<double>(below)) * (x[above] - x[below]);
}

BootstrapInterval ClusterBootstrap(int clusters, const std::function<double(const std::vector<int>&)>& statistic,
                                   std::uint64_t seed, int resamples, double level) {
  std::vector<int> picks(static_cast<std::size_t>(std::max(clusters, 0)));
  for (int i = 0; i < clusters; ++i) picks[static_cast<std::size_t>(i)] = i;
  BootstrapInterval out;
  out.estimate = out.lo = out.hi = statistic(picks);
  if (clusters < 2 || resamples < 2) return out;
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> any(0, clusters - 1);
  std::vector<double> figures;
  figures.reserve(static_cast<std::size_t>(resamples));
  for (int b = 0; b < resamples; ++b) {
    for (int& p : picks) p = any(rng);
    const double f = statistic(picks);
    if (std::isfinite(f)) figures.push_back(f);
  }
  if (figures.empty()) return out;
  out.lo = Quantile(figures, (1.0 - level) / 2.0);
  out.hi = Quantile(figures, 1.0 - (1.0 - level) / 2.0);
  return out;
}

}  // namespace mearm::stats
