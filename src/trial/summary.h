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

}  // namespace mearm::trial
