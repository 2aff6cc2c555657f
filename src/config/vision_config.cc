#include "config/vision_config.h"

#include <cstdio>
#include <sstream>

#include "io/atomic_file.h"

#include <fstream>
#include <set>
#include <sstream>

#include <optional>

#include "config/archive.h"

namespace mearm::config {

namespace {

// A detection profile file as written (hue in degrees, S and V in [0, 1]).
struct ColorClassFile {
  std::string name;
  std::vector<std::array<double, 2>> hue_deg;
  std::optional<double> s_min, s_max, v_min, v_max;
  template <typename A>
  void Serialize(A* a) {
    a->Visit(MEARM_NVP(name));
    a->Visit(MEARM_NVP(hue_deg));
    a->Visit(MEARM_NVP(s_min));
    a->Visit(MEARM_NVP(s_max));
    a->Visit(MEARM_NVP(v_min));
    a->Visit(MEARM_NVP(v_max));
  }
  void Validate() const {
    if (name.empty()) throw std::invalid_argument("name is required");
    if (hue_deg.empty()) throw std::invalid_argument("hue_deg must be a list of [lo, hi] ranges");
  }
};

struct DetectionProfileFile {
  std::optional<std::string> name;
  std::optional<int> median_kernel_px, min_area_px;
  std::optional<std::array<int, 4>> roi_px;  // x, y, width, height
  std::vector<ColorClassFile> classes;
  template <typename A>
  void Serialize(A* a) {
    a->Visit(MEARM_NVP(name));
    a->Visit(MEARM_NVP(median_kernel_px));
    a->Visit(MEARM_NVP(min_area_px));
    a->Visit(MEARM_NVP(roi_px));
    a->Visit(MEARM_NVP(classes));
  }
  void Validate() const {
    if (classes.empty()) throw std::invalid_argument("classes must be a list of colour classes");
  }
};

// A camera calibration file as written (px; the pose in the base frame, cm).
struct CameraFile {
  int width_px = 0, height_px = 0;
  double fx_px = 0, fy_px = 0, cx_px = 0, cy_px = 0;
  std::optional<std::array<double, 5>> distortion;
  std::array<double, 3> position_cm{};
  std::optional<std::array<std::array<double, 3>, 3>> rotation_B_C;
  std::optional<bool> look_down;
  template <typename A>
  void Serialize(A* a) {
    a->Visit(MEARM_NVP(width_px));
    a->Visit(MEARM_NVP(height_px));
    a->Visit(MEARM_NVP(fx_px));
    a->Visit(MEARM_NVP(fy_px));
    a->Visit(MEARM_NVP(cx_px));
    a->Visit(MEARM_NVP(cy_px));
    a->Visit(MEARM_NVP(distortion));
    a->Visit(MEARM_NVP(position_cm));
    a->Visit(MEARM_NVP(rotation_B_C));
    a->Visit(MEARM_NVP(look_down));
  }
};

// The camera fields a file must have (the rest are optional).
void RequireCameraKeys(const YamlSource& src, const YAML::Node& root) {
  if (!root.IsMap()) src.Fail(root, "", "must be a mapping");
  for (const char* key : {"width_px", "height_px", "fx_px", "fy_px", "cx_px", "cy_px", "position_cm"}) {
    if (!root[key]) src.Fail(root, key, "is required");
  }
  if (!root["rotation_B_C"] && !(root["look_down"] && root["look_down"].IsScalar() && root["look_down"].as<std::string>() == "true")) {
    src.Fail(root, "rotation_B_C", "is required (or look_down: true)");
  }
  if (root["rotation_B_C"] && root["look_down"]) {
    src.Fail(root["rotation_B_C"], "rotation_B_C", "and look_down both give the camera's rotation: keep one");
  }
}

// The camera looks at the table from above it: a pose below the table, or
// looking up, is a sign error (cm given as -cm, a transposed rotation).
void RequireAboveTheTable(const YamlSource& src, const YAML::Node& root, const vision::PinholeCamera& c) {
  if (!(c.X_BC.translation().z() > 0)) {
    src.Fail(root["position_cm"], "position_cm", "z = " + std::to_string(c.X_BC.translation().z()) +
                                                     " cm puts the camera at or below the table (z = 0): give its height above it");
  }
  if (!(c.X_BC.linear()(2, 2) < 0)) {
    src.Fail(root["rotation_B_C"] ? root["rotation_B_C"] : root, "rotation_B_C",
             "the camera's optical axis (its third column) points up, away from the table: check the rotation's sign or "
             "transpose");
  }
}

vision::PinholeCamera ToCamera(const CameraFile& f) {
  vision::PinholeCamera c;
  c.width_px = f.width_px;
  c.height_px = f.height_px;
  c.fx_px = f.fx_px;
  c.fy_px = f.fy_px;
  c.cx_px = f.cx_px;
  c.cy_px = f.cy_px;
  if (f.distortion) c.distortion = *f.distortion;
  c.X_BC.translation() = Eigen::Vector3d(f.position_cm[0], f.position_cm[1], f.position_cm[2]);
  Eigen::Matrix3d R;
  if (f.rotation_B_C) {
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) R(i, j) = (*f.rotation_B_C)[i][j];
    }
  } else {
    R << 1, 0, 0, 0, -1, 0, 0, 0, -1;  // looking straight down
  }
  c.X_BC.linear() = R;
  return c;
}

}  // namespace

vision::DetectionProfile LoadDetectionProfile(const std::string& path) {
  const DetectionProfileFile f = LoadYamlFile<DetectionProfileFile>(path);
  vision::DetectionProfile p;
  p.name = f.name.value_or(path);
  if (f.median_kernel_px) p.median_kernel_px = *f.median_kernel_px;
  if (f.min_area_px) p.min_area_px = *f.min_area_px;
  if (f.roi_px) p.roi_px = cv::Rect((*f.roi_px)[0], (*f.roi_px)[1], (*f.roi_px)[2], (*f.roi_px)[3]);
  for (const ColorClassFile& cf : f.classes) {
    vision::ColorClass cc;
    cc.name = cf.name;
    for (const auto& h : cf.hue_deg) cc.hue_deg.push_back({h[0], h[1]});
    if (cf.s_min) cc.s_min = *cf.s_min;
    if (cf.s_max) cc.s_max = *cf.s_max;
    if (cf.v_min) cc.v_min = *cf.v_min;
    if (cf.v_max) cc.v_max = *cf.v_max;
    p.classes.push_back(cc);
  }
  try {
    p.Validate();
  } catch (const std::invalid_argument& e) {
    throw ConfigError(path + ": " + e.what());
  }
  return p;
}

std::string DetectionProfileYaml(const vision::DetectionProfile& p) {
  auto num = [](double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.12g", v);
    return std::string(text);
  };
  std::ostringstream out;
  out << "# A detection profile: hue ranges in degrees, saturation and value in [0, 1]; earlier classes win overlaps.\n"
      << "name: " << p.name << "\nmedian_kernel_px: " << p.median_kernel_px << "\nmin_area_px: " << p.min_area_px << "\n";
  if (p.roi_px) out << "roi_px: [" << p.roi_px->x << ", " << p.roi_px->y << ", " << p.roi_px->width << ", " << p.roi_px->height << "]\n";
  out << "classes:\n";
  for (const vision::ColorClass& c : p.classes) {
    out << "  - name: " << c.name << "\n    hue_deg: [";
    for (std::size_t i = 0; i < c.hue_deg.size(); ++i) {
      out << (i ? ", " : "") << "[" << num(c.hue_deg[i].lo_deg) << ", " << num(c.hue_deg[i].hi_deg) << "]";
    }
    out << "]\n    s_min: " << num(c.s_min) << "\n    s_max: " << num(c.s_max) << "\n    v_min: " << num(c.v_min)
        << "\n    v_max: " << num(c.v_max) << "\n";
  }
  return out.str();
}

vision::DetectionProfile ResolveDetectionProfile(const std::string& name_or_file) {
  if (auto p = vision::BuiltInProfile(name_or_file)) return *p;
  if (name_or_file.find('.') == std::string::npos && name_or_file.find('/') == std::string::npos) {
    throw ConfigError("profile '" + name_or_file + "' is neither built in (default, paper) nor a YAML file");
  }
  return LoadDetectionProfile(name_or_file);
}

vision::PinholeCamera LoadCameraCalibration(const std::string& path) {
  const YamlSource src(path);
  const YAML::Node root = src.LoadFile();
  RequireCameraKeys(src, root);
  const vision::PinholeCamera c = ToCamera(ReadYaml<CameraFile>(src, root, ""));
  try {
    c.Validate();
  } catch (const std::invalid_argument& e) {
    throw ConfigError(path + ": " + e.what());
  }
  RequireAboveTheTable(src, root, c);
  return c;
}

void SaveCameraCalibration(const vision::PinholeCamera& c, const std::string& path) {
  std::ostringstream out;
  out.precision(17);
  out << "# Camera calibration: intrinsics (px) and the camera's pose in the robot base frame (cm).\n"
      << "width_px: " << c.width_px << "\nheight_px: " << c.height_px << "\nfx_px: " << c.fx_px
      << "\nfy_px: " << c.fy_px << "\ncx_px: " << c.cx_px << "\ncy_px: " << c.cy_px << "\ndistortion: [";
  for (std::size_t i = 0; i < c.distortion.size(); ++i) out << (i ? ", " : "") << c.distortion[i];
  const Eigen::Vector3d p = c.X_BC.translation();
  out << "]\nposition_cm: [" << p.x() << ", " << p.y() << ", " << p.z() << "]\nrotation_B_C:\n";
  const Eigen::Matrix3d R = c.X_BC.linear();
  for (int i = 0; i < 3; ++i) out << "  - [" << R(i, 0) << ", " << R(i, 1) << ", " << R(i, 2) << "]\n";
  try {
    io::WriteFileAtomically(path, out.str());
  } catch (const io::WriteError& e) {
    throw ConfigError(std::string("the camera calibration: ") + e.what());
  }
}

}  // namespace mearm::config
