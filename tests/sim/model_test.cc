// The MJCF arm against the kinematics library, the linkage, the gripper, and
// Menagerie's model check: random servo commands raise no MuJoCo warning.
#include <random>

#include <gtest/gtest.h>

#include "kinematics/analytic_ik.h"
#include "kinematics/forward_kinematics.h"
#include "sim/scene.h"
#include "sim/workspace.h"
#include "sim/twin.h"

namespace mearm::sim {
namespace {

using kinematics::DegToRad;
using kinematics::PaperArm;

std::string Path(const std::string& rel) { return std::string(MEARM_SOURCE_DIR) + "/" + rel; }

ArmPose Pose(double q1, double q2, double q3, double pitch_deg = 30, double gap_m = 0.02) {
  ArmPose p;
  p.q_rad = {DegToRad(q1), DegToRad(q2), DegToRad(q3)};
  p.gripper_pitch_rad = DegToRad(pitch_deg);
  p.finger_half_gap_m = gap_m;
  return p;
}

TEST(ArmModel, SiteSMatchesKinematicsFkOverRandomJoints) {
  const auto twin = Twin::LoadFile(Path("models/mearm/mearm.xml"));
  const kinematics::ArmModel arm = PaperArm();
  std::mt19937_64 rng(301);
  double worst_cm = 0;
  for (int k = 0; k < 2000; ++k) {
    ArmPose p;
    for (int i = 0; i < 3; ++i) {
      p.q_rad[i] = std::uniform_real_distribution<double>(arm.joint_limits_rad[i].lo, arm.joint_limits_rad[i].hi)(rng);
    }
    twin->SetArmPose(p);
    worst_cm = std::max(worst_cm, (twin->SitePositionCm("s") - kinematics::EndEffectorPosition(arm, p.q_rad)).norm());
  }
  EXPECT_LT(worst_cm, 0.01);  // 0.1 mm
}

TEST(ArmModel, JointRangesAreTheConfiguredLimits) {
  const auto twin = Twin::LoadFile(Path("models/mearm/mearm.xml"));
  const kinematics::ArmModel arm = PaperArm();
  const mjModel* m = twin->model();
  for (int i = 0; i < 3; ++i) {
    const int j = mj_name2id(m, mjOBJ_JOINT, ("theta" + std::to_string(i + 1)).c_str());
    ASSERT_GE(j, 0);
    EXPECT_EQ(m->jnt_limited[j], 1);
    EXPECT_NEAR(m->jnt_range[2 * j], arm.joint_limits_rad[i].lo, 1e-7);
    EXPECT_NEAR(m->jnt_range[2 * j + 1], arm.joint_limits_rad[i].hi, 1e-7);
  }
}

TEST(ArmModel, GripPointLies1123BelowSAtTheGrippingAngle) {
  // a4 = 9 + 10·cos 60° = 14 cm; the grip point 11.23 cm below s puts it at
  // 1.5 cm above the table when s is at the pick height 12.73 cm.
  const auto twin = Twin::LoadFile(Path("models/mearm/mearm.xml"));
  for (const ArmPose& p : {Pose(90, 60, -110, -60), Pose(120, 93, -132, -60), Pose(70, 50, -90, -60)}) {
    twin->SetArmPose(p);
    const Eigen::Vector3d d = twin->SitePositionCm("grip") - twin->SitePositionCm("s");
    EXPECT_NEAR(d.head<2>().norm(), 0.0, 1e-6);
    EXPECT_NEAR(d.z(), -11.23, 1e-6);
  }
}

TEST(ArmModel, LinkageHoldsUnderGravityAndLoad) {
  const auto twin = Twin::LoadFile(Path("scenes/paper12.xml"));
  twin->SetArmPose(Pose(100, 60, -110));
  twin->Step(1000);  // 2 s under gravity on the servos
  Eigen::Vector4d q = twin->ArmJointsRad();
  EXPECT_NEAR(kinematics::RadToDeg(q[1] + q[2] + q[3]), 0.0, 0.05);
  // A 2 N load hanging from the gripper.
  const int gripper = mj_name2id(twin->model(), mjOBJ_BODY, "gripper");
  twin->data()->xfrc_applied[6 * gripper + 2] = -2.0;
  twin->Step(1000);
  q = twin->ArmJointsRad();
  EXPECT_NEAR(kinematics::RadToDeg(q[1] + q[2] + q[3]), 0.0, 0.1);
  EXPECT_EQ(twin->WarningCount(), 0) << twin->WarningSummary();
}

// Picks the cylinder at (0, 45) cm with the grip point `offset_cm` beyond it
// along the arm (across the jaws' closing axis); returns the object's height
// after a 1 s lift.
double PickAndLift(double offset_cm, double* half_gap_m) {
  Layout layout;
  layout.objects = {{"red", 0.0, 45.0}};
  const auto twin = LoadLayoutScene(layout, "grip test");
  const kinematics::ArmModel arm = PaperArm();
  const kinematics::IkOptions o;
  const Eigen::Vector3d pick(0.0, 45.0 + offset_cm, 12.73), lift(0.0, 45.0 + offset_cm, 20.0);
  const Eigen::Vector3d q_pick = kinematics::SolveAnalytic(arm, pick, arm.initial_q_rad, o).q_rad;
  const Eigen::Vector3d q_lift = kinematics::SolveAnalytic(arm, lift, q_pick, o).q_rad;
  ArmPose p;
  p.q_rad = q_pick;
  p.gripper_pitch_rad = DegToRad(-60);
  p.finger_half_gap_m = 0.02;
  twin->SetArmPose(p);
  twin->Step(100);
  p.finger_half_gap_m = 0.0;  // close
  twin->SetServoTargets(p);
  twin->Step(250);
  *half_gap_m = twin->data()->qpos[twin->model()->jnt_qposadr[mj_name2id(twin->model(), mjOBJ_JOINT, "finger_left")]];
  for (int k = 1; k <= 500; ++k) {  // lift 7.3 cm in 1 s
    p.q_rad = q_pick + (q_lift - q_pick) * (k / 500.0);
    twin->SetServoTargets(p);
    twin->Step();
  }
  twin->Step(250);
  EXPECT_EQ(twin->WarningCount(), 0) << twin->WarningSummary();
  return twin->Objects()[0].p_B_cm.z();
}

TEST(ArmModel, GripperHoldsTheCylinderThroughALift) {
  double half_gap_m = 0;
  const double z_cm = PickAndLift(0.0, &half_gap_m);
  EXPECT_NEAR(half_gap_m, 0.01, 0.002);  // the pads stop on the 2 cm cylinder
  EXPECT_GT(z_cm, 6.0);                  // lifted with the gripper (from 0.5 cm)
}

TEST(ArmModel, AMissedCylinderStaysOnTheTable) {
  double half_gap_m = 0;
  const double z_cm = PickAndLift(2.2, &half_gap_m);  // grip point 2.2 cm past the object (its rim beyond the pads)
  EXPECT_LT(half_gap_m, 0.003);                       // closed on nothing
  EXPECT_LT(z_cm, 1.0);
}

TEST(ArmModel, RandomServoCommandsRaiseNoWarningOnEveryScene) {
  std::vector<std::unique_ptr<Twin>> scenes;
  scenes.push_back(Twin::LoadFile(Path("models/mearm/mearm.xml")));
  scenes.push_back(Twin::LoadFile(Path("scenes/paper12.xml")));
  for (std::uint64_t seed : {1, 2, 3}) scenes.push_back(LoadLayoutScene(RandomLayout(seed, PaperArm()), "random"));
  std::mt19937_64 rng(77);
  for (auto& twin : scenes) {
    const mjModel* m = twin->model();
    twin->SetArmPose(Pose(120, 93, -132));
    for (int step = 0; step < 500; ++step) {  // 1 s
      if (step % 25 == 0) {
        for (int a = 0; a < m->nu; ++a) {
          twin->data()->ctrl[a] =
              std::uniform_real_distribution<double>(m->actuator_ctrlrange[2 * a], m->actuator_ctrlrange[2 * a + 1])(rng);
        }
      }
      twin->Step();
    }
    EXPECT_EQ(twin->WarningCount(), 0) << twin->WarningSummary();
    EXPECT_TRUE(std::isfinite(twin->data()->qpos[0]));
  }
}

}  // namespace
}  // namespace mearm::sim
