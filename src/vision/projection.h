#pragma once
/// @file
/// Pixel → table projection. Pixel coordinates (u right, v down, pixel
/// (0, 0)'s centre at (0, 0)); table coordinates in the robot base frame B,
/// cm, the table top at z = 0.

#include <array>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace mearm::vision {

/// The paper's linear mapping, x = ax·u + bx, y = ay·v + by (exact at one
/// plane only). Defaults: the mapping Table 5 fits.
struct LinearMapping {
  double ax_cm_per_px = 0.0625, bx_cm = -20.5;
  double ay_cm_per_px = -0.0625, by_cm = 59.0;
  Eigen::Vector2d PixelToTable(double u_px, double v_px) const {
    return {ax_cm_per_px * u_px + bx_cm, ay_cm_per_px * v_px + by_cm};
  }
};

/// A pinhole camera with OpenCV's distortion model. Camera frame C in the
/// OpenCV convention: x right, y down, z along the optical axis.
struct PinholeCamera {
  int width_px = 640, height_px = 480;
  double fx_px = 0, fy_px = 0, cx_px = 0, cy_px = 0;
  std::array<double, 5> distortion{};  ///< k1, k2, p1, p2, k3
  Eigen::Isometry3d X_BC = Eigen::Isometry3d::Identity();  ///< pose of C in B, translation in cm

  /// Where the ray through pixel (u, v) meets the plane z = plane_z_cm (B).
  /// Returns false when the ray is parallel to it or the plane is behind.
  bool PixelToPlane(double u_px, double v_px, double plane_z_cm, Eigen::Vector3d* p_B_cm) const;
  /// Pixel of a point given in B (cm); false when it is behind the camera.
  bool PointToPixel(const Eigen::Vector3d& p_B_cm, Eigen::Vector2d* uv_px) const;
  /// Throws std::invalid_argument naming the field.
  void Validate() const;
};

/// Table position (x, y) of an upright cylinder of `height_cm` from the
/// centroid of its blob. The blob is the silhouette (the top face and the
/// side the camera sees), whose centroid is, to first order, the image of the
/// axis midpoint: the ray is cut at z = height/2. False if it misses.
bool CylinderCentreOnTable(const PinholeCamera& camera, double u_px, double v_px, double height_cm,
                           Eigen::Vector2d* xy_cm);

/// A camera looking straight down from `position_cm` with image right = +x,
/// image down = −y (the paper's overhead camera), vertical field of view
/// `fovy_deg`, principal point at the image centre, no distortion.
PinholeCamera OverheadCamera(const Eigen::Vector3d& position_cm, double fovy_deg, int width_px, int height_px);

}  // namespace mearm::vision
