#pragma once
/// @file
/// Detection profiles and camera calibrations from YAML.

#include <string>

#include "config/arm_config.h"
#include "vision/color_profile.h"
#include "vision/projection.h"

namespace mearm::config {

/// A profile file:
///   name: my_table
///   median_kernel_px: 3
///   min_area_px: 100
///   roi_px: [72, 0, 568, 480]        # x, y, width, height (optional)
///   classes:
///     - {name: red, hue_deg: [[0, 18], [330, 360]], s_min: 0.4, v_min: 0.12}
/// Throws ConfigError naming the file, line and field.
vision::DetectionProfile LoadDetectionProfile(const std::string& path);

/// `profile` as a file LoadDetectionProfile reads (12 significant digits).
std::string DetectionProfileYaml(const vision::DetectionProfile& profile);

/// "default", "paper" or a YAML file.
vision::DetectionProfile ResolveDetectionProfile(const std::string& name_or_file);

/// A camera calibration file:
///   width_px: 640
///   height_px: 480
///   fx_px: 827.3
///   fy_px: 827.3
///   cx_px: 319.5
///   cy_px: 239.5
///   distortion: [k1, k2, p1, p2, k3]      # optional
///   position_cm: [-0.5, 44, 52]           # camera centre in the base frame
///   rotation_B_C: [[1,0,0],[0,-1,0],[0,0,-1]]   # or look_down: true
/// Throws ConfigError naming the file, line and field.
vision::PinholeCamera LoadCameraCalibration(const std::string& path);

/// Writes `camera` in the format LoadCameraCalibration reads (full
/// precision). Throws ConfigError when the file cannot be written.
void SaveCameraCalibration(const vision::PinholeCamera& camera, const std::string& path);

}  // namespace mearm::config
