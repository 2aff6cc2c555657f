#pragma once
/// @file
/// A trial's files: routes.csv (one row a route, the columns of its
/// backend), trial.json (the outcome) and, on the real arm, mirror.csv (the
/// twin's pose at every STATE).

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/json.h"

#include "io/journal.h"
#include "trial/observer.h"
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

/// The names a trial writes into its folder (for io::CheckOutputDir).
std::vector<std::string> TrialOutputNames();

/// Writes routes.csv, trial.json, (serial) mirror.csv and trial.yaml (the
/// trial's config: `mearm sort --trial DIR/trial.yaml` runs it again) into
/// `dir`, each atomically, then drops the routes' journal. Throws
/// io::WriteError naming a file it cannot write.
void WriteTrialOutputs(const std::string& dir, const TrialResult& result, const std::optional<VideoInfo>& video);

/// routes.csv journalled while the trial runs: DIR/routes.csv.partial from
/// the start, a row flushed at each route's end (as far as it is judged
/// then), so a trial killed at any moment keeps every route it ran and an
/// earlier DIR/routes.csv is untouched. WriteTrialOutputs replaces it with
/// the judged routes.csv. Throws io::WriteError (a full disk) from the trial.
class RoutesJournal : public TrialObserver {
 public:
  RoutesJournal(std::string dir, Backend backend) : dir_(std::move(dir)), backend_(backend) {}
  void OnStart(const std::string& scene, sim::Twin& twin) override;
  void OnRoute(const RouteRecord& record) override;

 private:
  std::string dir_;
  Backend backend_;
  std::unique_ptr<io::Journal> journal_;
};

}  // namespace mearm::trial
