#include "sim/servo_model.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace mearm::sim {
namespace {

using backend::ServoDegrees;

std::array<ServoParams, 5> Servos(ServoParams p) {
  std::array<ServoParams, 5> s;
  s.fill(p);
  return s;
}

TEST(ServoModel, MovesAtItsSpeedAndStopsOnTarget) {
  ServoModel m(Servos({-90, 90, 100.0, 0, 0, 0}));
  m.Reset({0, 0, 0, 0, 0});
  m.SetTarget({50, -20, 0, 0, 0});
  for (int k = 0; k < 10; ++k) m.Advance(0.01);  // 0.1 s at 100 °/s
  EXPECT_NEAR(m.output()[0], 10.0, 1e-9);
  EXPECT_NEAR(m.output()[1], -10.0, 1e-9);
  for (int k = 0; k < 100; ++k) m.Advance(0.01);
  EXPECT_NEAR(m.output()[0], 50.0, 1e-9);
  EXPECT_NEAR(m.output()[1], -20.0, 1e-9);
}

TEST(ServoModel, QuantisesAndClampsCommands) {
  ServoModel m(Servos({-10.5, 90, 100.0, 1.0, 0, 0}));
  m.Reset({0, 0, 0, 0, 0});
  const ServoDegrees applied = m.SetTarget({12.4, 12.6, -30, 200, -10.4});
  EXPECT_EQ(applied[0], 12.0);
  EXPECT_EQ(applied[1], 13.0);
  EXPECT_EQ(applied[2], -10.0);  // clamped to −10.5, then onto the grid inside the travel
  EXPECT_EQ(applied[3], 90.0);
  EXPECT_EQ(applied[4], -10.0);
}

TEST(ServoModel, DeadbandLeavesSmallErrorsAlone) {
  ServoModel m(Servos({-90, 90, 100.0, 0, 2.0, 0}));
  m.Reset({0, 0, 0, 0, 0});
  m.SetTarget({0.8, 1.5, 0, 0, 0});
  for (int k = 0; k < 100; ++k) m.Advance(0.01);
  EXPECT_EQ(m.output()[0], 0.0);           // within ±1°: no motion
  EXPECT_NEAR(m.output()[1], 1.0, 1e-9);   // beyond: moves until within half the deadband
}

TEST(ServoModel, BacklashLagsOnReversal) {
  ServoModel m(Servos({-90, 90, 1000.0, 0, 0, 2.0}));
  m.Reset({0, 0, 0, 0, 0});
  m.SetTarget({10, 0, 0, 0, 0});
  for (int k = 0; k < 100; ++k) m.Advance(0.01);
  EXPECT_NEAR(m.output()[0], 9.0, 1e-9);  // the link trails the horn by half the play
  m.SetTarget({5, 0, 0, 0, 0});
  for (int k = 0; k < 100; ++k) m.Advance(0.01);
  EXPECT_NEAR(m.output()[0], 6.0, 1e-9);  // reversed: now it trails from the other side
}

// Back and forth between 0° and 20°, 400 motions: how far short of its
// target each stops (to 0.1°, the horn's step).
std::vector<double> Shortfalls(const ServoParams& p, std::uint64_t seed) {
  ServoModel m(Servos(p));
  m.Seed(seed);
  m.Reset({0, 0, 0, 0, 0});
  std::vector<double> out;
  for (int k = 0; k < 400; ++k) {
    const double target = k % 2 == 0 ? 20.0 : 0.0;
    m.SetTarget({target, 0, 0, 0, 0});
    for (int s = 0; s < 400; ++s) m.Advance(1e-4);
    out.push_back(std::abs(target - m.horn()[0]));
  }
  return out;
}

TEST(ServoModel, WhereALoadedServoStopsIsDrawnAtEachStartFromItsSeed) {
  const ServoParams fixed{-90, 90, 1000.0, 0, 2.0, 0, 0.0};
  for (double s : Shortfalls(fixed, 1)) EXPECT_TRUE(s > 0.9 - 1e-9 && s <= 1.0 + 1e-9) << s;  // half the band, always
  ServoParams spread = fixed;
  spread.stop_std_deg = 0.5;
  const std::vector<double> a = Shortfalls(spread, 1);
  double sum = 0, most = 0;
  for (double s : a) {
    EXPECT_GT(s, 0.9 - 1e-9);  // never nearer than half the band
    sum += s;
    most = std::max(most, s);
  }
  // 1° + |N(0, 0.5°)| has mean 1.399°; stopping at the first 0.1° step inside takes 0.05° off.
  EXPECT_NEAR(sum / a.size(), 1.349, 0.05);
  EXPECT_GT(most, 1.9);
  EXPECT_EQ(Shortfalls(spread, 1), a);  // the same seed: the same stops
  EXPECT_NE(Shortfalls(spread, 2), a);
}

TEST(ServoModel, RejectsUnusableParameters) {
  EXPECT_THROW(ServoModel(Servos({10, -10, 100, 0, 0, 0})), std::invalid_argument);
  EXPECT_THROW(ServoModel(Servos({-10, 10, 0, 0, 0, 0})), std::invalid_argument);
  EXPECT_THROW(ServoModel(Servos({-10, 10, 100, -1, 0, 0})), std::invalid_argument);
  EXPECT_THROW(ServoModel(Servos({-10, 10, 100, 0, 0, 0, -0.1})), std::invalid_argument);
  EXPECT_THROW(ServoModel(Servos({-10, 10, 100, 0, 0, 0, std::nan("")})), std::invalid_argument);
  EXPECT_THROW(ServoModel(Servos({-10, 10, 100, 0, 0, 0, 11})), std::invalid_argument);
  EXPECT_THROW(ServoModel(Servos({-10, 10, 100, 0, 0, 0, INFINITY})), std::invalid_argument);
  // Every range is bounded: a huge or infinite speed, resolution, band or play is refused, its ends held.
  EXPECT_THROW(ServoModel(Servos({-10, 10, INFINITY, 0, 0, 0})), std::invalid_argument);
  EXPECT_THROW(ServoModel(Servos({-10, 10, 10001, 0, 0, 0})), std::invalid_argument);
  EXPECT_THROW(ServoModel(Servos({-10, 10, 100, 10.5, 0, 0})), std::invalid_argument);
  EXPECT_THROW(ServoModel(Servos({-10, 10, 100, 0, 1e300, 0})), std::invalid_argument);
  EXPECT_THROW(ServoModel(Servos({-10, 10, 100, 0, 20.01, 0})), std::invalid_argument);
  EXPECT_THROW(ServoModel(Servos({-10, 10, 100, 0, 0, INFINITY})), std::invalid_argument);
  EXPECT_THROW(ServoModel(Servos({-10, 10, 100, 0, 0, std::nan("")})), std::invalid_argument);
  EXPECT_NO_THROW(ServoModel(Servos({-10, 10, 10000, 10, 20, 20})));
  EXPECT_NO_THROW(ServoModel(Servos({-10, 10, 100, 0, 0, 0, 10})));  // the range's ends hold
  EXPECT_NO_THROW(ServoModel(Servos({-10, 10, 100, 0, 0, 0, 0})));
}

}  // namespace
}  // namespace mearm::sim
