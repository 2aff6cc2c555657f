#pragma once
/// @file
/// The paper's colour-sorting loop over any backend: start in the initial
/// pose; read a frame and detect; take the next object in colour order;
/// stream the PD-PIJ path to the servos one iteration per control period;
/// lower the gripper arm (+30° → −60°), close, lift; carry to the colour's
/// bin, lower, release, lift; detect again; stop when nothing is left, and
/// return to the initial pose. An object it cannot reach is skipped with the
/// reason, never a crash.

#include <functional>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "backend/arm_backend.h"
#include "backend/frame_source.h"
#include "kinematics/arm_model.h"
#include "kinematics/ik_types.h"
#include "vision/detector.h"
#include "vision/projection.h"

namespace mearm::control {

/// Two detections of one colour closer than this on the table are one object
/// (a retried pick, a skipped object seen again).
inline constexpr double kSameObjectCm = 1.5;

struct SortingOptions {
  std::vector<std::string> color_order = {"red", "green", "blue"};
  /// Placement positions of `s` per colour (paper Table 2), cm, base frame.
  std::map<std::string, Eigen::Vector3d> bins_cm = {
      {"red", {-20, 35, 20}}, {"green", {-20, 45, 20}}, {"blue", {-20, 55, 20}}};
  double pick_height_cm = 12.73;     ///< z of `s` when gripping (grip point 1.5 cm up)
  double object_height_cm = 1.0;     ///< for the pixel → table projection
  double control_period_s = 0.072;   ///< one PD-PIJ iteration per period (paper: 72 ms)
  double pitch_travel_deg = 30, pitch_grip_deg = -60;
  /// Open: the paper's 60° (1.6 cm half gap). Closed: 30° (0.8 cm half gap,
  /// 2 mm inside the 2 cm object: the servo squeezes with about 2 N a pad).
  /// Fully closed (0°) it stalls at 10 N, and an object held off-centre is
  /// thrown out of its bin by the grip's release.
  double gripper_open_deg = 60, gripper_closed_deg = 30;
  double pitch_move_s = 0.5;         ///< wait for the gripper arm to swing
  double grip_move_s = 0.4;          ///< wait for the fingers
  int max_routes = 200;              ///< a guard against a scene that never empties
  int max_attempts = 3;              ///< picks of one object before it is skipped
};

/// One pick or one place.
struct Route {
  int object = 0;       ///< 0-based, in the order handled
  std::string color;
  std::string step;     ///< "pick" or "place"
  Eigen::Vector3d target_cm = Eigen::Vector3d::Zero();
  int iterations = 0;
  double start_s = 0, end_s = 0;  ///< backend time
  kinematics::IkStatus status = kinematics::IkStatus::kConverged;
};

struct Skip {
  std::string color;
  Eigen::Vector2d xy_cm;
  std::string reason;
};

/// Hooks for whoever can judge the physics (the twin) or log progress.
struct SortingObserver {
  virtual ~SortingObserver() = default;
  /// `s` has arrived at the end of a route (before the gripper moves).
  virtual void OnRouteEnd(const Route&) {}
  /// The gripper has closed and lifted (pick) or opened (place).
  virtual void OnGripperDone(const Route&) {}
  virtual void OnSkip(const Skip&) {}
  virtual void OnDetections(const std::vector<vision::Detection>&) {}
};

struct SortingResult {
  std::vector<Route> routes;
  std::vector<Skip> skipped;
  int frames = 0;
};

class SortingController {
 public:
  /// Maps a detection's pixel centroid to the table (cm); false when it misses.
  using Projector = std::function<bool(double u_px, double v_px, Eigen::Vector2d* xy_cm)>;

  SortingController(backend::ArmBackend& arm, backend::FrameSource& camera, const vision::Detector& detector,
                    Projector projector, const kinematics::ArmModel& model, const kinematics::IkOptions& ik,
                    const SortingOptions& options);

  /// Runs the loop from Connect() to Disarm(). Throws BackendError when the
  /// backend fails; unreachable objects are skipped.
  SortingResult Run(SortingObserver* observer = nullptr);

 private:
  backend::ServoDegrees Servos(const kinematics::JointVector& q, double pitch_deg, double gripper_deg) const;
  /// Streams the PD-PIJ path to `target`; returns the route (status and iterations).
  Route Move(const Eigen::Vector3d& target_cm, double gripper_deg, kinematics::JointVector* q);
  void Hold(const kinematics::JointVector& q, double pitch_deg, double gripper_deg, double seconds);
  /// Lowers the gripper arm, moves the fingers from `from_deg` to `to_deg`, lifts it again.
  void LowerSetLift(const kinematics::JointVector& q, double from_deg, double to_deg);

  backend::ArmBackend& arm_;
  backend::FrameSource& camera_;
  const vision::Detector& detector_;
  Projector projector_;
  const kinematics::ArmModel& model_;
  kinematics::IkOptions ik_;
  SortingOptions options_;
};

}  // namespace mearm::control
