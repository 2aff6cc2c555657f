#include "config/vision_config.h"

#include <fstream>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "config/yaml_reader.h"

namespace mearm::config {

namespace {

using Reader = YamlReader;

}  // namespace

vision::DetectionProfile LoadDetectionProfile(const std::string& path) {
  const Reader r(path);
  const YAML::Node root = r.LoadFile();
  r.RequireMap(root, "", {"name", "median_kernel_px", "min_area_px", "roi_px", "classes"});
  vision::DetectionProfile p;
  p.name = root["name"] ? root["name"].as<std::string>() : path;
  if (root["median_kernel_px"]) p.median_kernel_px = r.Integer(root["median_kernel_px"], "median_kernel_px");
  if (root["min_area_px"]) p.min_area_px = r.Integer(root["min_area_px"], "min_area_px");
  if (root["roi_px"]) {
    const auto v = r.Numbers(root["roi_px"], "roi_px", 4);
    p.roi_px = cv::Rect(static_cast<int>(v[0]), static_cast<int>(v[1]), static_cast<int>(v[2]), static_cast<int>(v[3]));
  }
  const YAML::Node classes = root["classes"];
  if (!classes || !classes.IsSequence()) r.Fail(root, "classes", "must be a list of colour classes");
  for (std::size_t i = 0; i < classes.size(); ++i) {
    const std::string f = "classes[" + std::to_string(i) + "]";
    const YAML::Node c = classes[i];
    r.RequireMap(c, f, {"name", "hue_deg", "s_min", "s_max", "v_min", "v_max"});
    vision::ColorClass cc;
    if (!c["name"]) r.Fail(c, f + ".name", "is required");
    cc.name = c["name"].as<std::string>();
    const YAML::Node hue = c["hue_deg"];
    if (!hue || !hue.IsSequence() || hue.size() == 0) r.Fail(c, f + ".hue_deg", "must be a list of [lo, hi] ranges");
    for (std::size_t k = 0; k < hue.size(); ++k) {
      const auto v = r.Numbers(hue[k], f + ".hue_deg[" + std::to_string(k) + "]", 2);
      cc.hue_deg.push_back({v[0], v[1]});
    }
    if (c["s_min"]) cc.s_min = r.Number(c["s_min"], f + ".s_min");
    if (c["s_max"]) cc.s_max = r.Number(c["s_max"], f + ".s_max");
    if (c["v_min"]) cc.v_min = r.Number(c["v_min"], f + ".v_min");
    if (c["v_max"]) cc.v_max = r.Number(c["v_max"], f + ".v_max");
    p.classes.push_back(cc);
  }
  try {
    p.Validate();
  } catch (const std::invalid_argument& e) {
    throw ConfigError(path + ": " + e.what());
  }
  return p;
}

vision::DetectionProfile ResolveDetectionProfile(const std::string& name_or_file) {
  if (auto p = vision::BuiltInProfile(name_or_file)) return *p;
  if (name_or_file.find('.') == std::string::npos && name_or_file.find('/') == std::string::npos) {
    throw ConfigError("profile '" + name_or_file + "' is neither built in (default, paper) nor a YAML file");
  }
  return LoadDetectionProfile(name_or_file);
}

vision::PinholeCamera LoadCameraCalibration(const std::string& path) {
  const Reader r(path);
  const YAML::Node root = r.LoadFile();
  r.RequireMap(root, "", {"width_px", "height_px", "fx_px", "fy_px", "cx_px", "cy_px", "distortion", "position_cm",
                    "rotation_B_C", "look_down"});
  vision::PinholeCamera c;
  for (const char* key : {"width_px", "height_px", "fx_px", "fy_px", "cx_px", "cy_px", "position_cm"}) {
    if (!root[key]) r.Fail(root, key, "is required");
  }
  c.width_px = r.Integer(root["width_px"], "width_px");
  c.height_px = r.Integer(root["height_px"], "height_px");
  c.fx_px = r.Number(root["fx_px"], "fx_px");
  c.fy_px = r.Number(root["fy_px"], "fy_px");
  c.cx_px = r.Number(root["cx_px"], "cx_px");
  c.cy_px = r.Number(root["cy_px"], "cy_px");
  if (root["distortion"]) {
    const auto d = r.Numbers(root["distortion"], "distortion", 5);
    std::copy(d.begin(), d.end(), c.distortion.begin());
  }
  const auto p = r.Numbers(root["position_cm"], "position_cm", 3);
  c.X_BC.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  Eigen::Matrix3d R;
  if (root["rotation_B_C"]) {
    const YAML::Node rot = root["rotation_B_C"];
    if (!rot.IsSequence() || rot.size() != 3) r.Fail(rot, "rotation_B_C", "must be 3 rows of 3 numbers");
    for (int i = 0; i < 3; ++i) {
      const auto row = r.Numbers(rot[i], "rotation_B_C[" + std::to_string(i) + "]", 3);
      for (int j = 0; j < 3; ++j) R(i, j) = row[j];
    }
  } else if (root["look_down"] && root["look_down"].as<bool>()) {
    R << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  } else {
    r.Fail(root, "rotation_B_C", "is required (or look_down: true)");
  }
  c.X_BC.linear() = R;
  try {
    c.Validate();
  } catch (const std::invalid_argument& e) {
    throw ConfigError(path + ": " + e.what());
  }
  return c;
}

void SaveCameraCalibration(const vision::PinholeCamera& c, const std::string& path) {
  std::ofstream out(path);
  out.precision(17);
  out << "# Camera calibration: intrinsics (px) and the camera's pose in the robot base frame (cm).\n"
      << "width_px: " << c.width_px << "\nheight_px: " << c.height_px << "\nfx_px: " << c.fx_px
      << "\nfy_px: " << c.fy_px << "\ncx_px: " << c.cx_px << "\ncy_px: " << c.cy_px << "\ndistortion: [";
  for (std::size_t i = 0; i < c.distortion.size(); ++i) out << (i ? ", " : "") << c.distortion[i];
  const Eigen::Vector3d p = c.X_BC.translation();
  out << "]\nposition_cm: [" << p.x() << ", " << p.y() << ", " << p.z() << "]\nrotation_B_C:\n";
  const Eigen::Matrix3d R = c.X_BC.linear();
  for (int i = 0; i < 3; ++i) out << "  - [" << R(i, 0) << ", " << R(i, 1) << ", " << R(i, 2) << "]\n";
  out.close();
  if (!out) throw ConfigError(path + ": cannot write the camera calibration there");
}

}  // namespace mearm::config
