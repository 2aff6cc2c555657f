#include "trial/frame_judge.h"

#include <algorithm>

#include "kinematics/forward_kinematics.h"
#include "sim/sim_backend.h"

namespace mearm::trial {

namespace {

// `s` by the DH table for five servo angles (θ1..θ3 as the twin's pose takes them).
Eigen::Vector3d ForwardS(const kinematics::ArmModel& arm, const backend::ServoDegrees& deg) {
  return kinematics::EndEffectorPosition(arm, sim::PoseFromServoDegrees(deg).q_rad);
}

}  // namespace

FrameJudge::FrameJudge(const kinematics::ArmModel& arm, const serial::SerialBackend* link, const sim::Twin* mirror,
                       control::SortingController::Projector projector, RecordHook on_record)
    : arm_(arm), link_(link), mirror_(mirror), projector_(std::move(projector)), on_record_(std::move(on_record)) {}

void FrameJudge::OnRouteEnd(const control::Route& route) {
  RouteRecord r;
  r.route = route;
  const backend::ServoReadback rb = link_->Read();
  r.commanded_deg = rb.commanded_deg;
  r.applied_deg = rb.measured_deg;
  r.commanded_cm = ForwardS(arm_, rb.commanded_deg);
  r.applied_cm = ForwardS(arm_, rb.measured_deg);
  if (mirror_) r.twin_cm = mirror_->SitePositionCm("s");
  records_.push_back(r);
  if (r.is_pick()) pending_pick_ = static_cast<int>(records_.size()) - 1;
  if (on_record_) on_record_(records_.back(), false);
}

void FrameJudge::OnFrame(const cv::Mat&, const std::vector<vision::Detection>& found) {
  if (frames_++ == 0) seen_first_ = static_cast<int>(found.size());
  left_on_table_ = static_cast<int>(found.size());
  if (pending_pick_ < 0) return;
  RouteRecord& pick = records_[static_cast<std::size_t>(pending_pick_)];
  pending_pick_ = -1;
  const Eigen::Vector2d at = pick.route.target_cm.head<2>();
  const bool still_there = std::any_of(found.begin(), found.end(), [&](const vision::Detection& d) {
    Eigen::Vector2d xy;
    return d.color == pick.route.color && projector_(d.u_px, d.v_px, &xy) && (xy - at).norm() < control::kSameObjectCm;
  });
  pick.cleared = !still_there;
  if (on_record_) on_record_(pick, true);
}

}  // namespace mearm::trial
