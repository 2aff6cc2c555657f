#pragma once
// The paper's targets for s: the 12 objects of Table 5 at the pick height
// z = 12.73 cm, and the three bins of Table 2 (cm, base frame).
#include <array>
#include <string>

#include <Eigen/Core>

namespace mearm::testing {

struct PaperTarget {
  const char* name;
  double x_cm, y_cm, z_cm;
  Eigen::Vector3d p() const { return {x_cm, y_cm, z_cm}; }
};

constexpr double kPickHeightCm = 12.73;

inline const std::array<PaperTarget, 12>& PaperObjects() {
  static const std::array<PaperTarget, 12> k = {{
      {"M1", -10.99, 49.70, kPickHeightCm}, {"M2", -0.75, 53.72, kPickHeightCm},
      {"M3", -0.40, 42.01, kPickHeightCm},  {"M4", 8.08, 46.71, kPickHeightCm},
      {"H1", -8.31, 53.81, kPickHeightCm},  {"H2", -4.57, 47.58, kPickHeightCm},
      {"H3", 5.15, 53.38, kPickHeightCm},   {"H4", 11.74, 42.88, kPickHeightCm},
      {"B1", -10.08, 44.03, kPickHeightCm}, {"B2", 2.03, 48.57, kPickHeightCm},
      {"B3", 6.93, 41.11, kPickHeightCm},   {"B4", 12.15, 51.86, kPickHeightCm},
  }};
  return k;
}

inline const std::array<PaperTarget, 3>& PaperBins() {
  static const std::array<PaperTarget, 3> k = {{
      {"bin_red", -20, 35, 20}, {"bin_green", -20, 45, 20}, {"bin_blue", -20, 55, 20}}};
  return k;
}

}  // namespace mearm::testing
