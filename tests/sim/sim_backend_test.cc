#include "sim/sim_backend.h"

#include <gtest/gtest.h>

#include "kinematics/arm_model.h"
#include "sim/scene.h"

namespace mearm::sim {
namespace {

TEST(SimBackend, LifeCycleAndErrors) {
  const auto twin = Twin::LoadFile(ResolveScenePath("paper12"));
  SimBackend b(twin.get(), NominalServos(kinematics::PaperArm()));
  EXPECT_EQ(b.name(), "sim");
  EXPECT_THROW(b.Arm({120, 93, -132, 30, 60}), backend::BackendError);
  b.Connect();
  EXPECT_THROW(b.Send({120, 93, -132, 30, 60}), backend::BackendError);
  b.Arm({120, 93, -132, 30, 60});
  EXPECT_TRUE(b.armed());
  b.Disarm();
  EXPECT_FALSE(b.armed());
}

TEST(SimBackend, ServosReachTheirTargetsInSimulatedTime) {
  const auto twin = Twin::LoadFile(ResolveScenePath("paper12"));
  twin->SetArmPose(HomePose(kinematics::PaperArm()));
  SimBackend b(twin.get(), NominalServos(kinematics::PaperArm()));
  b.Connect();
  b.Arm({120, 93, -132, 30, 60});
  const backend::ServoDegrees applied = b.Send({100, 70, -110, -60, 0});
  EXPECT_EQ(applied[0], 100);
  const double t0 = b.Read().time_s;
  b.Wait(1.0);
  const backend::ServoReadback r = b.Read();
  EXPECT_NEAR(r.time_s - t0, 1.0, 1e-9);
  EXPECT_NEAR(r.measured_deg[0], 100, 0.5);
  EXPECT_NEAR(r.measured_deg[1], 70, 0.5);
  EXPECT_NEAR(r.measured_deg[2], -110, 0.5);
  EXPECT_NEAR(r.measured_deg[3], -60, 1.0);
  EXPECT_NEAR(r.measured_deg[4], 20.0 / 3.0, 1.0);  // closed on nothing: the pads meet at 6.7° (sim::GripperDegToHalfGapM)
  EXPECT_EQ(twin->WarningCount(), 0) << twin->WarningSummary();
}

TEST(SimBackend, ClampsTargetsToTheServoTravel) {
  const auto twin = Twin::LoadFile(ResolveScenePath("paper12"));
  SimBackend b(twin.get(), NominalServos(kinematics::PaperArm()));
  b.Connect();
  b.Arm({120, 93, -132, 30, 60});
  const backend::ServoDegrees applied = b.Send({200, 10, -170, 90, 100});
  EXPECT_NEAR(applied[0], 160, 1e-9);
  EXPECT_NEAR(applied[1], 30, 1e-9);
  EXPECT_NEAR(applied[2], -160, 1e-9);
  EXPECT_NEAR(applied[3], 40, 1e-9);
  EXPECT_NEAR(applied[4], 90, 1e-9);  // the claw's whole travel (sim::NominalServos)
}

}  // namespace
}  // namespace mearm::sim
