#pragma once
/// @file
/// What-if sweeps: one campaign per point of a grid (or of K random points)
/// over any value of the model files, named by its path in them:
///
///   errors.PATH  models/mearm/errors.yaml (or --errors-file), e.g.
///                errors.profiles.paper.camera.position_std_cm
///   servos.PATH  models/mearm/servos.yaml, e.g. servos.profiles.paper.shoulder.deadband_deg
///   arm.PATH     models/mearm/arm.yaml (or --config), e.g. arm.ik.kp, arm.dh[1].a_cm
///   detection.PATH  the detection profile (--detection; a built-in one as its file),
///                e.g. detection.min_area_px, detection.classes[0].s_min
///   camera.PATH  the overhead camera's mount (--camera-mount; else the scene's),
///                e.g. camera.position_cm[2], camera.fovy_deg, camera.tilt_deg
///
/// Each point's campaign reads copies of the files with its values set
/// (DIR/point_KKK/inputs/), checked by the files' own loaders before any
/// trial runs. Every point runs the same campaign seed: common random
/// numbers (the same layouts and the same draws of every error source but
/// the swept one), so differences between points are not noise.
///
///   DIR/sweep.json   the sweep: its parameters, values, seed, trials
///   DIR/points.csv   one row a point: its values and every figure with a
///                    95% interval (a bootstrap over trials, the trial the unit)
///   DIR/point_KKK/   each point's campaign folder (montecarlo's files)
///   DIR/plots/, DIR/report.html

#include <functional>
#include <string>
#include <vector>

#include "trial/campaign.h"

namespace mearm::trial {

struct SweepConfig {
  /// "NAME=V1,V2,..." each (a grid over all of them, the last varying
  /// fastest); with `random_points`, "NAME=LO:HI" each.
  std::vector<std::string> params;
  int random_points = 0;  ///< K random points drawn uniformly in the ranges (from the seed)
  CampaignConfig campaign;  ///< every point's campaign; its `out` is the sweep's folder
  static constexpr int kMaxPoints = 10000;
};

/// Every name a sweep takes, with the campaign's files (its errors file and arm config).
std::vector<std::string> SweepParamNames(const CampaignConfig& campaign);

/// A campaign like `base` that reads copies of its model files with
/// `values` set ("NAME=VALUE" each, NAME as SweepParamNames gives it): the
/// copies of the files a value is set in, written into `dir`
/// (errors.yaml, servos.yaml, arm.yaml, detection.yaml, camera.yaml) and
/// checked by their loaders. Throws TrialError naming a bad name or value.
CampaignConfig CampaignWithValues(const CampaignConfig& base, const std::vector<std::string>& values,
                                  const std::string& dir);

/// The value NAME holds in the campaign's model files, as written there.
/// Throws TrialError for a name that is not one (with the valid names).
std::string ModelValue(const CampaignConfig& base, const std::string& name);

struct SweepOutcome {
  int points = 0;
  std::vector<std::string> incomplete;  ///< points whose report is incomplete, in words
  bool rank_share_only = false;         ///< as CampaignOutcome's
  bool stopped_by_rank0 = false;
};

/// Progress: (point, points, its campaign's progress).
using SweepProgress = std::function<void(int point, int points, int done, int total, double elapsed_s)>;

/// Throws TrialError for a bad name or value (one line naming it and the
/// valid names) before any trial runs. With ranks (campaign.ranks > 1) every
/// point's trials spread over the job, joined once by `join`; rank 0 writes.
SweepOutcome RunSweep(const SweepConfig& config, const SweepProgress& progress = {}, const JoinRanks& join = {});

}  // namespace mearm::trial
