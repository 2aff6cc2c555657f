#pragma once
/// @file
/// A campaign's report: DIR/summary.json, the plots (PNG, drawn by gnuplot
/// from data files in DIR/plots/) and DIR/report.html, all rebuilt from
/// DIR/routes.csv and DIR/trials.csv.

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "config/arm_config.h"

namespace mearm::trial {

/// The plots every report has, as DIR/plots/<name>.png.
const std::vector<std::string>& ReportPlots();

/// Writes summary.json, the plots and report.html into `dir`; the seed and
/// profile come from DIR/campaign.json. Returns "" for a whole report, else
/// why it is not (the Weibull fit failed: the report says so, and no curve
/// stands in for the fit). Throws TrialError for unreadable files and when
/// gnuplot is missing or fails.
std::string WriteReport(const std::string& dir, const config::ArmConfig& arm);

/// Draws `plots` (DIR/<name>.png) with gnuplot from DIR/SCRIPT, whose text
/// `text` returns given each plot's "set output" line: each PNG is drawn
/// beside its place and renamed over it once whole (a full disk or a kill
/// leaves the old plot or the new). Throws TrialError ("WHO: ...") when
/// gnuplot is missing or fails, io::WriteError when a PNG is cut short.
void DrawWithGnuplot(const std::string& dir, const std::string& script, const std::vector<std::string>& plots,
                     const std::string& who, const std::function<std::string(std::map<std::string, std::string>)>& text);

}  // namespace mearm::trial
