#include "config/servo_config.h"

#include "config/yaml_reader.h"

namespace mearm::config {

std::array<sim::ServoParams, backend::kServoCount> LoadServoProfile(const std::string& path, const std::string& profile) {
  const YamlReader r(path);
  const YAML::Node root = r.LoadFile();
  const YAML::Node servos = r.Profile(root, profile, "servos");
  const std::string prefix = "profiles." + profile;
  static const char* kNames[backend::kServoCount] = {"base", "shoulder", "elbow", "gripper_pitch", "gripper"};
  r.RequireMap(servos, prefix, {kNames[0], kNames[1], kNames[2], kNames[3], kNames[4]});
  std::array<sim::ServoParams, backend::kServoCount> out;
  for (int i = 0; i < backend::kServoCount; ++i) {
    const std::string f = prefix + "." + kNames[i];
    const YAML::Node s = servos[kNames[i]];
    if (!s) r.Fail(servos, f, "is required");
    r.RequireMap(s, f, {"min_deg", "max_deg", "max_speed_deg_s", "resolution_deg", "deadband_deg", "backlash_deg"});
    double* fields[] = {&out[i].min_deg, &out[i].max_deg, &out[i].max_speed_deg_s, &out[i].resolution_deg,
                        &out[i].deadband_deg, &out[i].backlash_deg};
    const char* keys[] = {"min_deg", "max_deg", "max_speed_deg_s", "resolution_deg", "deadband_deg", "backlash_deg"};
    for (int k = 0; k < 6; ++k) {
      if (!s[keys[k]]) r.Fail(s, f + "." + keys[k], "is required");
      *fields[k] = r.Number(s[keys[k]], f + "." + keys[k]);
    }
    try {
      out[i].Validate(kNames[i]);
    } catch (const std::invalid_argument& e) {
      r.Fail(s, f, e.what());
    }
  }
  return out;
}

std::string ShippedServoConfigPath() { return std::string(MEARM_DATA_DIR) + "/models/mearm/servos.yaml"; }

}  // namespace mearm::config
