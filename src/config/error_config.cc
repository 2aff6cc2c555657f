#include "config/error_config.h"

#include "config/yaml_reader.h"

namespace mearm::config {

sim::ErrorModel LoadErrorProfile(const std::string& path, const std::string& profile) {
  const YamlReader r(path);
  const YAML::Node root = r.LoadFile();
  const YAML::Node n = r.Profile(root, profile, "error models");
  const std::string p = "profiles." + profile;
  const std::set<std::string> keys = {"servo_profile", "joint_offset_std_deg", "link_length_std_cm", "camera",
                                      "pixel_noise_std", "lux", "color"};
  r.RequireMap(n, p, keys);
  for (const std::string& k : keys) {
    if (!n[k]) r.Fail(n, p + "." + k, "is required");
  }
  sim::ErrorModel m;
  m.name = profile;
  try {
    m.servo_profile = n["servo_profile"].as<std::string>();
  } catch (const YAML::Exception&) {
    r.Fail(n["servo_profile"], p + ".servo_profile", "must be the name of a profile of servos.yaml");
  }
  const std::vector<double> offsets = r.Numbers(n["joint_offset_std_deg"], p + ".joint_offset_std_deg", 5);
  for (int i = 0; i < backend::kServoCount; ++i) m.joint_offset_std_deg[i] = offsets[i];
  m.link_length_std_cm = r.Number(n["link_length_std_cm"], p + ".link_length_std_cm");
  const YAML::Node cam = n["camera"];
  const std::set<std::string> cam_keys = {"position_std_cm", "rotation_std_deg", "focal_std_pct",
                                          "principal_point_std_px"};
  r.RequireMap(cam, p + ".camera", cam_keys);
  double* cam_fields[] = {&m.camera_position_std_cm, &m.camera_rotation_std_deg, &m.camera_focal_std_pct,
                          &m.camera_principal_std_px};
  int k = 0;
  for (const char* key : {"position_std_cm", "rotation_std_deg", "focal_std_pct", "principal_point_std_px"}) {
    if (!cam[key]) r.Fail(cam, p + ".camera." + key, "is required");
    *cam_fields[k++] = r.Number(cam[key], p + ".camera." + key);
  }
  m.pixel_noise_std = r.Number(n["pixel_noise_std"], p + ".pixel_noise_std");
  const std::vector<double> lux = r.Numbers(n["lux"], p + ".lux", 2);
  m.lux_min = lux[0];
  m.lux_max = lux[1];
  const YAML::Node color = n["color"];
  r.RequireMap(color, p + ".color", {"hue_std_deg", "saturation_std", "value_std"});
  double* color_fields[] = {&m.hue_std_deg, &m.saturation_std, &m.value_std};
  k = 0;
  for (const char* key : {"hue_std_deg", "saturation_std", "value_std"}) {
    if (!color[key]) r.Fail(color, p + ".color." + key, "is required");
    *color_fields[k++] = r.Number(color[key], p + ".color." + key);
  }
  try {
    m.Validate();
  } catch (const std::invalid_argument& e) {
    r.Fail(n, p, e.what());
  }
  return m;
}

std::string ShippedErrorConfigPath() { return std::string(MEARM_DATA_DIR) + "/models/mearm/errors.yaml"; }

}  // namespace mearm::config
