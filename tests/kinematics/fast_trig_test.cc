#include "kinematics/fast_trig.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace mearm::kinematics {
namespace {

TEST(SinCos, WithinTwoUlpOfTheLibrary) {
  std::mt19937_64 rng(41);
  std::uniform_real_distribution<double> u(-20.0, 20.0);
  double worst = 0;
  for (int k = 0; k < 1000000; ++k) {
    const double x = k < 1000 ? (k - 500) * 3.14159265358979323846 / 8 : u(rng);  // multiples of π/8 too
    double s, c;
    SinCos(x, &s, &c);
    worst = std::max({worst, std::abs(s - std::sin(x)), std::abs(c - std::cos(x))});
  }
  EXPECT_LE(worst, 2.3e-16);
}

TEST(SinCos, ExactAtZero) {
  double s, c;
  SinCos(0.0, &s, &c);
  EXPECT_EQ(s, 0.0);
  EXPECT_EQ(c, 1.0);
}

}  // namespace
}  // namespace mearm::kinematics

namespace mearm::kinematics {
namespace {

TEST(SinCosSmall, MatchesTheLibraryOnItsRange) {
  double worst = 0;
  for (int k = -100000; k <= 100000; ++k) {
    const double x = kSmallAngleMaxRad * k / 100000.0;
    double s, c;
    SinCosSmall(x, &s, &c);
    worst = std::max({worst, std::abs(s - std::sin(x)), std::abs(c - std::cos(x))});
  }
  EXPECT_LE(worst, 2.3e-16);
}

}  // namespace
}  // namespace mearm::kinematics

namespace mearm::kinematics {
namespace {

TEST(SinCosSmall2, EqualsTheScalarFormLaneByLane) {
  for (int k = -1000; k <= 1000; ++k) {
    const double a = kSmallAngleMaxRad * k / 1000.0, b = -0.5 * a;
    Double2 s, c;
    SinCosSmall2(Double2{a, b}, &s, &c);
    double sa, ca, sb, cb;
    SinCosSmall(a, &sa, &ca);
    SinCosSmall(b, &sb, &cb);
    ASSERT_EQ(s[0], sa);
    ASSERT_EQ(c[0], ca);
    ASSERT_EQ(s[1], sb);
    ASSERT_EQ(c[1], cb);
  }
}

}  // namespace
}  // namespace mearm::kinematics
