#include "config/error_config.h"

#include <fstream>

#include <gtest/gtest.h>

#include "config/arm_config.h"
#include "config/servo_config.h"

namespace mearm::config {
namespace {

TEST(ErrorConfig, ShippedProfilesLoadAndNameAServoProfile) {
  const sim::ErrorModel nominal = LoadErrorProfile(ShippedErrorConfigPath(), "nominal");
  EXPECT_EQ(nominal.servo_profile, "nominal");
  EXPECT_EQ(nominal.joint_offset_std_deg[0], 0.0);
  EXPECT_EQ(nominal.pixel_noise_std, 0.0);
  const sim::ErrorModel paper = LoadErrorProfile(ShippedErrorConfigPath(), "paper");
  EXPECT_EQ(paper.name, "paper");
  EXPECT_GT(paper.joint_offset_std_deg[0], 0.0);
  EXPECT_EQ(paper.lux_min, 500.0);  // the paper's 500–1000 lux
  EXPECT_EQ(paper.lux_max, 1000.0);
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
      "    link_length_std_cm: 0\n"
      "    camera: {position_std_cm: 0, rotation_std_deg: 0, focal_std_pct: 0, principal_point_std_px: 0}\n"
      "    pixel_noise_std: 0\n    lux: [750, 750]\n    color: {hue_std_deg: 0, saturation_std: 0, value_std: 0}\n";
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
  EXPECT_NE(with("    pixel_noise_std: 0\n", "").find("pixel_noise_std: is required"), std::string::npos);
  const std::string missing = ErrorOf("profiles:\n  q: {}\n");
  EXPECT_NE(missing.find("profiles.p: no such profile (have: q)"), std::string::npos) << missing;
  EXPECT_NE(with("pixel_noise_std: 0", "pixel_noise_std: -2").find("errors_bad.yaml"), std::string::npos);
}

}  // namespace
}  // namespace mearm::config
