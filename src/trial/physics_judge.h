#pragma once
/// @file
/// Judges a trial on the twin from its physics: where `s` really ended at
/// each route, whether a pick lifted the object with the gripper, whether a
/// placed object came to rest inside the bin of its colour.

#include <array>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "control/sorting_controller.h"
#include "sim/twin.h"
#include "trial/route_record.h"

namespace mearm::trial {

/// Where one object ended, judged at the end of the trial.
struct ObjectOutcome {
  std::string name, color;
  Eigen::Vector3d p_B_cm = Eigen::Vector3d::Zero();  ///< centre at the end
  bool in_bin = false;                               ///< at rest inside the bin of its colour
};

struct TwinSummary {
  int picked = 0;   ///< pick routes that lifted their object (first attempts and retries)
  int placed = 0;   ///< objects at rest, at the end, inside the bin of their colour
  int skipped = 0, objects = 0;
  std::map<std::string, std::array<int, 2>> per_color;  ///< colour → {picked, placed}
  std::vector<ObjectOutcome> outcomes;                  ///< every object, in body order
};

class PhysicsJudge : public control::SortingObserver {
 public:
  /// `on_record(record, judged)`: a route's record as it ends (judged false)
  /// and once its success is known (judged true).
  using RecordHook = std::function<void(const RouteRecord&, bool judged)>;
  PhysicsJudge(const sim::Twin* twin, int trial, RecordHook on_record = {}, double bin_half_width_cm = 4.5);
  void OnRouteEnd(const control::Route& route) override;
  void OnGripperDone(const control::Route& route) override;
  void OnSkip(const control::Skip& skip) override;
  /// After the run: judges the places (objects at rest by then).
  TwinSummary Finish(const control::SortingOptions& options);
  const std::vector<RouteRecord>& records() const { return records_; }

 private:
  int NearestObject(const Eigen::Vector2d& xy_cm) const;
  const sim::Twin* twin_;
  int trial_;
  RecordHook on_record_;
  double bin_half_cm_;
  int held_ = -1;  // index into twin_->Objects() of the object lifted by the last pick
  std::vector<int> place_records_;
  std::vector<int> place_objects_;
  int skipped_ = 0;
  std::vector<RouteRecord> records_;
};

}  // namespace mearm::trial
