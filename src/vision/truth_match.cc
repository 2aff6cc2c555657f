#include "vision/truth_match.h"

#include <algorithm>
#include <cmath>
#include <tuple>

namespace mearm::vision {

TruthComparison CompareWithTruth(const std::vector<TablePoint>& detected, const std::vector<TablePoint>& truth,
                                 double gate_cm) {
  std::vector<std::tuple<double, int, int>> pairs;  // (distance, detection, truth)
  for (std::size_t d = 0; d < detected.size(); ++d) {
    for (std::size_t t = 0; t < truth.size(); ++t) {
      if (detected[d].color != truth[t].color) continue;
      const double dist = (detected[d].xy_cm - truth[t].xy_cm).norm();
      if (dist <= gate_cm) pairs.emplace_back(dist, static_cast<int>(d), static_cast<int>(t));
    }
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<int> truth_of(detected.size(), -1);
  std::vector<bool> truth_used(truth.size(), false);
  for (const auto& [dist, d, t] : pairs) {
    if (truth_of[d] >= 0 || truth_used[t]) continue;
    truth_of[d] = t;
    truth_used[t] = true;
  }
  TruthComparison out;
  double sum2 = 0.0;
  for (std::size_t d = 0; d < detected.size(); ++d) {
    if (truth_of[d] < 0) {
      out.extra.push_back(static_cast<int>(d));
      continue;
    }
    const double e = (detected[d].xy_cm - truth[truth_of[d]].xy_cm).norm();
    out.matches.push_back({static_cast<int>(d), truth_of[d], e});
    sum2 += e * e;
    out.worst_error_cm = std::max(out.worst_error_cm, e);
  }
  for (std::size_t t = 0; t < truth.size(); ++t) {
    if (!truth_used[t]) out.missed.push_back(static_cast<int>(t));
  }
  if (!out.matches.empty()) out.rms_error_cm = std::sqrt(sum2 / static_cast<double>(out.matches.size()));
  return out;
}

}  // namespace mearm::vision
