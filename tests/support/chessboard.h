#pragma once
// Synthetic chessboard views of a known camera, for calibration tests.
#include <cmath>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace mearm::testing {

// A board of 9x6 inner corners (10x7 squares of 2.5 cm) on a light ground,
// seen by the camera K, dist from the pose (rvec, tvec) of the board in the
// camera frame (cm), drawn anti-aliased with every edge bent by the lens.
inline cv::Mat ChessboardView(const cv::Mat& K, const cv::Mat& dist, const cv::Vec3d& rvec, const cv::Vec3d& tvec,
                              cv::Size size = {640, 480}) {
  cv::Mat img(size, CV_8UC3, cv::Scalar(235, 235, 235));
  const double sq = 2.5;
  for (int r = -1; r < 6; ++r) {
    for (int c = -1; c < 9; ++c) {
      if (((r + c) & 1) == 0) continue;
      std::vector<cv::Point3d> corners;
      for (int e = 0; e < 4; ++e) {  // each edge sampled, so the distortion bends it
        for (int s = 0; s < 8; ++s) {
          const double t = s / 8.0;
          const double x[4] = {t, 1, 1 - t, 0}, y[4] = {0, t, 1, 1 - t};
          corners.emplace_back((c + x[e]) * sq, (r + y[e]) * sq, 0);
        }
      }
      std::vector<cv::Point2d> px;
      cv::projectPoints(corners, rvec, tvec, K, dist, px);
      std::vector<cv::Point> poly;
      for (const cv::Point2d& p : px) {
        poly.emplace_back(static_cast<int>(std::lround(p.x * 16)), static_cast<int>(std::lround(p.y * 16)));
      }
      cv::fillPoly(img, std::vector<std::vector<cv::Point>>{poly}, cv::Scalar(20, 20, 20), cv::LINE_AA, 4);
    }
  }
  return img;
}

// Eight views from different tilts and distances (the ones the tests use).
inline std::vector<std::pair<cv::Vec3d, cv::Vec3d>> ChessboardPoses() {
  return {{{0.05, 0.02, 0.0}, {-10, -6.5, 50}},  {{0.35, 0.0, 0.05}, {-12, -4, 55}}, {{-0.3, 0.1, 0.0}, {-8, -8, 48}},
          {{0.0, 0.35, -0.1}, {-11, -7, 52}},    {{0.1, -0.35, 0.2}, {-9, -5, 47}}, {{0.25, 0.25, 0.3}, {-10, -9, 56}},
          {{-0.25, -0.2, -0.2}, {-13, -6, 53}}, {{0.4, -0.15, 0.1}, {-9, -6, 51}}};
}

}  // namespace mearm::testing
