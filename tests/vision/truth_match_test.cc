#include "vision/truth_match.h"

#include <gtest/gtest.h>

namespace mearm::vision {
namespace {

TablePoint At(const char* color, double x, double y) { return {color, Eigen::Vector2d(x, y)}; }

TEST(TruthMatch, PairsTheClosestOfTheSameColourOnce) {
  // Two reds 3 cm apart, seen 0.1 and 0.2 cm off; a blue detection with no
  // blue object; a green object not seen.
  const std::vector<TablePoint> truth = {At("red", 0, 40), At("red", 3, 40), At("green", 10, 40)};
  const std::vector<TablePoint> seen = {At("red", 2.8, 40), At("red", 0.1, 40), At("blue", 0, 40)};
  const TruthComparison c = CompareWithTruth(seen, truth, 2.0);
  ASSERT_EQ(c.matches.size(), 2u);
  EXPECT_EQ(c.matches[0].detected, 0);
  EXPECT_EQ(c.matches[0].truth, 1);
  EXPECT_NEAR(c.matches[0].error_cm, 0.2, 1e-12);
  EXPECT_EQ(c.matches[1].truth, 0);
  EXPECT_NEAR(c.matches[1].error_cm, 0.1, 1e-12);
  EXPECT_EQ(c.extra, std::vector<int>{2});
  EXPECT_EQ(c.missed, std::vector<int>{2});
  EXPECT_NEAR(c.worst_error_cm, 0.2, 1e-12);
  EXPECT_NEAR(c.rms_error_cm, std::sqrt((0.04 + 0.01) / 2), 1e-12);
}

TEST(TruthMatch, APairBeyondTheGateIsNoMatch) {
  const TruthComparison c = CompareWithTruth({At("red", 0, 40)}, {At("red", 2.5, 40)}, 2.0);
  EXPECT_TRUE(c.matches.empty());
  EXPECT_EQ(c.extra.size(), 1u);
  EXPECT_EQ(c.missed.size(), 1u);
  EXPECT_EQ(c.rms_error_cm, 0.0);
}

}  // namespace
}  // namespace mearm::vision
