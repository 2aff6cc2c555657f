#include "config/servo_calibration.h"

#include <fstream>

#include <gtest/gtest.h>

#include "config/arm_config.h"

namespace mearm::config {
namespace {

TEST(ServoCalibration, ShippedFileIsTheDefaultCalibration) {
  const ServoCalibration shipped = LoadServoCalibration(ShippedServoCalibrationPath());
  const auto d = serial::DefaultCalibration();
  for (int i = 0; i < backend::kServoCount; ++i) {
    EXPECT_EQ(shipped[i].center_deg, d[i].center_deg) << i;
    EXPECT_EQ(shipped[i].center_us, d[i].center_us) << i;
    EXPECT_EQ(shipped[i].us_per_deg, d[i].us_per_deg) << i;
    EXPECT_EQ(shipped[i].direction, d[i].direction) << i;
  }
  // The initial pose's elbow, −132°: 1500 − 10 · 42 = 1080 µs, and back.
  EXPECT_DOUBLE_EQ(shipped[backend::kElbow].ToUs(-132), 1080);
  EXPECT_DOUBLE_EQ(shipped[backend::kElbow].ToDeg(1080), -132);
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
  EXPECT_NE(error(bad).find("joints.base.direction: must be 1 or -1"), std::string::npos) << error(bad);
  bad = ok;
  bad.replace(bad.find("center_us: 1500"), 15, "center_us: 15000");
  EXPECT_NE(error(bad).find("center_us"), std::string::npos);
  EXPECT_NE(error(bad).find("servo_calibration_bad.yaml"), std::string::npos);
  bad = ok.substr(0, ok.rfind("  gripper:"));
  EXPECT_NE(error(bad).find("joints.gripper: is required"), std::string::npos) << error(bad);
}

}  // namespace
}  // namespace mearm::config
