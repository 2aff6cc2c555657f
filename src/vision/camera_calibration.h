#pragma once
/// @file
/// Calibrating a real overhead camera: intrinsics and lens distortion from
/// chessboard views (OpenCV's calibrateCamera), and the camera's pose over
/// the table from objects standing at known places (a layout), seen in one
/// frame (solvePnP on the blob centroids). What `mearm calibrate-camera`
/// writes, for `--calibration`.

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "vision/detector.h"
#include "vision/projection.h"
#include "vision/table_point.h"

namespace mearm::vision {

/// An object's known place: its colour and its centre on the table (B, cm).
struct PoseFit {
  PinholeCamera camera;  ///< the guess's intrinsics, the fitted pose X_BC
  /// (index into the known points, index into the detections).
  std::vector<std::pair<int, int>> matches;
  double rms_reprojection_px = 0.0;
  /// Each matched detection projected with the fitted camera against its known place.
  double rms_table_error_cm = 0.0, max_table_error_cm = 0.0;
};

/// Fits X_BC so that the detections' centroids (the axis midpoints of
/// cylinders `object_height_cm` tall) fall on their known places. `guess`
/// gives the intrinsics and a starting pose (a tape measure's: a camera
/// looking down from a measured point). The guess is first slid over the
/// table (±8 cm, 1 cm grid) to where most detections line up with known
/// places; then each detection is matched to the nearest known place of its
/// colour within `match_radius_cm`, one to one, fit, and matched again until
/// the matches hold. Throws std::invalid_argument when fewer than 4 match.
PoseFit FitCameraPose(const PinholeCamera& guess, const std::vector<Detection>& found,
                      const std::vector<TablePoint>& known, double object_height_cm, double match_radius_cm = 3.0);

struct IntrinsicsFit {
  PinholeCamera camera;  ///< fx, fy, cx, cy and k1, k2, p1, p2, k3; X_BC untouched (identity)
  double rms_reprojection_px = 0.0;
  int views_used = 0;  ///< views in which the whole board was found
};

/// Intrinsics from views of a chessboard with `inner_corners` (columns × rows
/// of inner corners) and squares `square_cm` wide. Views where the board is
/// not found whole are left out. Throws std::invalid_argument with fewer than
/// 3 usable views, or views of different sizes.
IntrinsicsFit CalibrateIntrinsics(const std::vector<cv::Mat>& views, cv::Size inner_corners, double square_cm);

}  // namespace mearm::vision
