#pragma once
/// @file
/// A trial's files: routes.csv (one row a route, the columns of its
/// backend), trial.json (the outcome) and, on the real arm, mirror.csv (the
/// twin's pose at every STATE).

#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "trial/trial_result.h"

namespace mearm::trial {

/// A video written beside the trial (its path and frames), for trial.json.
struct VideoInfo {
  std::string path;
  int frames = 0;
};

/// routes.csv's header and one line per route: the twin's columns (sim,
/// hil: where the physics put `s`, errors, success) or the real arm's
/// (serial: commanded and applied joints, `s` by the DH table, cleared).
std::string RoutesCsvHeader(Backend backend);
std::string RoutesCsvLine(const RouteRecord& record, Backend backend);

/// mirror.csv (serial): header and rows.
std::string MirrorCsv(const TrialResult& result);

nlohmann::ordered_json TrialJson(const TrialResult& result, const std::optional<VideoInfo>& video);

/// Writes routes.csv, trial.json, (serial) mirror.csv and trial.yaml (the
/// trial's config: `mearm sort --trial DIR/trial.yaml` runs it again) into `dir`.
/// Throws TrialError naming a file it cannot write.
void WriteTrialOutputs(const std::string& dir, const TrialResult& result, const std::optional<VideoInfo>& video);

}  // namespace mearm::trial
