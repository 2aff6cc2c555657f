#pragma once
/// @file
/// Judges a sorting trial from the physics: where `s` really ended at each
/// route, whether a pick lifted the object with the gripper, whether a
/// placed object came to rest inside the bin of its colour.

#include <string>
#include <vector>

#include "control/sorting_controller.h"
#include "sim/twin.h"

namespace mearm::sim {

/// One row of routes.csv.
struct RouteRow {
  int trial = 0;
  control::Route route;
  Eigen::Vector3d ee_cm = Eigen::Vector3d::Zero();       ///< `s` from the physics at the route's end
  /// ee − the true target: for a pick the object's true (x, y) at the pick
  /// height, for a place the bin's point (what a tape measure on the real cell
  /// gives; the paper's Table 8).
  Eigen::Vector3d err_cm = Eigen::Vector3d::Zero();
  double cmd_err_xyz_cm = 0.0;  ///< |ee − the target the controller was given| (IK and servos alone)
  std::string object_name;                               ///< the body handled
  bool success = false;                                  ///< pick lifted / place landed in the right bin
};

/// Where one object ended, judged at the end of the trial.
struct ObjectOutcome {
  std::string name, color;
  Eigen::Vector3d p_B_cm = Eigen::Vector3d::Zero();  ///< centre at the end
  bool in_bin = false;                               ///< at rest inside the bin of its colour
};

struct TrialSummary {
  int picked = 0;   ///< pick routes that lifted their object (first attempts and retries)
  int placed = 0;   ///< objects at rest, at the end, inside the bin of their colour
  int skipped = 0, objects = 0;
  std::map<std::string, std::array<int, 2>> per_color;  ///< colour → {picked, placed}
  std::vector<ObjectOutcome> outcomes;                  ///< every object, in body order
};

class TrialJudge : public control::SortingObserver {
 public:
  TrialJudge(Twin* twin, int trial, double bin_half_width_cm = 4.5);
  void OnRouteEnd(const control::Route& route) override;
  void OnGripperDone(const control::Route& route) override;
  void OnSkip(const control::Skip& skip) override;
  /// After the run: judges the places (objects at rest by then).
  TrialSummary Finish(const control::SortingOptions& options);
  const std::vector<RouteRow>& rows() const { return rows_; }

 private:
  int NearestObject(const Eigen::Vector2d& xy_cm) const;
  Twin* twin_;
  int trial_;
  double bin_half_cm_;
  int held_ = -1;  // index into twin_->Objects() of the object lifted by the last pick
  std::vector<int> place_rows_;
  std::vector<int> place_objects_;
  int skipped_ = 0;
  std::vector<RouteRow> rows_;
};

/// routes.csv header and one line per row.
std::string RoutesCsvHeader();
std::string RoutesCsvLine(const RouteRow& row);

}  // namespace mearm::sim
