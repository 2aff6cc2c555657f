#include "config/servo_calibration.h"

#include <cmath>

#include "config/yaml_reader.h"

namespace mearm::config {

ServoCalibration LoadServoCalibration(const std::string& path) {
  const YamlReader r(path);
  const YAML::Node root = r.LoadFile();
  r.RequireMap(root, "", {"joints"});
  const YAML::Node joints = root["joints"];
  static const char* kNames[backend::kServoCount] = {"base", "shoulder", "elbow", "gripper_pitch", "gripper"};
  r.RequireMap(joints, "joints", {kNames[0], kNames[1], kNames[2], kNames[3], kNames[4]});
  ServoCalibration c;
  for (int i = 0; i < backend::kServoCount; ++i) {
    const std::string f = std::string("joints.") + kNames[i];
    const YAML::Node j = joints[kNames[i]];
    if (!j) r.Fail(joints, f, "is required");
    r.RequireMap(j, f, {"center_deg", "center_us", "us_per_deg", "direction"});
    for (const char* key : {"center_deg", "center_us", "us_per_deg", "direction"}) {
      if (!j[key]) r.Fail(j, f + "." + key, "is required");
    }
    serial::JointCalibration& k = c[static_cast<std::size_t>(i)];
    k.center_deg = r.Number(j["center_deg"], f + ".center_deg");
    k.center_us = r.Number(j["center_us"], f + ".center_us");
    k.us_per_deg = r.Number(j["us_per_deg"], f + ".us_per_deg");
    k.direction = r.Integer(j["direction"], f + ".direction");
    if (k.center_us < 500 || k.center_us > 2500) r.Fail(j["center_us"], f + ".center_us", "must be a pulse in 500..2500 us");
    if (!(k.us_per_deg > 1 && k.us_per_deg < 30)) r.Fail(j["us_per_deg"], f + ".us_per_deg", "must be in (1, 30) us a degree");
    if (k.direction != 1 && k.direction != -1) r.Fail(j["direction"], f + ".direction", "must be 1 or -1");
  }
  return c;
}

std::string ShippedServoCalibrationPath() {
  return std::string(MEARM_DATA_DIR) + "/models/mearm/servo_calibration.yaml";
}

}  // namespace mearm::config
