#include "trial/model_files.h"

#include <cstdio>

#include "config/archive.h"

namespace mearm::trial {

sim::ErrorModel LoadErrorProfile(const std::string& path, const std::string& profile) {
  sim::ErrorModel m;
  m.name = profile;
  return config::LoadYamlFile<sim::ErrorModel>(path, "profiles." + profile, config::Missing::kError, m);
}

std::array<sim::ServoParams, backend::kServoCount> LoadServoProfile(const std::string& path, const std::string& profile) {
  return config::LoadYamlFile<sim::ServoProfile>(path, "profiles." + profile, config::Missing::kError).servos;
}

std::array<serial::JointCalibration, backend::kServoCount> LoadServoCalibration(const std::string& path) {
  return config::LoadYamlFile<serial::ServoCalibration>(path, "joints", config::Missing::kError).joints;
}

sim::CameraMount LoadCameraMount(const std::string& path) {
  return config::LoadYamlFile<sim::CameraMount>(path, "", config::Missing::kError);  // Validate()d by the archive
}

std::string CameraMountYaml(const sim::CameraMount& mount) {
  auto num = [](double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.12g", v + 0.0);  // no "-0"
    return std::string(text);
  };
  const auto& p = mount.position_cm;
  return "# The twin's overhead camera: its centre in the base frame (cm), its vertical field of view, and its\n"
         "# rotation from looking straight down (image x along +x): R = Rz(yaw) Rx(tilt) Ry(roll).\n"
         "position_cm: [" + num(p[0]) + ", " + num(p[1]) + ", " + num(p[2]) + "]\nfovy_deg: " + num(mount.fovy_deg) +
         "\nyaw_deg: " + num(mount.yaw_deg) + "\ntilt_deg: " + num(mount.tilt_deg) + "\nroll_deg: " + num(mount.roll_deg) + "\n";
}

}  // namespace mearm::trial
