#pragma once
/// @file
/// The pick map: one object at every grid point of the camera's view,
/// picked and placed by the whole closed loop (camera, detection, PD-PIJ,
/// servos, physics), to show where on the table the arm sorts and where it
/// does not.
///
///   DIR/pickmap.csv   one row a grid point and colour: attempts, picks, places, error, neighbours moved
///   DIR/pickmap.json  the configuration, the seed and the pickable fractions
///   DIR/pickmap.png   the heat map, with the bins, the view and the admitted area (gnuplot)
///
/// Trial k (grid points in row order, then colours, then seeds) draws its
/// errors from DeriveSeed(seed, k): the map is the same whatever --jobs.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace mearm::trial {

struct PickmapConfig {
  std::string profile = "nominal";  ///< error profile (nominal: no errors; paper, sourced)
  std::string errors_file;          ///< "": models/mearm/errors.yaml
  std::string arm_config;           ///< "": the built-in arm
  double step_cm = 1.0;             ///< grid spacing on the table, in [0.25, 10]
  /// Trials a point and colour: 0 = 1 for nominal (it draws nothing), 3 otherwise.
  int seeds = 0;
  std::uint64_t seed = 1;
  int jobs = 1;                     ///< worker processes; the map does not depend on it
  std::string color;                ///< "": each of red, green and blue; else that one
  /// Four objects 1 cm (edge to edge, the paper's spacing) beside the one
  /// picked, of colours the trial does not sort, and count those moved.
  bool neighbours = false;
  /// How high above the pick the gripper arm swings down (control::SortingOptions);
  /// 0 is the paper's sequence, swung at the pick height.
  double approach_cm = 5.0;
  std::string out = "pickmap_out";
  bool force = false;               ///< write into an `out` holding other files
  static constexpr double kMovedCm = 0.5;  ///< a neighbour this far from where it stood was knocked
  /// Refuses values out of range (std::invalid_argument naming the option).
  void Validate() const;
  int SeedsPerPoint() const { return seeds > 0 ? seeds : (profile == "nominal" ? 1 : 3); }
};

/// One grid point and colour.
struct PickmapPoint {
  Eigen::Vector2d p_cm = Eigen::Vector2d::Zero();
  std::string color;
  bool admitted = false;  ///< inside the admitted area (sim/workspace.h)
  /// The rule a point outside the admitted area breaks ("" when admitted);
  /// "on_bin": it would stand on a bin's wall or in a bin, and is not run.
  std::string rule;
  int trials = 0;
  int attempts = 0;         ///< pick routes, all trials
  int picks = 0;            ///< picks that lifted the object
  int places = 0;           ///< trials that left it at rest in its bin
  double mean_error_cm = 0.0;  ///< mean |s − the object| at its first pick (cm), over trials with one
  int neighbours_moved = 0;    ///< all trials
  bool Pickable() const { return trials > 0 && places == trials; }
};

struct PickmapResult {
  std::vector<PickmapPoint> points;  ///< every point in view, row by row (y, then x), then colour
  int view_points = 0, admitted_points = 0;        ///< grid points (not colours)
  int pickable_view = 0, pickable_admitted = 0;    ///< points pickable in every colour
  double wall_s = 0.0;
  double ViewFraction() const { return view_points ? static_cast<double>(pickable_view) / view_points : 0.0; }
  double AdmittedFraction() const {
    return admitted_points ? static_cast<double>(pickable_admitted) / admitted_points : 0.0;
  }
};

/// Once with done = 0 when every input is checked and the trials begin, then
/// after each trial: done of total, seconds since the start.
using PickmapProgress = std::function<void(int done, int total, double elapsed_s)>;

/// Runs the map and writes its files. With jobs > 1 it forks its workers, so
/// it must run before this process renders (it refuses when the process has
/// threads); jobs 1 runs in this process. Throws TrialError for bad input or
/// an `out` that cannot take it, io::WriteError when a file cannot be written.
PickmapResult RunPickmap(const PickmapConfig& config, const PickmapProgress& progress = {});

}  // namespace mearm::trial
