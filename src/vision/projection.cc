#include "vision/projection.h"

#include "core/units.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

namespace mearm::vision {

namespace {

// Undistorted normalised image coordinates of a pixel.
Eigen::Vector2d Normalised(const PinholeCamera& c, double u, double v) {
  const bool distorted = std::any_of(c.distortion.begin(), c.distortion.end(), [](double k) { return k != 0.0; });
  if (!distorted) return {(u - c.cx_px) / c.fx_px, (v - c.cy_px) / c.fy_px};
  const cv::Matx33d K(c.fx_px, 0, c.cx_px, 0, c.fy_px, c.cy_px, 0, 0, 1);
  const cv::Mat dist(1, 5, CV_64F, const_cast<double*>(c.distortion.data()));
  std::vector<cv::Point2d> in{{u, v}}, out;
  cv::undistortPoints(in, out, K, dist);
  return {out[0].x, out[0].y};
}

}  // namespace

bool PinholeCamera::PixelToPlane(double u_px, double v_px, double plane_z_cm, Eigen::Vector3d* p_B_cm) const {
  const Eigen::Vector2d n = Normalised(*this, u_px, v_px);
  const Eigen::Vector3d ray_B = X_BC.linear() * Eigen::Vector3d(n.x(), n.y(), 1.0);
  const Eigen::Vector3d o_B = X_BC.translation();
  if (std::abs(ray_B.z()) < 1e-12) return false;
  const double t = (plane_z_cm - o_B.z()) / ray_B.z();
  if (!(t > 0.0)) return false;
  *p_B_cm = o_B + t * ray_B;
  return true;
}

bool PinholeCamera::PointToPixel(const Eigen::Vector3d& p_B_cm, Eigen::Vector2d* uv_px) const {
  const Eigen::Vector3d p_C = X_BC.inverse() * p_B_cm;
  if (!(p_C.z() > 0.0)) return false;
  const cv::Matx33d K(fx_px, 0, cx_px, 0, fy_px, cy_px, 0, 0, 1);
  const cv::Mat dist(1, 5, CV_64F, const_cast<double*>(distortion.data()));
  std::vector<cv::Point3d> in{{p_C.x(), p_C.y(), p_C.z()}};
  std::vector<cv::Point2d> out;
  cv::projectPoints(in, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, dist, out);
  *uv_px = {out[0].x, out[0].y};
  return true;
}

void PinholeCamera::Validate() const {
  auto fail = [](const std::string& w) { throw std::invalid_argument("camera: " + w); };
  if (width_px <= 0 || height_px <= 0 || width_px > 16384 || height_px > 16384) {
    fail("width_px and height_px must be in 1..16384");
  }
  const double longest = std::max(width_px, height_px);
  if (!(fx_px > 0 && fy_px > 0 && fx_px <= 100 * longest && fy_px <= 100 * longest)) {
    fail("fx_px and fy_px must be in (0, 100 x the image's longest side]");
  }
  if (!(std::abs(cx_px - 0.5 * width_px) <= width_px && std::abs(cy_px - 0.5 * height_px) <= height_px)) {
    fail("cx_px and cy_px must lie within an image width and height of the image's centre");
  }
  for (std::size_t i = 0; i < distortion.size(); ++i) {
    if (!(std::abs(distortion[i]) <= 1000)) {
      char value[32];
      std::snprintf(value, sizeof value, "%g", distortion[i]);
      fail("distortion[" + std::to_string(i) + "] " + value + " must be a number within +-1000 (a real lens's are well under 10)");
    }
  }
  if (!X_BC.translation().allFinite() || X_BC.translation().norm() > 1000) {
    fail("position_cm must be finite and within 10 m of the robot");
  }
  const Eigen::Matrix3d R = X_BC.linear();
  if (((R * R.transpose()) - Eigen::Matrix3d::Identity()).norm() > 1e-6 || R.determinant() < 0) {
    fail("rotation_B_C must be a rotation matrix (orthonormal, det +1)");
  }
}

bool CylinderCentreOnTable(const PinholeCamera& camera, double u_px, double v_px, double height_cm,
                           Eigen::Vector2d* xy_cm) {
  Eigen::Vector3d p;
  if (!camera.PixelToPlane(u_px, v_px, 0.5 * height_cm, &p)) return false;
  *xy_cm = p.head<2>();
  return true;
}

PinholeCamera OverheadCamera(const Eigen::Vector3d& position_cm, double fovy_deg, int width_px, int height_px) {
  PinholeCamera c;
  c.width_px = width_px;
  c.height_px = height_px;
  c.fy_px = 0.5 * height_px / std::tan(0.5 * DegToRad(fovy_deg));
  c.fx_px = c.fy_px;
  // Pixel (0, 0)'s centre at (0, 0): the optical axis passes the image centre.
  c.cx_px = 0.5 * width_px - 0.5;
  c.cy_px = 0.5 * height_px - 0.5;
  Eigen::Matrix3d R;  // OpenCV axes in B: x → +x, y (image down) → −y, z (optical) → −z
  R << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  c.X_BC.linear() = R;
  c.X_BC.translation() = position_cm;
  return c;
}

}  // namespace mearm::vision
