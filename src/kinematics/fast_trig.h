#pragma once
/// @file
/// sin and cos together for the IK inner loop, built for latency: the angle
/// is reduced by π/32 (three-part Cody–Waite constant), the reduced angle
/// |r| ≤ π/64 goes through short Taylor polynomials (truncation below 5e-18)
/// and the result is rotated by a 64-entry table of sin/cos(kπ/32). Within
/// 2 ulp of std::sin/std::cos for |x| ≤ 1e4 rad.

#include <array>
#include <cmath>
#include <cstdint>

namespace mearm::kinematics {

namespace trig_detail {

struct Table {
  std::array<double, 64> sin{}, cos{};
  // The first quadrant from the library, the rest by exact symmetries, so
  // no entry carries more than k·(π − double(π))/32 ≤ 6e-17 of angle error.
  Table() {
    for (int k = 0; k < 64; ++k) {
      const int quadrant = k / 16, j = k % 16;
      const double s = std::sin(j * 3.14159265358979323846 / 32.0);
      const double c = j == 0 ? 1.0 : std::cos(j * 3.14159265358979323846 / 32.0);
      const double sq[4] = {s, c, -s, -c}, cq[4] = {c, -s, -c, s};
      sin[k] = sq[quadrant];
      cos[k] = cq[quadrant];
    }
  }
};

inline const Table& GetTable() {
  static const Table table;
  return table;
}

}  // namespace trig_detail

inline void SinCos(double x, double* sin_out, double* cos_out) {
  // π/32 in three parts; the first two have trailing zero bits so k·part is exact.
  constexpr double kInvStep = 10.185916357881302;  // 32/π
  constexpr double kStepA = 0.09817477042088285;
  constexpr double kStepB = 3.798187816439979e-12;
  constexpr double kStepC = 1.2639164054974691e-22;
  // Round to nearest by the 1.5·2^52 trick (exact for |x| < 2^45; no SSE4.1 needed).
  constexpr double kRound = 6755399441055744.0;
  static const trig_detail::Table& table = trig_detail::GetTable();
  const double k = (x * kInvStep + kRound) - kRound;
  const double r = ((x - k * kStepA) - k * kStepB) - k * kStepC;
  const double z = r * r;
  const double sr = r + r * z * (-1.0 / 6 + z * (1.0 / 120 + z * (-1.0 / 5040)));
  const double cr = 1.0 + z * (-0.5 + z * (1.0 / 24 + z * (-1.0 / 720 + z * (1.0 / 40320))));
  const int idx = static_cast<int>(static_cast<std::int64_t>(k) & 63);
  const double sa = table.sin[idx], ca = table.cos[idx];
  *sin_out = sa * cr + ca * sr;
  *cos_out = ca * cr - sa * sr;
}

/// Largest |x| SinCosSmall accepts.
constexpr double kSmallAngleMaxRad = 0.0625;

/// sin and cos of |x| ≤ kSmallAngleMaxRad: Taylor terms to x⁷ and x⁸
/// (truncation below 4e-17 and 3e-19), in Estrin's scheme for a short chain.
inline void SinCosSmall(double x, double* sin_out, double* cos_out) {
  const double z = x * x, z2 = z * z;
  *sin_out = x + (x * z) * ((-1.0 / 6 + z * (1.0 / 120)) + z2 * (-1.0 / 5040));
  *cos_out = (1.0 - 0.5 * z) + z2 * ((1.0 / 24 - z * (1.0 / 720)) + z2 * (1.0 / 40320));
}

/// Two doubles in one SSE2 register (GCC/Clang vector extension).
using Double2 = double __attribute__((vector_size(16)));

/// SinCosSmall on both lanes at once.
inline void SinCosSmall2(Double2 x, Double2* sin_out, Double2* cos_out) {
  const Double2 z = x * x, z2 = z * z;
  *sin_out = x + (x * z) * ((-1.0 / 6 + z * (1.0 / 120)) + z2 * (-1.0 / 5040));
  *cos_out = (1.0 - 0.5 * z) + z2 * ((1.0 / 24 - z * (1.0 / 720)) + z2 * (1.0 / 40320));
}

}  // namespace mearm::kinematics
