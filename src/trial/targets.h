#pragma once
/// @file
/// A campaign's figures against targets (models/mearm/paper_targets.yaml):
/// each target names a figure of summary.json and the band it must fall in.
/// `mearm targets` prints campaigns against them; a calibration's loss is
/// built on the same file.

#include <string>
#include <utility>
#include <vector>

#include "core/json.h"

namespace mearm::trial {

struct Target {
  enum class Kind { kWithinPct, kWithin, kAtLeast };
  std::string name;    ///< how a table names it
  std::string figure;  ///< its path in summary.json, keys joined by dots (error_cm.xyz.mean)
  Kind kind = Kind::kWithin;
  double value = 0.0;      ///< the target (the floor, for at_least)
  double tolerance = 0.0;  ///< percent of `value` (within_pct) or absolute (within); 0 for at_least
  double weight = 1.0;     ///< its weight in a calibration's loss (0: checked, not fitted)
  double Lo() const;
  double Hi() const;  ///< +inf for at_least
  bool Met(double v) const { return v >= Lo() && v <= Hi(); }
  /// The band as a table gives it: "0.624 ± 10%", "0 ± 0.1", "≥ 0.99".
  std::string Band() const;
};

struct Targets {
  std::string path;
  std::vector<Target> targets;
};

/// Reads a targets file. Throws TrialError naming the file, the entry and
/// the field of anything missing, unknown or not a finite number.
Targets LoadTargets(const std::string& path);

/// The figure `path` (keys joined by dots) of a summary.json; NaN where it
/// is null (a fit that failed). Throws TrialError naming `where` when the
/// summary has no such figure.
double FigureOf(const nlohmann::ordered_json& summary, const std::string& path, const std::string& where);

/// A Markdown table: a row a target, its band, then each campaign's figure
/// marked met (✓) or missed (✗); a last row counting the targets met.
/// `campaigns`: (heading, summary.json). `all_met` is set when every
/// figure of every campaign is within its band.
std::string TargetsTable(const Targets& targets,
                         const std::vector<std::pair<std::string, nlohmann::ordered_json>>& campaigns, bool* all_met);

}  // namespace mearm::trial
