#pragma once
/// @file
/// Fitting model values to targets: `mearm calibrate-errors`. A compass
/// search (a pattern search without derivatives; Kolda, Lewis & Torczon,
/// SIAM Review 45, 2003) over a box of values of the model files, named as
/// a sweep names them (trial/sweep.h), against a targets file
/// (trial/targets.h).
///
/// A candidate is a point of the box; it is scored by one campaign per seed,
/// every candidate on the same seeds and trials (common random numbers: the
/// same layouts and draws, so a difference between candidates is the
/// values'). Its loss is the sum over targets of the target's weight (1
/// unless the file says) times the loss of the figure's mean over the seeds
///
///   within_pct, within:  ((figure - value) / half-band)^2  (1 at the band's edge)
///   at_least:            ((floor - figure) / (1 - floor))^2 below the floor, else 0
///   no seed gave the figure (a fit that failed everywhere): 25
///
/// The search: from the files' values, each value in turn is moved by
/// +step, then -step (a fraction of its range, clamped into it); the first
/// move that lowers the loss is kept. A pass with none halves the step; a
/// stage ends when the step is below `min_step`. Stage s runs trials·2^s
/// trials a seed and starts with step 0.25 / 2^s from the best of the stage
/// before (small campaigns first). Only candidates of one stage are
/// compared. A candidate already scored in its stage is not run again.
/// `max_evaluations` ends the search; the files' values are then scored on
/// the last stage's trials (one candidate beyond it, unless scored already),
/// so the loss it began with and the fitted loss compare like with like.
///
///   DIR/calibration.json  the settings, every candidate (values, figures
///                         and loss per target), the start and the best
///   DIR/evaluations.csv   one row a candidate: stage, trials, values, loss
///   DIR/eval_NNN/         a candidate's inputs and its campaign per seed
///   DIR/loss.md           the loss per target, at the start and fitted (LossTable)
///   DIR/profile/          the model files with the best values set: the
///                         fitted profile (files nothing was fitted in are
///                         not there)

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "trial/campaign.h"
#include "trial/targets.h"

namespace mearm::trial {

/// What the `paper` profile's calibration fits when no --param is given:
/// the route-level sizes that spread one arm's errors (ERRORS.md), the
/// deadbands of the base, shoulder and elbow and the shoulder's play, each
/// over a range twice what the datasheet-to-load reasoning allows, and the
/// camera mount's sway about the camera's x and y axes (camera_shake_std_deg,
/// 0:1 and 0:1.5), the one route-level source that acts on picks only.
std::vector<std::string> PaperFitParams();

struct CalibrationConfig {
  std::string targets;                ///< "": models/mearm/paper_targets.yaml
  std::vector<std::uint64_t> seeds;   ///< a campaign each, for every candidate
  std::vector<std::string> params;    ///< "NAME=LO:HI" each; the search starts at the files' value
  int trials = 12;                    ///< trials a seed in the first stage
  int stages = 2;                     ///< stage s: trials·2^s a seed
  int max_evaluations = 50;           ///< candidates scored, all stages together
  double min_step = 1.0 / 16;         ///< a stage ends below this step (a fraction of each range)
  CampaignConfig campaign;            ///< every campaign's settings; `out` is the calibration's folder
  static constexpr int kMaxSeeds = 1000;
  static constexpr int kMaxStages = 8;
};

struct TargetScore {
  std::string name;
  double figure = 0.0;  ///< the mean over the seeds that gave it (NaN: none did)
  double loss = 0.0;    ///< its weight times TargetLoss of `figure`
};

struct Candidate {
  int index = 0;  ///< eval_NNN
  int stage = 0;
  int trials = 0;  ///< a seed
  std::vector<std::string> values;  ///< in the params' order, as written in the files
  std::vector<TargetScore> scores;
  double loss = 0.0;
};

struct CalibrationOutcome {
  std::vector<Candidate> candidates;
  int start = 0;  ///< the files' values in the last stage (into candidates)
  int best = 0;   ///< the best of the last stage
  int trials_run = 0;  ///< trials of every campaign run, all seeds and stages
  double wall_s = 0.0;
  bool rank_share_only = false;  ///< as CampaignOutcome's
};

/// After each candidate scored: it, the candidates scored so far, the best loss of its stage.
using CalibrationProgress = std::function<void(const Candidate& scored, int evaluations, double best_loss)>;

/// Throws TrialError for a bad name, range, seed list or setting (one line
/// naming it) before any trial runs. With ranks every campaign spreads over
/// the job, joined once; rank 0 writes and tells every rank each loss.
CalibrationOutcome RunCalibration(const CalibrationConfig& config, const CalibrationProgress& progress = {},
                                  const JoinRanks& join = {});

/// A Markdown table: each target's figure and loss at the files' values and
/// at the fitted ones (the last stage's), the total, then the fitted values
/// and the cost (candidates, trials, wall time).
std::string LossTable(const CalibrationOutcome& outcome, const std::vector<std::string>& param_names);

/// The loss of one figure against its target (the formula above, unweighted).
double TargetLoss(const Target& target, double figure);

}  // namespace mearm::trial
