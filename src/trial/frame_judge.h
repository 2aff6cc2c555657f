#pragma once
/// @file
/// Judges a trial on the real arm, where no physics can: each route's
/// record holds where the commanded joints and the pulses the firmware
/// applied put `s` (the DH table), and a pick learns from the next camera
/// frame whether its object left the table.

#include <functional>
#include <vector>

#include "control/sorting_controller.h"
#include "serial/serial_backend.h"
#include "sim/twin.h"
#include "trial/route_record.h"

namespace mearm::trial {

class FrameJudge : public control::SortingObserver {
 public:
  using RecordHook = std::function<void(const RouteRecord&, bool judged)>;
  /// `mirror` (may be null) gives the mirroring twin's `s` at each route's end.
  FrameJudge(const kinematics::ArmModel& arm, const serial::SerialBackend* link, const sim::Twin* mirror,
             control::SortingController::Projector projector, RecordHook on_record);
  void OnRouteEnd(const control::Route& r) override;
  void OnFrame(const cv::Mat&, const std::vector<vision::Detection>& found) override;

  const std::vector<RouteRecord>& records() const { return records_; }
  int seen_first() const { return seen_first_; }
  int left_on_table() const { return left_on_table_; }

 private:
  const kinematics::ArmModel& arm_;
  const serial::SerialBackend* link_;
  const sim::Twin* mirror_;
  control::SortingController::Projector projector_;
  RecordHook on_record_;
  std::vector<RouteRecord> records_;
  int frames_ = 0, seen_first_ = 0, left_on_table_ = 0;
  int pending_pick_ = -1;
};

}  // namespace mearm::trial
