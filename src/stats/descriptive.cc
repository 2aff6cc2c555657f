#include "stats/descriptive.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace mearm::stats {

namespace {

void RequireFinite(std::span<const double> x, const char* what) {
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i])) {
      throw StatsError(std::string(what) + ": value " + std::to_string(i) + " is not finite");
    }
  }
}

}  // namespace

Summary Describe(std::span<const double> x) {
  if (x.empty()) throw StatsError("describe: no values");
  RequireFinite(x, "describe");
  Summary s;
  s.n = x.size();
  s.min = *std::min_element(x.begin(), x.end());
  s.max = *std::max_element(x.begin(), x.end());
  // Two passes: the mean, then squared deviations from it (no cancellation).
  double sum = 0.0;
  for (double v : x) sum += v;
  s.mean = sum / static_cast<double>(s.n);
  double ss = 0.0;
  for (double v : x) ss += (v - s.mean) * (v - s.mean);
  s.std = s.n > 1 ? std::sqrt(ss / static_cast<double>(s.n - 1)) : 0.0;
  return s;
}

double FractionBelow(std::span<const double> x, double threshold) {
  if (x.empty()) return 0.0;
  const auto below = std::count_if(x.begin(), x.end(), [&](double v) { return v < threshold; });
  return static_cast<double>(below) / static_cast<double>(x.size());
}

Histogram MakeHistogram(std::span<const double> x, double bin_width) {
  if (!(bin_width > 0.0) || !std::isfinite(bin_width)) throw StatsError("histogram: bin width must be positive");
  RequireFinite(x, "histogram");
  Histogram h;
  h.bin_width = bin_width;
  for (double v : x) {
    if (v < 0.0) throw StatsError("histogram: negative value " + std::to_string(v) + " (errors are magnitudes)");
    const auto k = static_cast<std::size_t>(std::floor(v / bin_width));
    if (k >= h.count.size()) h.count.resize(k + 1, 0);
    ++h.count[k];
  }
  h.density.resize(h.count.size());
  for (std::size_t k = 0; k < h.count.size(); ++k) {
    h.density[k] = static_cast<double>(h.count[k]) / (static_cast<double>(x.size()) * bin_width);
  }
  return h;
}

std::vector<SuccessBin> SuccessAgainstError(std::span<const double> error, std::span<const bool> success,
                                            double bin_width) {
  if (error.size() != success.size()) throw StatsError("success against error: the two columns differ in length");
  const Histogram h = MakeHistogram(error, bin_width);
  std::vector<SuccessBin> bins(h.count.size());
  for (std::size_t k = 0; k < bins.size(); ++k) {
    bins[k].error_lo = static_cast<double>(k) * bin_width;
    bins[k].error_hi = static_cast<double>(k + 1) * bin_width;
  }
  for (std::size_t i = 0; i < error.size(); ++i) {
    SuccessBin& b = bins[static_cast<std::size_t>(std::floor(error[i] / bin_width))];
    ++b.n;
    b.succeeded += success[i] ? 1 : 0;
  }
  std::erase_if(bins, [](const SuccessBin& b) { return b.n == 0; });
  return bins;
}

}  // namespace mearm::stats
