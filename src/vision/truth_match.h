#pragma once
/// @file
/// Detections against known object positions (a layout, or a render's
/// ground truth): one-to-one matches of the same colour, nearest first, and
/// the table error of each — how a calibration or a mapping is checked on a
/// frame it was not fitted to.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "vision/table_point.h"

namespace mearm::vision {

struct TruthMatch {
  int detected = -1;  ///< index into the detections
  int truth = -1;     ///< index into the truth
  double error_cm = 0.0;
};

struct TruthComparison {
  std::vector<TruthMatch> matches;  ///< in order of the detections
  std::vector<int> missed;          ///< truth objects no detection matched
  std::vector<int> extra;           ///< detections that matched no object
  double rms_error_cm = 0.0;        ///< over the matches; 0 when none
  double worst_error_cm = 0.0;
};

/// Pairs detections with objects of the same colour, the closest pair first,
/// each used once; a pair further apart than `gate_cm` is no match.
TruthComparison CompareWithTruth(const std::vector<TablePoint>& detected, const std::vector<TablePoint>& truth,
                                 double gate_cm);

}  // namespace mearm::vision
