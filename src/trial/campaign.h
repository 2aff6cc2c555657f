#pragma once
/// @file
/// A Monte Carlo campaign: seeded random trials run in worker processes,
/// merged in trial order (the same files whatever the number of workers),
/// resumable after a kill; then its summary and report.
///
///   DIR/campaign.json  the seed, the error profile, the fingerprints of the files read
///   DIR/routes.csv     every route of every trial (the twin's columns)
///   DIR/trials.csv     one line a trial: its seed, counts, simulated time, error draw, arm
///   DIR/arms.csv       one line an arm: its seed and every arm-level error it has
///   DIR/timing.csv     each trial's wall time (a log: not a result)
///   DIR/summary.json, DIR/plots/, DIR/report.html
///
/// While it runs, rows go to NAME.partial journals, renamed over the files
/// when every trial is in: a kill at any moment keeps the trials merged so
/// far, `resume` finishes them (torn rows dropped, trials whose rows do not
/// agree run again) and the files equal an uninterrupted run's. One process
/// at a time writes a folder (a lock on the folder itself); workers die with it.

#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "trial/ranks.h"
#include "trial/run_trial.h"
#include "trial/trial_config.h"

namespace mearm::trial {

struct CampaignConfig {
  int trials = 100;
  std::uint64_t seed = 1;  ///< trial i draws from DeriveSeed(seed, i)
  int jobs = 1;            ///< worker processes; the results do not depend on it
  std::string profile = "paper";
  /// 0: every trial runs on the profile's own arm. K > 0: K arms drawn
  /// around it (sim::DrawArm, arm k from ArmSeed(seed, k)), `trials` / K
  /// consecutive trials on each (trials 0..N-1 on arm 0, ...).
  int arms = 0;
  /// Where the random layouts draw: "admitted" (the whole admitted area) or
  /// "paper" (the old box, for comparison).
  std::string area = "admitted";
  /// Objects of each colour in every trial's layout (4: the paper's 12), 1..kMaxPerColor.
  int per_color = 4;
  std::string errors_file;  ///< "": models/mearm/errors.yaml
  std::string arm_config;   ///< "": the built-in arm
  std::string servo_file;   ///< "": models/mearm/servos.yaml
  std::string detection = "default";  ///< detection profile: default, paper, or a YAML file
  std::string camera_mount;  ///< "": the scene's overhead camera; else a camera mount YAML (sim/camera.h)
  /// Where every trial's servo commands go: kSim (the servo model) or kHil
  /// (the firmware ELF in simavr, each worker or rank with its own board and
  /// pty). The real arm (kSerial) runs no campaigns.
  Backend backend = Backend::kSim;
  std::string firmware;     ///< hil: the ELF ("": the build's)
  std::string out = "montecarlo_out";
  bool resume = false;      ///< finish a campaign in `out` that was stopped
  bool force = false;       ///< write into an `out` holding other files, or start a stopped one again
  /// A slice of the campaign (cluster job arrays): trials range_first up to
  /// range_end (not included) of `trials`, into their own `out`, joined by
  /// MergeCampaigns. 0, 0: the whole campaign.
  int range_first = 0, range_end = 0;
  /// This process's place in an MPI job (trial/ranks.h), known before the
  /// job is joined; 0 of 1 without MPI.
  int rank = 0, ranks = 1;
  static constexpr int kMaxTrials = 1000000;
  static constexpr int kMaxArms = 10000;
  /// The arm trial i runs on (0 with `arms` 0).
  int ArmOf(int trial) const { return arms > 0 ? trial / (trials / arms) : 0; }
  static constexpr int kMaxRanks = 65536;
  /// Refuses values out of range (std::invalid_argument naming the option).
  void Validate() const;
  bool IsSlice() const { return range_end != 0 && (range_first != 0 || range_end != trials); }
  int First() const { return range_end != 0 ? range_first : 0; }
  int End() const { return range_end != 0 ? range_end : trials; }
};

/// Arm k's seed in a campaign of seed `seed` (a stream apart from the trials').
std::uint64_t ArmSeed(std::uint64_t seed, int arm);

/// The arms a campaign runs on, one CSV row each (arms.csv): with `arms` 0
/// the profile's own arm (drawn 0, seed 0), else each drawn arm and its seed.
std::string ArmsCsv(const CampaignConfig& c, const sim::ErrorModel& errors);

/// Progress: once when the campaign is open (done = resumed_from, 0 s), then
/// after each trial merged (done of total; `resumed_from` were there before;
/// seconds since this run began).
using CampaignProgress = std::function<void(int done, int total, int resumed_from, double elapsed_s)>;

struct CampaignOutcome {
  int resumed_from = 0;  ///< trials already in `out` when this run began
  /// "" for a whole report; else why not (the Weibull fit failed).
  std::string report_incomplete;
  /// What resuming dropped and ran again, in words.
  std::vector<std::string> notes;
  /// A rank other than 0: it ran its share and wrote nothing (nothing to print).
  bool rank_share_only = false;
  /// Rank 0 stopped the job before any trial (it says why): exit 2, silently.
  bool stopped_by_rank0 = false;
};

/// Runs (or resumes) the campaign and writes its summary and report. Throws
/// TrialError for bad input or a campaign `out` that cannot take this run;
/// CampaignStopped when a worker fails (the finished trials are kept).
/// With `ranks` > 1, `join` joins the MPI job (after rank 0 has forked its
/// worker); a failure on any rank then ends the whole job (MPI_Abort) once
/// rank 0's journals hold every trial it received.
/// `joined`: a job joined before (a sweep's campaigns, one after another):
/// used instead of `join`, left open, and rank 0 runs its own share itself.
CampaignOutcome RunCampaign(const CampaignConfig& config, const CampaignProgress& progress = {},
                            const JoinRanks& join = {}, CampaignRanks* joined = nullptr);

/// Every trial's inputs but its seed and number: the files the campaign
/// names, read and checked (TrialError, one line). Nothing runs.
TrialInputs LoadCampaignInputs(const CampaignConfig& config);

/// The names a campaign folder holds (its files, journals and plots).
std::vector<std::string> CampaignOutputNames();

class CampaignStopped : public std::runtime_error {
 public:
  CampaignStopped(const std::string& what, int exit_code) : std::runtime_error(what), exit_code_(exit_code) {}
  int exit_code() const { return exit_code_; }

 private:
  int exit_code_;
};

}  // namespace mearm::trial
