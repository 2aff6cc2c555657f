// Rendered scenes, detected: every object found with the right colour and its
// table position within 0.03 cm of the simulator's ground truth (the README's
// figure), no extras — on paper12, 20 seeded random layouts and "photos"
// (tinted and wooden tables, warm/cool light from dim to bright, camera noise).
#include <random>
#include <thread>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "kinematics/arm_model.h"
#include "sim/camera.h"
#include "sim/render/offscreen_renderer.h"
#include "sim/render/rendered_camera.h"
#include "sim/scene.h"
#include "sim/workspace.h"
#include "sim/sim_backend.h"
#include "vision/detector.h"

namespace mearm::sim {
namespace {


struct Frame {
  cv::Mat bgr;
  std::vector<ObjectState> truth;
  vision::PinholeCamera camera;
};

Frame RenderScene(Twin* twin) {
  twin->SetArmPose(HomePose(kinematics::PaperArm()));
  OffscreenRenderer renderer(twin->model(), 640, 480);
  Frame f;
  f.bgr = renderer.RenderBgr(twin->model(), twin->data(), "overhead");
  f.truth = twin->Objects();
  f.camera = CameraFromModel(twin->model(), twin->data(), "overhead", 640, 480);
  return f;
}

// The README: "within 0.03 cm of the truth".
constexpr double kTableErrorBoundCm = 0.03;

// Matches detections to the truth one to one; returns the worst error (cm).
double ExpectDetectedExactly(const Frame& f, const vision::DetectionProfile& profile, const std::string& what) {
  const vision::Detector detector(profile);
  const auto found = detector.Detect(f.bgr);
  EXPECT_EQ(found.size(), f.truth.size()) << what;
  std::vector<bool> used(found.size(), false);
  double worst = 0;
  for (const ObjectState& o : f.truth) {
    int best = -1;
    double best_d = 1e9;
    for (std::size_t i = 0; i < found.size(); ++i) {
      Eigen::Vector2d xy;
      if (used[i] || !vision::CylinderCentreOnTable(f.camera, found[i].u_px, found[i].v_px, 1.0, &xy)) continue;
      const double d = (xy - o.p_B_cm.head<2>()).norm();
      if (d < best_d) best_d = d, best = static_cast<int>(i);
    }
    if (best < 0) {
      ADD_FAILURE() << what << ": " << o.name << " not found";
      continue;
    }
    used[best] = true;
    EXPECT_EQ(found[best].color, o.color) << what << ": " << o.name;
    EXPECT_LT(best_d, kTableErrorBoundCm) << what << ": " << o.name;
    worst = std::max(worst, best_d);
  }
  return worst;
}

TEST(RenderedScenes, Paper12IsDetectedWithinAThirdOfAMillimetre) {
  const auto twin = Twin::LoadFile(ResolveScenePath("paper12"));
  const Frame f = RenderScene(twin.get());
  ASSERT_EQ(f.bgr.cols, 640);
  ASSERT_EQ(f.bgr.rows, 480);
  const double worst = ExpectDetectedExactly(f, vision::DefaultProfile(), "paper12");
  RecordProperty("paper12_worst_error_cm", std::to_string(worst));
  std::printf("  paper12: worst table error %.3f cm\n", worst);
}

TEST(RenderedScenes, TwentyRandomLayoutsAreDetectedWithinAThirdOfAMillimetre) {
  double worst = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const auto twin = LoadLayoutScene(RandomLayout(seed, kinematics::PaperArm()), "random");
    worst = std::max(worst, ExpectDetectedExactly(RenderScene(twin.get()), vision::DefaultProfile(),
                                                  "seed " + std::to_string(seed)));
  }
  std::printf("  20 random layouts: worst table error %.3f cm\n", worst);
}

TEST(RenderedScenes, PhotosWithTintedTablesLightAndNoise) {
  struct Look {
    const char* name;
    std::array<double, 3> table, light;
    double ambient;
  };
  const Look looks[] = {
      {"grey, neutral", {0.55, 0.55, 0.55}, {0.5, 0.5, 0.5}, 0.35},
      {"tinted blue-grey", {0.42, 0.47, 0.56}, {0.5, 0.5, 0.5}, 0.35},
      {"wooden", {0.62, 0.45, 0.28}, {0.5, 0.5, 0.5}, 0.35},
      {"warm light", {0.55, 0.55, 0.55}, {0.6, 0.45, 0.3}, 0.3},
      {"cool light", {0.55, 0.55, 0.55}, {0.35, 0.45, 0.6}, 0.3},
      {"dim (500 lux)", {0.55, 0.55, 0.55}, {0.2, 0.2, 0.2}, 0.15},
      {"bright (1000 lux)", {0.55, 0.55, 0.55}, {0.8, 0.8, 0.8}, 0.5},
  };
  cv::RNG noise(1234);
  int frames = 0;
  double worst = 0;
  for (const Look& look : looks) {
    for (std::uint64_t seed : {7, 8}) {
      Layout layout = RandomLayout(seed, kinematics::PaperArm());
      layout.appearance.table_rgb = look.table;
      layout.appearance.light_rgb = look.light;
      layout.appearance.ambient = look.ambient;
      const auto twin = LoadLayoutScene(layout, look.name);
      Frame f = RenderScene(twin.get());
      // Camera noise: Gaussian, sigma 4 of 255, seeded.
      cv::Mat n(f.bgr.size(), CV_16SC3);
      noise.fill(n, cv::RNG::NORMAL, 0, 4);
      cv::Mat noisy;
      f.bgr.convertTo(noisy, CV_16SC3);
      noisy += n;
      noisy.convertTo(f.bgr, CV_8UC3);
      worst = std::max(worst, ExpectDetectedExactly(f, vision::DefaultProfile(),
                                                    std::string(look.name) + ", seed " + std::to_string(seed)));
      ++frames;
    }
  }
  EXPECT_EQ(frames, 14);
  std::printf("  14 photos: worst table error %.3f cm\n", worst);
}

TEST(RenderedScenes, FastDetectorEqualsThePlainPipeline) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const auto twin = LoadLayoutScene(RandomLayout(seed, kinematics::PaperArm()), "random");
    const Frame f = RenderScene(twin.get());
    const auto a = vision::Detector(vision::DefaultProfile()).Detect(f.bgr);
    const auto b = vision::DetectPlainOpenCV(f.bgr, vision::DefaultProfile());
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].color, b[i].color);
      EXPECT_NEAR(a[i].u_px, b[i].u_px, 0.15);
      EXPECT_NEAR(a[i].v_px, b[i].v_px, 0.15);
      EXPECT_NEAR(a[i].area_px, b[i].area_px, 0.03 * b[i].area_px);
    }
  }
}

TEST(RenderedScenes, SegmentationGivesEachObjectItsBody) {
  const auto twin = Twin::LoadFile(ResolveScenePath("paper12"));
  ArmPose home;
  home.q_rad = kinematics::PaperArm().initial_q_rad;
  twin->SetArmPose(home);
  OffscreenRenderer renderer(twin->model(), 640, 480);
  const cv::Mat ids = renderer.RenderBodyIds(twin->model(), twin->data(), "overhead");
  const vision::PinholeCamera cam = CameraFromModel(twin->model(), twin->data(), "overhead", 640, 480);
  for (const ObjectState& o : twin->Objects()) {
    const cv::Mat mask = ids == o.body_id;
    const cv::Moments m = cv::moments(mask, true);
    EXPECT_GT(m.m00, 700) << o.name;
    EXPECT_LT(m.m00, 1100) << o.name;
    Eigen::Vector2d xy;
    ASSERT_TRUE(vision::CylinderCentreOnTable(cam, m.m10 / m.m00, m.m01 / m.m00, 1.0, &xy));
    EXPECT_LT((xy - o.p_B_cm.head<2>()).norm(), 0.1) << o.name;
  }
  // The table is a body too; nothing is left unlabelled inside the view.
  EXPECT_EQ(cv::countNonZero(ids == -1), 0);
}

// A renderer takes the contexts its thread's last renderer of the same
// assets left (a campaign's next trial): its frames, after that one's frames
// and a segmentation, and on another layout with another light, are the
// frames a renderer with contexts of its own (made on a fresh thread) gives,
// pixel for pixel.
TEST(RenderedScenes, AKeptRenderContextRendersAsAFreshOne) {
  auto render = [](Twin* twin, bool segment_first) {
    OffscreenRenderer r(twin->model(), 640, 480);
    if (segment_first) r.RenderBodyIds(twin->model(), twin->data(), "overhead");
    return std::make_pair(r.RenderBgr(twin->model(), twin->data(), "overhead"),
                          r.RenderBodyIds(twin->model(), twin->data(), "overhead"));
  };
  auto paper12 = Twin::LoadFile(ResolveScenePath("paper12"));
  paper12->SetArmPose(HomePose(kinematics::PaperArm()));
  Layout layout;
  layout.objects = {{"red", 3.0, 40.0}, {"blue", -6.0, 50.0}};
  auto other = LoadLayoutScene(layout, "two objects");
  other->SetArmPose(HomePose(kinematics::PaperArm()));
  mjModel* m = other->mutable_model();
  for (int i = 0; i < 3 * m->nlight; ++i) m->light_diffuse[i] *= 0.6f;
  std::vector<std::pair<cv::Mat, cv::Mat>> kept, fresh;
  kept.push_back(render(paper12.get(), true));
  const long made = OffscreenRenderer::ContextsMade();
  for (Twin* t : {other.get(), paper12.get()}) kept.push_back(render(t, true));
  EXPECT_EQ(OffscreenRenderer::ContextsMade(), made);  // both took the kept one
  for (Twin* t : {paper12.get(), other.get(), paper12.get()}) {
    std::thread([&] { fresh.push_back(render(t, false)); }).join();  // a thread's first renderer
  }
  for (std::size_t i = 0; i < kept.size(); ++i) {
    EXPECT_EQ(cv::norm(kept[i].first, fresh[i].first, cv::NORM_INF), 0.0) << "frame " << i;
    EXPECT_EQ(cv::countNonZero(kept[i].second != fresh[i].second), 0) << "segmentation " << i;
  }
  EXPECT_GT(cv::norm(kept[0].first, kept[1].first, cv::NORM_INF), 0.0);  // the layouts differ
}

// The camera mount's sway (errors.yaml camera_shake_std_deg): each frame the
// whole picture moves, every object together, by about the camera's height
// times the angle, along the axis asked for only; the calibration stays.
struct FrameShift {
  double x_cm = 0, y_cm = 0, spread_cm = 0;  // the objects' mean shift, and its spread among them
};

FrameShift ShiftOf(const cv::Mat& bgr, const std::vector<ObjectState>& truth, const vision::PinholeCamera& camera) {
  const auto found = vision::Detector(vision::DefaultProfile()).Detect(bgr);
  EXPECT_EQ(found.size(), truth.size());
  std::vector<Eigen::Vector2d> shifts;
  for (const vision::Detection& d : found) {
    Eigen::Vector2d xy;
    if (!vision::CylinderCentreOnTable(camera, d.u_px, d.v_px, 1.0, &xy)) continue;
    const ObjectState* nearest = nullptr;
    for (const ObjectState& o : truth) {
      if (!nearest || (xy - o.p_B_cm.head<2>()).norm() < (xy - nearest->p_B_cm.head<2>()).norm()) nearest = &o;
    }
    shifts.push_back(xy - nearest->p_B_cm.head<2>());
  }
  FrameShift f;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& v : shifts) mean += v / static_cast<double>(shifts.size());
  for (const auto& v : shifts) f.spread_cm = std::max(f.spread_cm, (v - mean).norm());
  f.x_cm = mean.x();
  f.y_cm = mean.y();
  return f;
}

double Std(const std::vector<double>& v) {
  double m = 0, s = 0;
  for (double x : v) m += x / static_cast<double>(v.size());
  for (double x : v) s += (x - m) * (x - m) / static_cast<double>(v.size());
  return std::sqrt(s);
}

TEST(RenderedScenes, CameraShakeMovesThePictureByItsSizeAlongItsAxisOnly) {
  const auto twin = Twin::LoadFile(ResolveScenePath("paper12"));
  twin->SetArmPose(HomePose(kinematics::PaperArm()));
  const vision::PinholeCamera calibration = CameraFromModel(twin->model(), twin->data(), "overhead", 640, 480);
  const std::vector<ObjectState> truth = twin->Objects();
  const int cam = mj_name2id(twin->model(), mjOBJ_CAMERA, "overhead");
  RenderedCamera still(twin.get());
  const cv::Mat reference = still.Capture();
  still.SetShake({0.0, 0.0}, 5);
  EXPECT_EQ(cv::norm(still.Capture(), reference, cv::NORM_INF), 0.0) << "zero sway must leave the frame alone";

  for (int axis = 0; axis < 2; ++axis) {
    std::array<double, 2> std_deg{0.0, 0.0};
    std_deg[axis] = 0.5;
    RenderedCamera shaken(twin.get()), again(twin.get());
    shaken.SetShake(std_deg, 11);
    again.SetShake(std_deg, 11);
    std::vector<double> along, across;
    for (int frame = 0; frame < 40; ++frame) {
      mj_forward(twin->model(), twin->data());
      const std::vector<mjtNum> before(twin->data()->cam_xmat + 9 * cam, twin->data()->cam_xmat + 9 * cam + 9);
      const cv::Mat bgr = shaken.Capture();
      const std::vector<mjtNum> after(twin->data()->cam_xmat + 9 * cam, twin->data()->cam_xmat + 9 * cam + 9);
      EXPECT_EQ(before, after) << "the camera is put back after each frame";
      if (frame < 3) {
        EXPECT_EQ(cv::norm(again.Capture(), bgr, cv::NORM_INF), 0.0) << "same seed, same frames";
      }
      const FrameShift f = ShiftOf(bgr, truth, calibration);
      EXPECT_LT(f.spread_cm, 0.12) << "every object moves together, frame " << frame;
      along.push_back(axis == 0 ? f.y_cm : f.x_cm);
      across.push_back(axis == 0 ? f.x_cm : f.y_cm);
    }
    // 0.5 deg at the camera's 51 cm above the objects' tops: 0.45 cm. 40 frames
    // hold the sample's std within about 11% (1 sigma) of it.
    std::printf("  sway 0.5 deg about camera %c: table shift std %.3f cm along, %.3f across\n", axis == 0 ? 'x' : 'y',
                Std(along), Std(across));
    EXPECT_GT(Std(along), 0.30) << "axis " << axis;
    EXPECT_LT(Std(along), 0.62) << "axis " << axis;
    EXPECT_LT(Std(across), 0.03) << "axis " << axis;
  }
}

TEST(RenderedScenes, CameraFromTheMjcfIsTheShippedOverheadCamera) {
  const auto twin = Twin::LoadFile(ResolveScenePath("paper12"));
  const vision::PinholeCamera a = CameraFromModel(twin->model(), twin->data(), "overhead", 640, 480);
  const vision::PinholeCamera b = vision::OverheadCamera({-0.5, 44, 52}, 32.2, 640, 480);
  EXPECT_NEAR(a.fy_px, b.fy_px, 1e-6);
  EXPECT_NEAR(a.cx_px, b.cx_px, 1e-9);
  EXPECT_LT((a.X_BC.matrix() - b.X_BC.matrix()).norm(), 1e-6);
  EXPECT_THROW(CameraFromModel(twin->model(), twin->data(), "nope", 640, 480), SimError);
}

TEST(RenderedScenes, UnknownCameraAndOversizedFramesAreErrors) {
  const auto twin = Twin::LoadFile(ResolveScenePath("paper12"));
  OffscreenRenderer renderer(twin->model(), 640, 480);
  EXPECT_THROW(renderer.RenderBgr(twin->model(), twin->data(), "nope"), RenderError);
  try {
    OffscreenRenderer big(twin->model(), 1920, 1080);
    FAIL();
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("offwidth"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mearm::sim
