#pragma once
/// @file
/// A Monte Carlo campaign's files and their statistics: DIR/routes.csv (the
/// columns of `mearm sort`, every trial), DIR/trials.csv (one line a trial),
/// DIR/summary.json (the paper's Tables 8 and 9, the Weibull fit, Fig. 17
/// and 18 data). Error statistics are over every route; pick success per
/// colour and `first_picks_by_error` count each object's first pick only
/// (the paper's first-attempt picks); `pick_success_against_error` bins every
/// pick, retries included; places count places that carried an object.

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace mearm::trial {

std::string TrialsCsvHeader();

/// The colours the summary's success rates are given for, in the sorting
/// order, then "total".
std::vector<std::string> SummaryColors();

/// Reads DIR/routes.csv and DIR/trials.csv and computes the summary.
/// Throws TrialError naming the file and line of anything unreadable.
/// `first_trial`: the number of its first trial (a slice's; 0 for a whole campaign).
nlohmann::ordered_json SummariseCampaign(const std::string& dir, std::uint64_t seed, const std::string& profile,
                                         int first_trial = 0);

/// One trial's share of the summary's figures, for intervals with the trial
/// as the unit (its routes share a layout and a draw of the errors).
struct TrialFigures {
  int first_picks = 0, first_lifted = 0;  ///< each object's first pick, as the summary counts them
  int places = 0, places_ok = 0;          ///< places that carried an object
  bool sorted_all = false;                ///< every object placed
  std::vector<double> err_xyz_cm;         ///< every route's
};

/// DIR's trials in order (checked as SummariseCampaign checks them).
std::vector<TrialFigures> FiguresByTrial(const std::string& dir, int first_trial = 0);

}  // namespace mearm::trial
