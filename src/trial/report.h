#pragma once
/// @file
/// A campaign's report: DIR/summary.json, the plots (PNG, drawn by gnuplot
/// from data files in DIR/plots/) and DIR/report.html, all rebuilt from
/// DIR/routes.csv and DIR/trials.csv.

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

}  // namespace mearm::trial
