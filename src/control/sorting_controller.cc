#include "control/sorting_controller.h"

#include <algorithm>
#include <cmath>

#include "kinematics/forward_kinematics.h"
#include "kinematics/ik_solver.h"

namespace mearm::control {

namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

}  // namespace

SortingController::SortingController(backend::ArmBackend& arm, backend::FrameSource& camera,
                                     const vision::Detector& detector, Projector projector,
                                     const kinematics::ArmModel& model, const kinematics::IkOptions& ik,
                                     const SortingOptions& options)
    : arm_(arm), camera_(camera), detector_(detector), projector_(std::move(projector)), model_(model), ik_(ik),
      options_(options) {
  ik_.record_path = true;
}

backend::ServoDegrees SortingController::Servos(const kinematics::JointVector& q, double pitch_deg,
                                                double gripper_deg) const {
  return {q[0] * kRadToDeg, q[1] * kRadToDeg, q[2] * kRadToDeg, pitch_deg, gripper_deg};
}

void SortingController::Hold(const kinematics::JointVector& q, double pitch_deg, double gripper_deg, double seconds) {
  arm_.Send(Servos(q, pitch_deg, gripper_deg));
  arm_.Wait(seconds);
}

void SortingController::LowerSetLift(const kinematics::JointVector& q, double from_deg, double to_deg) {
  Hold(q, options_.pitch_grip_deg, from_deg, options_.pitch_move_s);
  Hold(q, options_.pitch_grip_deg, to_deg, options_.grip_move_s);
  Hold(q, options_.pitch_travel_deg, to_deg, options_.pitch_move_s);
}

Route SortingController::Move(const Eigen::Vector3d& target_cm, double gripper_deg, kinematics::JointVector* q) {
  Route route;
  route.target_cm = target_cm;
  route.start_s = arm_.Read().time_s;
  const kinematics::IkResult ik = kinematics::SolveIk(model_, target_cm, *q, ik_);
  route.status = ik.status;
  route.iterations = ik.iterations;
  if (ik.ok()) {
    // The iterations are the servo trajectory: one per control period.
    for (std::size_t k = 1; k < ik.path_rad.size(); ++k) {
      arm_.Send(Servos(ik.path_rad[k], options_.pitch_travel_deg, gripper_deg));
      arm_.Wait(options_.control_period_s);
    }
    *q = ik.q_rad;
  }
  route.end_s = arm_.Read().time_s;
  return route;
}

SortingResult SortingController::Run(SortingObserver* observer) {
  SortingResult result;
  arm_.Connect();
  kinematics::JointVector q = model_.initial_q_rad;
  arm_.Arm(Servos(q, options_.pitch_travel_deg, options_.gripper_open_deg));
  int object = 0;
  std::vector<std::pair<Eigen::Vector2d, int>> attempts;  // where picks were tried, how often
  while (static_cast<int>(result.routes.size()) < options_.max_routes) {
    const std::vector<vision::Detection> found = detector_.Detect(camera_.Capture());
    ++result.frames;
    if (observer) observer->OnDetections(found);
    // The next object: first colour in the order, then the detector's order.
    const vision::Detection* next = nullptr;
    Eigen::Vector2d next_xy;
    for (const std::string& color : options_.color_order) {
      for (const vision::Detection& d : found) {
        if (d.color != color) continue;
        Eigen::Vector2d xy;
        if (!projector_(d.u_px, d.v_px, &xy)) continue;
        const bool skipped = std::any_of(result.skipped.begin(), result.skipped.end(), [&](const Skip& s) {
          return s.color == color && (s.xy_cm - xy).norm() < kSameObjectCm;
        });
        if (skipped) continue;
        next = &d;
        next_xy = xy;
        break;
      }
      if (next) break;
    }
    if (!next) break;
    const auto bin = options_.bins_cm.find(next->color);
    if (bin == options_.bins_cm.end()) {
      result.skipped.push_back({next->color, next_xy, "no bin for colour '" + next->color + "'"});
      if (observer) observer->OnSkip(result.skipped.back());
      continue;
    }
    // An object still where it was picked: count the attempt, give up after max_attempts.
    auto tried = std::find_if(attempts.begin(), attempts.end(),
                              [&](const auto& a) { return (a.first - next_xy).norm() < kSameObjectCm; });
    if (tried == attempts.end()) tried = attempts.insert(attempts.end(), {next_xy, 0});
    if (++tried->second > options_.max_attempts) {
      result.skipped.push_back({next->color, next_xy,
                                "still on the table after " + std::to_string(options_.max_attempts) + " picks"});
      if (observer) observer->OnSkip(result.skipped.back());
      continue;
    }
    // Pick.
    Route pick = Move({next_xy.x(), next_xy.y(), options_.pick_height_cm}, options_.gripper_open_deg, &q);
    pick.object = object;
    pick.color = next->color;
    pick.step = "pick";
    if (pick.status != kinematics::IkStatus::kConverged) {
      result.skipped.push_back({next->color, next_xy,
                                std::string("cannot reach the pick target: ") +
                                    std::string(kinematics::ToString(pick.status))});
      if (observer) observer->OnSkip(result.skipped.back());
      continue;
    }
    result.routes.push_back(pick);
    if (observer) observer->OnRouteEnd(pick);
    LowerSetLift(q, options_.gripper_open_deg, options_.gripper_closed_deg);
    if (observer) observer->OnGripperDone(pick);
    // Place.
    Route place = Move(bin->second, options_.gripper_closed_deg, &q);
    place.object = object;
    place.color = next->color;
    place.step = "place";
    result.routes.push_back(place);
    if (observer) observer->OnRouteEnd(place);
    LowerSetLift(q, options_.gripper_closed_deg, options_.gripper_open_deg);
    if (observer) observer->OnGripperDone(place);
    ++object;
  }
  // Back to the initial pose.
  Move(kinematics::EndEffectorPosition(model_, model_.initial_q_rad), options_.gripper_open_deg, &q);
  arm_.Disarm();
  return result;
}

}  // namespace mearm::control
