// The model files a trial reads: error profiles, servo profiles, the servo
// calibration — loaded through the generic archive, errors named by file,
// line and field.
#include "trial/model_files.h"

#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "config/config_error.h"
#include "config/paths.h"
#include "kinematics/arm_model.h"

namespace mearm::trial {
namespace {

using config::ConfigError;
using config::ShippedErrorConfigPath;
using config::ShippedServoCalibrationPath;
using config::ShippedServoConfigPath;

std::string ReadAll(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}


TEST(ErrorConfig, ShippedProfilesLoadAndNameAServoProfile) {
  const sim::ErrorModel nominal = LoadErrorProfile(ShippedErrorConfigPath(), "nominal");
  EXPECT_EQ(nominal.servo_profile, "nominal");
  EXPECT_EQ(nominal.joint_offset_std_deg[0], 0.0);
  EXPECT_EQ(nominal.pixel_noise_std, 0.0);
  const sim::ErrorModel paper = LoadErrorProfile(ShippedErrorConfigPath(), "paper");
  EXPECT_EQ(paper.name, "paper");
  EXPECT_GT(paper.joint_offset_std_deg[0], 0.0);
  EXPECT_EQ(paper.lux[0], 500.0);  // the paper's 500–1000 lux
  EXPECT_EQ(paper.lux[1], 1000.0);
  EXPECT_NO_THROW(LoadServoProfile(ShippedServoConfigPath(), paper.servo_profile));
}

std::string ErrorOf(const std::string& yaml) {
  const std::string path = ::testing::TempDir() + "/errors_bad.yaml";
  std::ofstream(path) << yaml;
  try {
    LoadErrorProfile(path, "p");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ErrorConfig, BadFieldsAreNamedWithTheFile) {
  const std::string ok =
      "profiles:\n  p:\n    servo_profile: nominal\n    joint_offset_std_deg: [0, 0, 0, 0, 0]\n"
      "    arm: {joint_offset_deg: [0, 0, 0, 0, 0], link_delta_cm: [0, 0, 0, 0, 0], camera_offset_cm: [0, 0, 0],\n"
      "          camera_rotation_deg: [0, 0, 0], camera_focal_pct: 0, camera_principal_offset_px: [0, 0]}\n"
      "    link_length_std_cm: 0\n"
      "    camera: {position_std_cm: 0, rotation_std_deg: 0, focal_std_pct: 0, principal_point_std_px: 0}\n"
      "    pixel_noise_std: 0\n    camera_shake_std_deg: [0, 0]\n    lux: [750, 750]\n    color: {hue_std_deg: 0, saturation_std: 0, value_std: 0}\n";
  EXPECT_EQ(ErrorOf(ok), "");
  auto with = [&](const std::string& from, const std::string& to) {
    std::string s = ok;
    s.replace(s.find(from), from.size(), to);
    return ErrorOf(s);
  };
  EXPECT_NE(with("pixel_noise_std: 0", "pixel_noise_std: -2").find("pixel_noise_std"), std::string::npos);
  EXPECT_NE(with("lux: [750, 750]", "lux: [900, 600]").find("lux"), std::string::npos);
  EXPECT_NE(with("lux: [750, 750]", "lux: [750]").find("lux"), std::string::npos);
  EXPECT_NE(with("link_length_std_cm: 0", "link_length_std_cm: x").find("link_length_std_cm"), std::string::npos);
  EXPECT_NE(with("rotation_std_deg: 0,", "rotation_deg: 0,").find("rotation_deg"), std::string::npos);
  EXPECT_NE(with("    pixel_noise_std: 0\n", "").find("pixel_noise_std: is required (add `pixel_noise_std: 0`)"),
            std::string::npos);  // a file older than a field is told how to add it
  // The profile's own arm: every value finite and within what a built arm is off by.
  EXPECT_NE(with("joint_offset_deg: [0, 0, 0, 0, 0]", "joint_offset_deg: [0, 30, 0, 0, 0]")
                .find("arm.joint_offset_deg.shoulder must be a finite number within +-10 deg, got 30"),
            std::string::npos);
  EXPECT_NE(with("camera_focal_pct: 0", "camera_focal_pct: .nan").find("arm.camera_focal_pct"), std::string::npos);
  EXPECT_NE(with("camera_offset_cm: [0, 0, 0]", "camera_offset_cm: [0, 0]").find("camera_offset_cm"), std::string::npos);
  const std::string no_arm = with("    arm: {", "    not_arm: {");
  EXPECT_NE(no_arm.find("arm"), std::string::npos) << no_arm;
  const std::string missing = ErrorOf("profiles:\n  q: {}\n");
  EXPECT_NE(missing.find("profiles.p: no such entry (have: q)"), std::string::npos) << missing;
  EXPECT_NE(with("pixel_noise_std: 0", "pixel_noise_std: -2").find("errors_bad.yaml"), std::string::npos);
}



TEST(ServoCalibration, ShippedFileIsTheDefaultCalibration) {
  const auto shipped = LoadServoCalibration(ShippedServoCalibrationPath());
  const auto d = serial::DefaultCalibration();
  for (int i = 0; i < backend::kServoCount; ++i) {
    EXPECT_EQ(shipped[i].center_deg, d[i].center_deg) << i;
    EXPECT_EQ(shipped[i].center_us, d[i].center_us) << i;
    EXPECT_EQ(shipped[i].us_per_deg, d[i].us_per_deg) << i;
    EXPECT_EQ(shipped[i].direction, d[i].direction) << i;
  }
  // The initial pose's elbow, −132°: 1500 − 10 · 42 = 1080 µs, and back.
  EXPECT_DOUBLE_EQ(shipped[backend::Index(backend::Servo::kElbow)].ToUs(-132), 1080);
  EXPECT_DOUBLE_EQ(shipped[backend::Index(backend::Servo::kElbow)].ToDeg(1080), -132);
  serial::JointCalibration reversed = shipped[0];
  reversed.direction = -1;
  EXPECT_DOUBLE_EQ(reversed.ToUs(100), 1400);
  EXPECT_DOUBLE_EQ(reversed.ToDeg(1400), 100);
}

TEST(ServoCalibration, BadFieldsAreNamedWithTheFile) {
  const std::string path = ::testing::TempDir() + "/servo_calibration_bad.yaml";
  auto error = [&](const std::string& yaml) {
    std::ofstream(path) << yaml;
    try {
      LoadServoCalibration(path);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  std::string ok = "joints:\n";
  for (const char* j : {"base", "shoulder", "elbow", "gripper_pitch", "gripper"}) {
    ok += std::string("  ") + j + ": {center_deg: 90, center_us: 1500, us_per_deg: 10, direction: 1}\n";
  }
  EXPECT_EQ(error(ok), "");
  std::string bad = ok;
  bad.replace(bad.find("direction: 1"), 12, "direction: 2");
  EXPECT_NE(error(bad).find("joints.base: direction must be 1 or -1"), std::string::npos) << error(bad);
  bad = ok;
  bad.replace(bad.find("center_us: 1500"), 15, "center_us: 15000");
  EXPECT_NE(error(bad).find("center_us"), std::string::npos);
  EXPECT_NE(error(bad).find("servo_calibration_bad.yaml"), std::string::npos);
  bad = ok.substr(0, ok.rfind("  gripper:"));
  EXPECT_NE(error(bad).find("joints.gripper: is required"), std::string::npos) << error(bad);
}



TEST(ServoConfigFile, ShippedNominalProfileEqualsTheBuiltInNominalServos) {
  const auto shipped = LoadServoProfile(ShippedServoConfigPath(), "nominal");
  const auto built_in = sim::NominalServos(kinematics::PaperArm());
  for (int i = 0; i < backend::kServoCount; ++i) {
    EXPECT_DOUBLE_EQ(shipped[i].min_deg, built_in[i].min_deg) << i;
    EXPECT_DOUBLE_EQ(shipped[i].max_deg, built_in[i].max_deg) << i;
    EXPECT_DOUBLE_EQ(shipped[i].max_speed_deg_s, built_in[i].max_speed_deg_s) << i;
    EXPECT_EQ(shipped[i].resolution_deg, 0.0);
    EXPECT_EQ(shipped[i].backlash_deg, 0.0);
  }
  const auto arduino = LoadServoProfile(ShippedServoConfigPath(), "arduino");
  EXPECT_DOUBLE_EQ(arduino[backend::Index(backend::Servo::kBase)].resolution_deg, 1.0);
  EXPECT_DOUBLE_EQ(arduino[backend::Index(backend::Servo::kElbow)].deadband_deg, 0.4);
}

TEST(ServoConfigFile, ErrorsNameTheProfileServoAndField) {
  auto error = [](const std::string& text, const std::string& profile) {
    const std::string path = ::testing::TempDir() + "/servos.yaml";
    std::ofstream(path) << text;
    try {
      LoadServoProfile(path, profile);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string shipped = ReadAll(ShippedServoConfigPath());
  EXPECT_NE(error(shipped, "fast").find("profiles.fast: no such entry (have: nominal, arduino, paper, sourced)"), std::string::npos);
  EXPECT_NE(error("profiles:\n  p:\n    base: {min_deg: 1}\n", "p").find("profiles.p.base.max_deg: is required"),
            std::string::npos);
  EXPECT_NE(error("profiles: {p: {base: {min_deg: 10, max_deg: 0, max_speed_deg_s: 1, resolution_deg: 0, deadband_deg: 0, "
                  "backlash_deg: 0, stop_std_deg: 0}}}\n",
                  "p")
                .find("min_deg < max_deg"),
            std::string::npos);
}

}  // namespace
}  // namespace mearm::trial
