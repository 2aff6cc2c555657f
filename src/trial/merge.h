#pragma once
/// @file
/// Joining the slices of one campaign (`montecarlo --trials-range A:B`, run
/// as a cluster's job array) into the campaign a run in one piece writes:
/// the same trials.csv, routes.csv, campaign.json, summary and report.
/// Slices of different campaigns (another seed, profile, area, or files of
/// other content), overlapping slices, missing trials and unfinished slices
/// are refused, naming the folders and the trial numbers.

#include <string>
#include <vector>

#include "config/arm_config.h"

namespace mearm::trial {

struct MergeConfig {
  std::vector<std::string> slices;  ///< the slices' --out folders, in any order
  std::string out;                  ///< the campaign's folder
  bool force = false;               ///< write into an `out` holding other files
};

struct MergeOutcome {
  int trials = 0;
  std::string report_incomplete;  ///< as CampaignOutcome's
};

/// Throws TrialError for slices that are not one campaign's, complete.
MergeOutcome MergeCampaigns(const MergeConfig& config, const config::ArmConfig& arm);

}  // namespace mearm::trial
