#include "vision/camera_calibration.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace mearm::vision {

namespace {

cv::Mat CameraMatrix(const PinholeCamera& c) {
  return (cv::Mat_<double>(3, 3) << c.fx_px, 0, c.cx_px, 0, c.fy_px, c.cy_px, 0, 0, 1);
}

cv::Mat Distortion(const PinholeCamera& c) {
  cv::Mat d(1, 5, CV_64F);
  for (int i = 0; i < 5; ++i) d.at<double>(0, i) = c.distortion[static_cast<std::size_t>(i)];
  return d;
}

// One-to-one, nearest first: each detection to the closest known place of its colour.
std::vector<std::pair<int, int>> Match(const PinholeCamera& camera, const std::vector<Detection>& found,
                                       const std::vector<TablePoint>& known, double z_cm, double radius_cm) {
  struct Candidate {
    double d;
    int k, f;
  };
  std::vector<Candidate> candidates;
  for (int f = 0; f < static_cast<int>(found.size()); ++f) {
    Eigen::Vector3d p;
    if (!camera.PixelToPlane(found[f].u_px, found[f].v_px, z_cm, &p)) continue;
    for (int k = 0; k < static_cast<int>(known.size()); ++k) {
      if (known[k].color != found[f].color) continue;
      const double d = (p.head<2>() - known[k].xy_cm).norm();
      if (d < radius_cm) candidates.push_back({d, k, f});
    }
  }
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) { return a.d < b.d; });
  std::vector<bool> k_used(known.size()), f_used(found.size());
  std::vector<std::pair<int, int>> matches;
  for (const Candidate& c : candidates) {
    if (k_used[c.k] || f_used[c.f]) continue;
    k_used[c.k] = f_used[c.f] = true;
    matches.emplace_back(c.k, c.f);
  }
  std::sort(matches.begin(), matches.end());
  return matches;
}

// The table shift (1 cm grid, ±8 cm) that lines the most detections up with
// known places of their colour within 1.5 cm: how far off the guess is.
Eigen::Vector2d CoarseShift(const PinholeCamera& camera, const std::vector<Detection>& found,
                            const std::vector<TablePoint>& known, double z_cm) {
  std::vector<std::pair<Eigen::Vector2d, const std::string*>> seen;
  for (const Detection& d : found) {
    Eigen::Vector3d p;
    if (camera.PixelToPlane(d.u_px, d.v_px, z_cm, &p)) seen.emplace_back(p.head<2>(), &d.color);
  }
  Eigen::Vector2d best = Eigen::Vector2d::Zero();
  int best_count = -1;
  double best_sum = 0;
  for (int i = -8; i <= 8; ++i) {
    for (int j = -8; j <= 8; ++j) {
      const Eigen::Vector2d s(i, j);
      int count = 0;
      double sum = 0;
      for (const auto& [p, color] : seen) {
        double nearest = 1.5;
        for (const TablePoint& k : known) {
          if (k.color == *color) nearest = std::min(nearest, (p + s - k.xy_cm).norm());
        }
        if (nearest < 1.5) ++count, sum += nearest;
      }
      if (count > best_count || (count == best_count && sum < best_sum)) best = s, best_count = count, best_sum = sum;
    }
  }
  return best;
}

// solvePnP from `X_BC` (the current pose: B → C is its inverse); the fitted X_BC.
Eigen::Isometry3d SolvePose(const std::vector<cv::Point3d>& object, const std::vector<cv::Point2d>& image,
                            const cv::Mat& K, const cv::Mat& dist, const Eigen::Isometry3d& X_BC, cv::Mat* rvec,
                            cv::Mat* tvec) {
  const Eigen::Isometry3d X_CB = X_BC.inverse();
  cv::Mat R(3, 3, CV_64F);
  *tvec = cv::Mat(3, 1, CV_64F);
  for (int i = 0; i < 3; ++i) {
    tvec->at<double>(i) = X_CB.translation()[i];
    for (int j = 0; j < 3; ++j) R.at<double>(i, j) = X_CB.linear()(i, j);
  }
  cv::Rodrigues(R, *rvec);
  cv::solvePnP(object, image, K, dist, *rvec, *tvec, true, cv::SOLVEPNP_ITERATIVE);
  cv::Rodrigues(*rvec, R);
  Eigen::Isometry3d fitted = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 3; ++i) {
    fitted.translation()[i] = tvec->at<double>(i);
    for (int j = 0; j < 3; ++j) fitted.linear()(i, j) = R.at<double>(i, j);
  }
  return fitted.inverse();
}

// The fit's residuals, in pixels and on the table.
void SetResiduals(const std::vector<cv::Point3d>& object, const std::vector<cv::Point2d>& image, const cv::Mat& K,
                  const cv::Mat& dist, const cv::Mat& rvec, const cv::Mat& tvec, const std::vector<TablePoint>& known,
                  double z_cm, PoseFit* fit) {
  std::vector<cv::Point2d> reprojected;
  cv::projectPoints(object, rvec, tvec, K, dist, reprojected);
  double px2 = 0, cm2 = 0, cm_max = 0;
  for (std::size_t i = 0; i < fit->matches.size(); ++i) {
    px2 += std::pow(cv::norm(reprojected[i] - image[i]), 2);
    Eigen::Vector3d p;
    const double e = fit->camera.PixelToPlane(image[i].x, image[i].y, z_cm, &p)
                         ? (p.head<2>() - known[static_cast<std::size_t>(fit->matches[i].first)].xy_cm).norm()
                         : std::numeric_limits<double>::infinity();
    cm2 += e * e;
    cm_max = std::max(cm_max, e);
  }
  const double n = static_cast<double>(fit->matches.size());
  fit->rms_reprojection_px = std::sqrt(px2 / n);
  fit->rms_table_error_cm = std::sqrt(cm2 / n);
  fit->max_table_error_cm = cm_max;
}

}  // namespace

PoseFit FitCameraPose(const PinholeCamera& guess, const std::vector<Detection>& found,
                      const std::vector<TablePoint>& known, double object_height_cm, double match_radius_cm) {
  guess.Validate();
  const double z_cm = object_height_cm / 2;  // a silhouette's centroid: the axis midpoint
  PoseFit fit;
  fit.camera = guess;
  const cv::Mat K = CameraMatrix(guess), dist = Distortion(guess);
  // Start where the guess, shifted over the table, lines up best.
  const Eigen::Vector2d shift = CoarseShift(guess, found, known, z_cm);
  fit.camera.X_BC.translation().head<2>() += shift;
  for (int round = 0; round < 5; ++round) {
    const std::vector<std::pair<int, int>> matches = Match(fit.camera, found, known, z_cm, match_radius_cm);
    if (matches.size() < 4) {
      throw std::invalid_argument("camera pose: " + std::to_string(matches.size()) + " of " +
                                  std::to_string(known.size()) + " known objects matched a detection within " +
                                  std::to_string(match_radius_cm).substr(0, 3) +
                                  " cm (4 needed): check the layout, the lighting, and that the guessed pose is "
                                  "within a few cm");
    }
    if (round > 0 && matches == fit.matches) break;
    fit.matches = matches;
    std::vector<cv::Point3d> object;
    std::vector<cv::Point2d> image;
    for (const auto& [k, f] : matches) {
      object.emplace_back(known[k].xy_cm.x(), known[k].xy_cm.y(), z_cm);
      image.emplace_back(found[f].u_px, found[f].v_px);
    }
    cv::Mat rvec, tvec;
    fit.camera.X_BC = SolvePose(object, image, K, dist, fit.camera.X_BC, &rvec, &tvec);
    SetResiduals(object, image, K, dist, rvec, tvec, known, z_cm, &fit);
  }
  return fit;
}

IntrinsicsFit CalibrateIntrinsics(const std::vector<cv::Mat>& views, cv::Size inner_corners, double square_cm) {
  if (inner_corners.width < 2 || inner_corners.height < 2 || !(square_cm > 0)) {
    throw std::invalid_argument("chessboard: the inner corners must be at least 2x2 and the square size positive");
  }
  std::vector<cv::Point3f> board;
  for (int r = 0; r < inner_corners.height; ++r) {
    for (int c = 0; c < inner_corners.width; ++c) {
      board.emplace_back(static_cast<float>(c * square_cm), static_cast<float>(r * square_cm), 0.0f);
    }
  }
  std::vector<std::vector<cv::Point3f>> object;
  std::vector<std::vector<cv::Point2f>> image;
  cv::Size size;
  for (const cv::Mat& view : views) {
    if (view.empty()) continue;
    if (size.area() == 0) size = view.size();
    if (view.size() != size) {
      throw std::invalid_argument("chessboard: views of different sizes (" + std::to_string(view.cols) + "x" +
                                  std::to_string(view.rows) + " after " + std::to_string(size.width) + "x" +
                                  std::to_string(size.height) + "): calibrate at the size the camera will run at");
    }
    cv::Mat gray = view;
    if (view.channels() == 3) cv::cvtColor(view, gray, cv::COLOR_BGR2GRAY);
    std::vector<cv::Point2f> corners;
    if (!cv::findChessboardCorners(gray, inner_corners, corners,
                                   cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE)) {
      continue;
    }
    cv::cornerSubPix(gray, corners, cv::Size(5, 5), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 40, 0.01));
    object.push_back(board);
    image.push_back(corners);
  }
  if (image.size() < 3) {
    throw std::invalid_argument("chessboard: the whole board (" + std::to_string(inner_corners.width) + "x" +
                                std::to_string(inner_corners.height) + " inner corners) was found in " +
                                std::to_string(image.size()) + " of " + std::to_string(views.size()) +
                                " views (3 needed): check --corners and that the board is flat, lit and whole in view");
  }
  cv::Mat K, dist;
  std::vector<cv::Mat> rvecs, tvecs;
  IntrinsicsFit fit;
  // k3 held at 0, as for any lens short of a fisheye: free, it trades against the centre and k1.
  fit.rms_reprojection_px = cv::calibrateCamera(object, image, size, K, dist, rvecs, tvecs, cv::CALIB_FIX_K3);
  fit.views_used = static_cast<int>(image.size());
  fit.camera.width_px = size.width;
  fit.camera.height_px = size.height;
  fit.camera.fx_px = K.at<double>(0, 0);
  fit.camera.fy_px = K.at<double>(1, 1);
  fit.camera.cx_px = K.at<double>(0, 2);
  fit.camera.cy_px = K.at<double>(1, 2);
  for (int i = 0; i < 5; ++i) fit.camera.distortion[static_cast<std::size_t>(i)] = dist.at<double>(0, i);
  return fit;
}

}  // namespace mearm::vision
