#include "sim/servo_model.h"

#include <gtest/gtest.h>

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

TEST(ServoModel, RejectsUnusableParameters) {
  EXPECT_THROW(ServoModel(Servos({10, -10, 100, 0, 0, 0})), std::invalid_argument);
  EXPECT_THROW(ServoModel(Servos({-10, 10, 0, 0, 0, 0})), std::invalid_argument);
  EXPECT_THROW(ServoModel(Servos({-10, 10, 100, -1, 0, 0})), std::invalid_argument);
}

}  // namespace
}  // namespace mearm::sim
