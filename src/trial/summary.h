#pragma once
/// @file
/// A Monte Carlo campaign's files and their statistics: DIR/routes.csv (the
/// columns of `mearm sort`, every trial), DIR/trials.csv (one line a trial),
/// DIR/summary.json (the paper's Tables 8 and 9, the Weibull fit, Fig. 17
/// and 18 data). Error statistics are over every route; pick success per
/// colour and `first_picks_by_error` count each object's first pick only
/// (the paper's first-attempt picks); `pick_success_against_error` bins every
/// pick, retries included; places count places that carried an object.

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/json.h"

namespace mearm::trial {

/// The paper's threshold: every first pick with an xyz error under 1.2 cm
/// lifted its object (Table 9's discussion).
inline constexpr double kLiftErrorCm = 1.2;

/// The stream of a campaign's seed its bootstrap resamples draw from
/// (summary.json's intervals and a sweep's points.csv alike).
inline constexpr std::uint64_t kBootstrapStream = 1ull << 42;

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
/// as the unit (its routes share a layout, the light and an arm).
struct TrialFigures {
  int arm = 0;                            ///< the arm it ran on (trials.csv)
  int first_picks = 0, first_lifted = 0;  ///< each object's first pick, as the summary counts them
  int places = 0, places_ok = 0;          ///< places that carried an object
  bool sorted_all = false;                ///< every object placed
  std::vector<double> err_xyz_cm;         ///< every route's
  /// Every route's error along x, y, z and in xy (err_x_cm .. err_xy_cm).
  std::array<std::vector<double>, 4> err_axis_cm;
  /// Per colour: first picks, lifted; places, placed.
  std::map<std::string, std::array<int, 4>> by_color;
  /// First picks with an xyz error under 1.2 cm, lifted; at or above, lifted.
  std::array<int, 4> first_by_error{};
};

/// DIR's trials in order (checked as SummariseCampaign checks them).
std::vector<TrialFigures> FiguresByTrial(const std::string& dir, int first_trial = 0);

/// 95% intervals for every figure of the summary with the trial as the unit
/// (or the arm, when the trials ran on more than one: a campaign's `--arms
/// K`, each resample K arms with all their trials): a percentile bootstrap
/// (stats::ClusterBootstrap, 2000 resamples, seeded from the campaign's
/// seed), each resample refitting the Weibull fit; and how many trials (or
/// arms) a ±1 point interval on first picks takes. The summary.json's "intervals".
nlohmann::ordered_json CampaignIntervals(const std::vector<TrialFigures>& trials, std::uint64_t seed);

}  // namespace mearm::trial
