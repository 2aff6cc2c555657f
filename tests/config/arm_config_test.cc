#include "config/arm_config.h"

#include <gtest/gtest.h>

namespace mearm::config {
namespace {

std::string ErrorOf(const std::string& yaml) {
  try {
    ParseArmConfig(yaml, "arm.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ArmConfig, ShippedFileEqualsBuiltInDefaults) {
  const ArmConfig shipped = LoadArmConfig(ShippedArmConfigPath());
  const kinematics::ArmModel d = kinematics::PaperArm();
  for (int i = 0; i < 4; ++i) {
    EXPECT_DOUBLE_EQ(shipped.model.dh[i].a_cm, d.dh[i].a_cm);
    EXPECT_NEAR(shipped.model.dh[i].alpha_rad, d.dh[i].alpha_rad, 1e-15);
    EXPECT_DOUBLE_EQ(shipped.model.dh[i].d_cm, d.dh[i].d_cm);
    EXPECT_DOUBLE_EQ(shipped.model.dh[i].theta_offset_rad, d.dh[i].theta_offset_rad);
  }
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(shipped.model.joint_limits_rad[i].lo, d.joint_limits_rad[i].lo, 1e-15);
    EXPECT_NEAR(shipped.model.joint_limits_rad[i].hi, d.joint_limits_rad[i].hi, 1e-15);
  }
  EXPECT_LT((shipped.model.initial_q_rad - d.initial_q_rad).norm(), 1e-15);
  EXPECT_DOUBLE_EQ(shipped.model.workspace.y_cm.lo, 20.0);
  const kinematics::IkOptions o;
  EXPECT_EQ(shipped.ik.solver, o.solver);
  EXPECT_DOUBLE_EQ(shipped.ik.kp, o.kp);
  EXPECT_DOUBLE_EQ(shipped.ik.kd, o.kd);
  EXPECT_DOUBLE_EQ(shipped.ik.tolerance_cm, o.tolerance_cm);
  EXPECT_EQ(shipped.ik.max_iterations, o.max_iterations);
  EXPECT_DOUBLE_EQ(shipped.ik.sv_cutoff, o.sv_cutoff);
  EXPECT_DOUBLE_EQ(shipped.ik.dls_damping, o.dls_damping);
  EXPECT_EQ(shipped.ik.max_step_cm, o.max_step_cm);
  EXPECT_EQ(shipped.ik.stall_iterations, o.stall_iterations);
  EXPECT_DOUBLE_EQ(shipped.ik.max_joint_step_deg, o.max_joint_step_deg);
}

TEST(ArmConfig, PartialFileOverridesOnlyWhatItNames) {
  const ArmConfig c = ParseArmConfig("dh:\n  - {a_cm: 4}\n  - {}\n  - {}\n  - {}\nik: {kp: 0.2}\n", "x.yaml");
  EXPECT_DOUBLE_EQ(c.model.dh[0].a_cm, 4.0);
  EXPECT_DOUBLE_EQ(c.model.dh[0].d_cm, 17.5);
  EXPECT_DOUBLE_EQ(c.model.dh[1].a_cm, 22.3);
  EXPECT_DOUBLE_EQ(c.ik.kp, 0.2);
  EXPECT_DOUBLE_EQ(c.ik.kd, 0.01);
}

TEST(ArmConfig, EmptyFileIsTheDefaults) {
  EXPECT_DOUBLE_EQ(ParseArmConfig("", "e.yaml").model.dh[2].a_cm, 31.5);
}

TEST(ArmConfig, UnknownKeyNamesFileLineAndKey) {
  const std::string e = ErrorOf("ik:\n  kp: 0.1\n  kpp: 0.2\n");
  EXPECT_NE(e.find("arm.yaml:3"), std::string::npos) << e;
  EXPECT_NE(e.find("ik.kpp"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key"), std::string::npos) << e;
}

TEST(ArmConfig, BadValuesAreNamed) {
  EXPECT_NE(ErrorOf("ik: {kp: fast}").find("ik.kp: must be a number, got 'fast'"), std::string::npos);
  EXPECT_NE(ErrorOf("joint_limits_deg: {theta2: [150, 30]}").find("joint_limits_deg.theta2"), std::string::npos);
  EXPECT_NE(ErrorOf("joint_limits_deg: {theta2: [30]}").find("must be [min, max]"), std::string::npos);
  EXPECT_NE(ErrorOf("dh: [{a_cm: 1}]").find("dh: must be a list of 4 DH rows"), std::string::npos);
  EXPECT_NE(ErrorOf("ik: {solver: newton}").find("unknown solver 'newton'"), std::string::npos);
  EXPECT_NE(ErrorOf("ik: {max_iterations: 2.5}").find("ik.max_iterations: must be an integer"), std::string::npos);
  EXPECT_NE(ErrorOf("ik: {tolerance_cm: 0}").find("tolerance_cm must be > 0"), std::string::npos);
  EXPECT_NE(ErrorOf("dh: [{a_cm: .nan}, {}, {}, {}]").find("dh[0].a_cm must be a finite number"), std::string::npos);
  EXPECT_NE(ErrorOf("[1, 2").find("not valid YAML"), std::string::npos);
}

TEST(ArmConfig, InitialPoseOutsideLimitsIsRejected) {
  const std::string e = ErrorOf("initial_pose_deg: [170, 93, -132]");
  EXPECT_NE(e.find("initial_pose_deg"), std::string::npos) << e;
  EXPECT_NE(e.find("outside joint_limits_deg"), std::string::npos) << e;
}

TEST(ArmConfig, MissingFileSaysSo) {
  try {
    LoadArmConfig("/nonexistent/arm.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/arm.yaml: cannot open"), std::string::npos);
  }
}

}  // namespace
}  // namespace mearm::config
