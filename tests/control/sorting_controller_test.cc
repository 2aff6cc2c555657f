// The sorting loop's protocol, apart from the physics: a backend that records
// every command and a camera that draws the objects still on the table.
#include "control/sorting_controller.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "kinematics/forward_kinematics.h"

namespace mearm::control {
namespace {

struct FakeObject {
  std::string color;
  Eigen::Vector2d xy_cm;
  bool on_table = true;
};

// Records commands; "picks" the object under the gripper when it closes at
// the grip angle, so the camera stops seeing it.
class RecordingBackend : public backend::ArmBackend {
 public:
  explicit RecordingBackend(std::vector<FakeObject>* world) : world_(world) {}
  std::string name() const override { return "recording"; }
  void Connect() override { log.push_back("connect"); connected = true; }
  void Arm(const backend::ServoDegrees& hold) override {
    log.push_back("arm");
    armed_ = true;
    last = hold;
  }
  void Disarm() override {
    log.push_back("disarm");
    armed_ = false;
  }
  bool armed() const override { return armed_; }
  backend::ServoDegrees Send(const backend::ServoDegrees& t) override {
    if (!armed_) throw backend::BackendError("not armed");
    if (t[backend::kGripper] < 45 && last[backend::kGripper] >= 45 && t[backend::kGripperPitch] < -50) {
      const kinematics::JointVector q(kinematics::DegToRad(t[0]), kinematics::DegToRad(t[1]), kinematics::DegToRad(t[2]));
      const Eigen::Vector3d s = kinematics::EndEffectorPosition(kinematics::PaperArm(), q);
      for (FakeObject& o : *world_) {
        if (o.on_table && (o.xy_cm - s.head<2>()).norm() < 0.5) {
          o.on_table = false;
          log.push_back("grab " + o.color);
        }
      }
    }
    last = t;
    sends.push_back(t);
    return t;
  }
  void Wait(double dt) override { time += dt; }
  backend::ServoReadback Read() const override { return {last, last, time}; }

  std::vector<std::string> log;
  std::vector<backend::ServoDegrees> sends;
  backend::ServoDegrees last{};
  double time = 0;
  bool connected = false;

 private:
  std::vector<FakeObject>* world_;
  bool armed_ = false;
};

class DrawingCamera : public backend::FrameSource {
 public:
  DrawingCamera(const std::vector<FakeObject>* world, const vision::PinholeCamera& cam) : world_(world), cam_(cam) {}
  std::string name() const override { return "drawing"; }
  cv::Mat Capture() override {
    ++captures;
    cv::Mat img(480, 640, CV_8UC3, cv::Scalar(128, 128, 128));
    for (const FakeObject& o : *world_) {
      if (!o.on_table) continue;
      Eigen::Vector2d uv;
      cam_.PointToPixel({o.xy_cm.x(), o.xy_cm.y(), 0.5}, &uv);
      const cv::Scalar bgr = o.color == "red" ? cv::Scalar(30, 30, 210) : o.color == "green" ? cv::Scalar(40, 170, 40)
                                                                                               : cv::Scalar(200, 60, 20);
      cv::circle(img, cv::Point(static_cast<int>(std::lround(uv.x())), static_cast<int>(std::lround(uv.y()))), 16, bgr,
                 cv::FILLED);
    }
    return img;
  }
  int captures = 0;

 private:
  const std::vector<FakeObject>* world_;
  vision::PinholeCamera cam_;
};

struct Rig {
  std::vector<FakeObject> world;
  vision::PinholeCamera cam = vision::OverheadCamera({-0.5, 44, 52}, 32.2, 640, 480);
  RecordingBackend backend{&world};
  DrawingCamera camera{&world, cam};
  vision::Detector detector{vision::DefaultProfile()};
  kinematics::ArmModel arm = kinematics::PaperArm();
  SortingResult Run(const SortingOptions& o = {}) {
    SortingController c(backend, camera, detector,
                        [this](double u, double v, Eigen::Vector2d* xy) {
                          return vision::CylinderCentreOnTable(cam, u, v, 1.0, xy);
                        },
                        arm, {}, o);
    return c.Run();
  }
};

TEST(SortingController, RedThenGreenThenBlueWithDetectionAfterEveryObject) {
  Rig rig;
  rig.world = {{"blue", {5, 45}}, {"green", {-5, 50}}, {"red", {0, 40}}, {"red", {8, 52}}, {"green", {-8, 42}}};
  const SortingResult r = rig.Run();
  ASSERT_EQ(r.routes.size(), 10u);
  const char* colors[] = {"red", "red", "green", "green", "blue"};
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(r.routes[2 * k].step, "pick");
    EXPECT_EQ(r.routes[2 * k + 1].step, "place");
    EXPECT_EQ(r.routes[2 * k].color, colors[k]) << "object " << k;
    EXPECT_EQ(r.routes[2 * k + 1].color, colors[k]);
    EXPECT_EQ(r.routes[2 * k + 1].target_cm, SortingOptions{}.bins_cm.at(colors[k]));
    EXPECT_NEAR(r.routes[2 * k].target_cm.z(), 12.73, 1e-12);
  }
  EXPECT_EQ(rig.camera.captures, 6);  // once per object, and once to see the table empty
  EXPECT_EQ(r.frames, 6);
  for (const FakeObject& o : rig.world) EXPECT_FALSE(o.on_table) << o.color;
  // Connect, arm at the initial pose, …, disarm; and the arm ends where it began.
  ASSERT_GE(rig.backend.log.size(), 3u);
  EXPECT_EQ(rig.backend.log.front(), "connect");
  EXPECT_EQ(rig.backend.log[1], "arm");
  EXPECT_EQ(rig.backend.log.back(), "disarm");
  const backend::ServoDegrees& end = rig.backend.sends.back();
  EXPECT_NEAR(end[0], 120, 0.5);
  EXPECT_NEAR(end[1], 93, 0.5);
  EXPECT_NEAR(end[2], -132, 0.5);
}

TEST(SortingController, StreamsOneIkIterationPerControlPeriod) {
  Rig rig;
  rig.world = {{"red", {0, 45}}};
  SortingOptions o;
  o.control_period_s = 0.05;
  const SortingResult r = rig.Run(o);
  ASSERT_EQ(r.routes.size(), 2u);
  const Route& pick = r.routes[0];
  EXPECT_GT(pick.iterations, 40);
  EXPECT_NEAR(pick.end_s - pick.start_s, pick.iterations * 0.05, 1e-9);
  // During the route the gripper arm stays up and the gripper open.
  for (int k = 0; k < pick.iterations; ++k) {
    EXPECT_EQ(rig.backend.sends[k][backend::kGripperPitch], 30);
    EXPECT_EQ(rig.backend.sends[k][backend::kGripper], 60);
  }
  // Then: lower, close, lift.
  EXPECT_EQ(rig.backend.sends[pick.iterations][backend::kGripperPitch], -60);
  EXPECT_EQ(rig.backend.sends[pick.iterations + 1][backend::kGripper], 30);
  EXPECT_EQ(rig.backend.sends[pick.iterations + 2][backend::kGripperPitch], 30);
}

TEST(SortingController, SkipsAnUnreachableObjectWithItsReason) {
  Rig rig;
  rig.arm.joint_limits_rad[2].lo = kinematics::DegToRad(-140);  // θ3 ≥ −140°: close objects out of reach
  rig.world = {{"red", {0, 31}}, {"green", {0, 48}}};
  const SortingResult r = rig.Run();
  ASSERT_EQ(r.skipped.size(), 1u);
  EXPECT_EQ(r.skipped[0].color, "red");
  EXPECT_NE(r.skipped[0].reason.find("joint_limit"), std::string::npos) << r.skipped[0].reason;
  ASSERT_EQ(r.routes.size(), 2u);
  EXPECT_EQ(r.routes[0].color, "green");
  EXPECT_TRUE(rig.world[0].on_table);
  EXPECT_FALSE(rig.world[1].on_table);
}

TEST(SortingController, AnEmptyTableEndsAtOnce) {
  Rig rig;
  const SortingResult r = rig.Run();
  EXPECT_TRUE(r.routes.empty());
  EXPECT_EQ(r.frames, 1);
  EXPECT_EQ(rig.backend.log.back(), "disarm");
}

}  // namespace
}  // namespace mearm::control
