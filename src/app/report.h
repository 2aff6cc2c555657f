#pragma once
/// @file
/// A campaign's report: DIR/summary.json, the plots (PNG, drawn by gnuplot
/// from data files in DIR/plots/) and DIR/report.html, all rebuilt from
/// DIR/routes.csv and DIR/trials.csv.

#include <string>
#include <vector>

#include "config/arm_config.h"

namespace mearm::app {

/// The plots every report has, as DIR/plots/<name>.png.
const std::vector<std::string>& ReportPlots();

/// Writes summary.json, the plots and report.html into `dir`; the seed and
/// profile come from DIR/campaign.json. Throws UsageError for unreadable
/// files and when gnuplot is missing or fails.
void WriteReport(const std::string& dir, const config::ArmConfig& arm);

}  // namespace mearm::app
