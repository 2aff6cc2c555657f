#include "vision/camera_calibration.h"

#include "../support/chessboard.h"

#include <cmath>
#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace mearm::vision {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Paper Table 5's twelve objects.
std::vector<TablePoint> Paper12() {
  return {{"red", {-10.99, 49.7}},  {"red", {-0.75, 53.72}},  {"red", {-0.4, 42.01}},   {"red", {8.08, 46.71}},
          {"green", {-8.31, 53.81}}, {"green", {-4.57, 47.58}}, {"green", {5.15, 53.38}}, {"green", {11.74, 42.88}},
          {"blue", {-10.08, 44.03}}, {"blue", {2.03, 48.57}},   {"blue", {6.93, 41.11}},  {"blue", {11.18, 51.32}}};
}

// A camera over the table, 52 cm up, tilted and turned a little, with some barrel distortion.
PinholeCamera TrueCamera() {
  PinholeCamera c = OverheadCamera({-0.2, 44.6, 51.3}, 32.2, 640, 480);
  c.fx_px *= 1.01;
  c.distortion = {-0.08, 0.01, 0, 0, 0};
  c.X_BC.linear() = (Eigen::AngleAxisd(2.0 * kPi / 180, Eigen::Vector3d::UnitZ()) *
                     Eigen::AngleAxisd(1.5 * kPi / 180, Eigen::Vector3d::UnitX()))
                        .toRotationMatrix() *
                    c.X_BC.linear();
  return c;
}

// What the detector would report: each object's axis midpoint imaged, plus noise.
std::vector<Detection> Seen(const PinholeCamera& camera, const std::vector<TablePoint>& known, double noise_px,
                            unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, noise_px);
  std::vector<Detection> found;
  for (const TablePoint& k : known) {
    Eigen::Vector2d uv;
    EXPECT_TRUE(camera.PointToPixel({k.xy_cm.x(), k.xy_cm.y(), 0.5}, &uv));
    Detection d;
    d.color = k.color;
    d.u_px = uv.x() + (noise_px > 0 ? n(rng) : 0.0);
    d.v_px = uv.y() + (noise_px > 0 ? n(rng) : 0.0);
    found.push_back(d);
  }
  return found;
}

// The guess a tape measure gives: 4 cm off, looking straight down.
PinholeCamera Guess() {
  PinholeCamera g = TrueCamera();
  g.X_BC = OverheadCamera({2.5, 42.0, 53.5}, 32.2, 640, 480).X_BC;
  return g;
}

double AngleDeg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle() * 180 / kPi;
}

TEST(CameraPose, TheTrueCameraIsFoundFromTwelveObjectsAndARoughGuess) {
  const PinholeCamera truth = TrueCamera();
  const PoseFit fit = FitCameraPose(Guess(), Seen(truth, Paper12(), 0.0, 1), Paper12(), 1.0);
  EXPECT_EQ(fit.matches.size(), 12u);
  EXPECT_LT((fit.camera.X_BC.translation() - truth.X_BC.translation()).norm(), 1e-3);
  EXPECT_LT(AngleDeg(fit.camera.X_BC.linear(), truth.X_BC.linear()), 1e-3);
  EXPECT_LT(fit.rms_reprojection_px, 1e-3);
  EXPECT_LT(fit.max_table_error_cm, 1e-4);
}

TEST(CameraPose, PixelNoiseOfAFifthOfAPixelCostsUnderAMillimetreOnTheTable) {
  const PinholeCamera truth = TrueCamera();
  const PoseFit fit = FitCameraPose(Guess(), Seen(truth, Paper12(), 0.2, 7), Paper12(), 1.0);
  EXPECT_EQ(fit.matches.size(), 12u);
  EXPECT_LT((fit.camera.X_BC.translation() - truth.X_BC.translation()).norm(), 0.3);
  EXPECT_LT(AngleDeg(fit.camera.X_BC.linear(), truth.X_BC.linear()), 0.3);
  EXPECT_GT(fit.rms_reprojection_px, 0.05);
  EXPECT_LT(fit.rms_reprojection_px, 0.4);
  // Where the fitted camera puts every object, against where it is.
  for (const TablePoint& k : Paper12()) {
    Eigen::Vector2d uv;
    ASSERT_TRUE(truth.PointToPixel({k.xy_cm.x(), k.xy_cm.y(), 0.5}, &uv));
    Eigen::Vector3d p;
    ASSERT_TRUE(fit.camera.PixelToPlane(uv.x(), uv.y(), 0.5, &p));
    EXPECT_LT((p.head<2>() - k.xy_cm).norm(), 0.1) << k.color;
  }
}

TEST(CameraPose, AnUnrelatedLayoutIsRefusedNamingTheMatchCount) {
  std::vector<TablePoint> elsewhere = Paper12();
  for (TablePoint& k : elsewhere) k.xy_cm += Eigen::Vector2d(20, -15);  // a file for another table
  try {
    FitCameraPose(Guess(), Seen(TrueCamera(), Paper12(), 0.0, 1), elsewhere, 1.0);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("of 12 known objects matched"), std::string::npos) << e.what();
  }
}

TEST(CameraIntrinsics, AChessboardSeenFromEightViewsGivesFocalLengthCentreAndDistortion) {
  const cv::Mat K = (cv::Mat_<double>(3, 3) << 840, 0, 326, 0, 836, 236, 0, 0, 1);
  const cv::Mat dist = (cv::Mat_<double>(1, 5) << -0.12, 0.05, 0, 0, 0);
  std::vector<cv::Mat> views;
  for (const auto& [r, t] : testing::ChessboardPoses()) views.push_back(testing::ChessboardView(K, dist, r, t));
  views.push_back(cv::Mat(480, 640, CV_8UC3, cv::Scalar(128, 128, 128)));  // no board: left out
  const IntrinsicsFit fit = CalibrateIntrinsics(views, {9, 6}, 2.5);
  EXPECT_EQ(fit.views_used, 8);
  EXPECT_LT(fit.rms_reprojection_px, 0.5);
  EXPECT_NEAR(fit.camera.fx_px, 840, 840 * 0.01);
  EXPECT_NEAR(fit.camera.fy_px, 836, 836 * 0.01);
  EXPECT_NEAR(fit.camera.cx_px, 326, 4);
  EXPECT_NEAR(fit.camera.cy_px, 236, 4);
  EXPECT_NEAR(fit.camera.distortion[0], -0.12, 0.04);
  EXPECT_EQ(fit.camera.width_px, 640);
}

TEST(CameraIntrinsics, TooFewBoardsAreNamedWithTheFix) {
  std::vector<cv::Mat> blank(4, cv::Mat(480, 640, CV_8UC3, cv::Scalar(128, 128, 128)));
  try {
    CalibrateIntrinsics(blank, {9, 6}, 2.5);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("found in 0 of 4 views"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mearm::vision
