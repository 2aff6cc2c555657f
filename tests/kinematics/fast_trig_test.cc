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
