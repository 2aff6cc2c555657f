#include "trial/calibrate.h"

#include <unistd.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <set>

#include "core/json.h"

#include "config/paths.h"
#include "io/atomic_file.h"
#include "io/output_dir.h"
#include "trial/campaign_files.h"
#include "trial/run_trial.h"
#include "trial/sweep.h"
#include "trial/targets.h"

namespace mearm::trial {

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

constexpr double kLossOfAMissingFigure = 25.0;  // five half-bands off
constexpr double kFirstStep = 0.25;             // of each range

std::string Fixed(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", v);
  return text;
}

struct FitParam {
  std::string name;
  double lo = 0.0, hi = 0.0;
  double start = 0.0;       ///< the files' value
  std::string start_text;   ///< as the files write it
};

bool ParseNumber(const std::string& text, double* v) {
  if (text.empty() || text.size() > 64) return false;
  char* end = nullptr;
  *v = std::strtod(text.c_str(), &end);
  return *end == '\0' && std::isfinite(*v);
}

std::vector<FitParam> ParseFitParams(const CalibrationConfig& c) {
  if (c.params.empty()) {
    throw TrialError("calibrate-errors: give at least one --param NAME=LO:HI (names: mearm sweep --list-params); "
                     "without one only --profile paper has values to fit");
  }
  if (c.params.size() > 32) throw TrialError("calibrate-errors: " + std::to_string(c.params.size()) + " --param: fit at most 32 values at once");
  std::vector<FitParam> out;
  for (const std::string& text : c.params) {
    const std::size_t eq = text.find('=');
    FitParam p;
    p.name = text.substr(0, eq);
    const std::string range = eq == std::string::npos ? "" : text.substr(eq + 1);
    const std::size_t colon = range.find(':');
    if (colon == std::string::npos || !ParseNumber(range.substr(0, colon), &p.lo) ||
        !ParseNumber(range.substr(colon + 1), &p.hi) || !(p.lo < p.hi)) {
      throw TrialError("calibrate-errors: --param " + p.name + "='" + range +
                       "': give the range to search as LO:HI, finite numbers with LO < HI");
    }
    for (const FitParam& q : out) {
      if (q.name == p.name) throw TrialError("calibrate-errors: --param " + p.name + " is given twice: give its range once");
    }
    std::string start;
    try {
      start = ModelValue(c.campaign, p.name);
    } catch (const TrialError& e) {
      const std::string why = e.what();
      throw TrialError("calibrate-errors: " + (why.rfind("sweep: ", 0) == 0 ? why.substr(7) : why));
    }
    p.start_text = start;
    if (!ParseNumber(start, &p.start)) {
      throw TrialError("calibrate-errors: --param " + p.name + ": its value in the files, '" + start + "', is not a finite number to start from");
    }
    if (p.start < p.lo || p.start > p.hi) {
      throw TrialError("calibrate-errors: --param " + p.name + "=" + range + ": the files' value " + Fixed(p.start) +
                       " is outside the range: give a range that holds it");
    }
    out.push_back(p);
  }
  return out;
}

void ValidateSettings(const CalibrationConfig& c) {
  if (c.seeds.empty()) throw TrialError("calibrate-errors: give --seeds, e.g. 1-5 or 1,3,7");
  if (c.seeds.size() > static_cast<std::size_t>(CalibrationConfig::kMaxSeeds)) {
    throw TrialError("calibrate-errors: --seeds: " + std::to_string(c.seeds.size()) + " seeds, at most " +
                     std::to_string(CalibrationConfig::kMaxSeeds));
  }
  if (std::set<std::uint64_t>(c.seeds.begin(), c.seeds.end()).size() != c.seeds.size()) {
    throw TrialError("calibrate-errors: --seeds names a seed twice: give each once");
  }
  if (c.stages < 1 || c.stages > CalibrationConfig::kMaxStages) {
    throw TrialError("calibrate-errors: --stages " + std::to_string(c.stages) + " must be in 1.." +
                     std::to_string(CalibrationConfig::kMaxStages));
  }
  const long long last_trials = static_cast<long long>(c.trials) << (c.stages - 1);
  if (c.trials < 1 || last_trials > CampaignConfig::kMaxTrials) {
    throw TrialError("calibrate-errors: --trials " + std::to_string(c.trials) + " doubled over " + std::to_string(c.stages) +
                     " stages must stay in 1.." + std::to_string(CampaignConfig::kMaxTrials));
  }
  if (c.max_evaluations < 1 || c.max_evaluations > 10000) {
    throw TrialError("calibrate-errors: --max-evaluations " + std::to_string(c.max_evaluations) + " must be in 1..10000");
  }
  if (!(c.min_step > 0.0 && c.min_step <= kFirstStep)) {
    throw TrialError("calibrate-errors: --min-step " + Fixed(c.min_step) + " must be in (0, 0.25] (a fraction of each range)");
  }
  if (c.campaign.arms != 0) throw TrialError("calibrate-errors: --arms: a calibration fits one arm (the profile's own)");
  if (c.campaign.IsSlice()) throw TrialError("calibrate-errors: a calibration runs whole campaigns, not slices");
  try {
    CampaignConfig probe = c.campaign;
    probe.trials = static_cast<int>(last_trials);
    probe.Validate();
  } catch (const std::invalid_argument& e) {
    throw TrialError("calibrate-errors: " + std::string(e.what()));
  }
}

std::string EvalDir(const std::string& out, int k) {
  char name[32];
  std::snprintf(name, sizeof name, "/eval_%03d", k);
  return out + name;
}

Json SettingsJson(const CalibrationConfig& c, const std::vector<FitParam>& params, const std::string& targets) {
  Json p = Json::array();
  for (const FitParam& q : params) p.push_back({{"name", q.name}, {"range", {q.lo, q.hi}}, {"start", q.start}});
  Json j = {{"targets", fs::weakly_canonical(targets).string()},  {"seeds", c.seeds},
          {"params", p},                {"trials", c.trials},
          {"stages", c.stages},         {"max_evaluations", c.max_evaluations},
          {"min_step", c.min_step},     {"profile", c.campaign.profile},
          {"area", c.campaign.area},    {"backend", ToString(c.campaign.backend)},
          {"search", "compass search, steps halved from 0.25 of each range; trials doubled each stage"}};
  if (c.campaign.per_color != 4) j["per_color"] = c.campaign.per_color;  // fits on the paper's 12 read as before
  return j;
}

Json CandidateJson(const Candidate& k, const std::vector<FitParam>& params) {
  Json values = Json::object();
  for (std::size_t i = 0; i < params.size(); ++i) values[params[i].name] = k.values[i];
  Json targets = Json::array();
  for (const TargetScore& s : k.scores) {
    targets.push_back({{"name", s.name}, {"figure", std::isfinite(s.figure) ? Json(s.figure) : Json()}, {"loss", s.loss}});
  }
  return {{"index", k.index}, {"stage", k.stage}, {"trials", k.trials}, {"values", values}, {"loss", k.loss}, {"targets", targets}};
}

// The search's state and its files (rank 0 writes them).
class Search {
 public:
  Search(const CalibrationConfig& c, std::vector<FitParam> params, Targets targets, CampaignRanks* ranks,
         CalibrationProgress progress)
      : c_(c), params_(std::move(params)), targets_(std::move(targets)), ranks_(ranks), progress_(std::move(progress)) {}

  // The candidate at fractions `u` of each range, in `stage`: scored once.
  const Candidate& Score(const std::vector<double>& u, int stage) {
    std::vector<std::string> values;
    for (std::size_t i = 0; i < params_.size(); ++i) {
      const FitParam& p = params_[i];
      values.push_back(u[i] == start_u_[i] ? StartText(i) : Fixed(p.lo + u[i] * (p.hi - p.lo)));
    }
    const auto key = std::make_pair(stage, values);
    if (const auto it = scored_.find(key); it != scored_.end()) return outcome_.candidates[it->second];
    Candidate k{.index = static_cast<int>(outcome_.candidates.size()), .stage = stage,
                .trials = c_.trials << stage, .values = values, .scores = {}, .loss = 0.0};
    RunCandidate(&k);
    scored_[key] = k.index;
    outcome_.candidates.push_back(k);
    WriteFiles();
    auto [best, fresh] = best_loss_.try_emplace(stage, k.loss);
    if (!fresh) best->second = std::min(best->second, k.loss);
    if (progress_) progress_(k, Evaluations(), best->second);
    return outcome_.candidates.back();
  }

  std::vector<double> StartU() {
    if (start_u_.empty()) {
      for (const FitParam& p : params_) start_u_.push_back((p.start - p.lo) / (p.hi - p.lo));
    }
    return start_u_;
  }
  int Evaluations() const { return static_cast<int>(outcome_.candidates.size()); }
  CalibrationOutcome& outcome() { return outcome_; }
  const std::vector<FitParam>& params() const { return params_; }

  // DIR/profile/: the model files with the best candidate's values.
  void WriteProfile() {
    if (c_.campaign.rank > 0) return;
    // Written beside, then renamed: a kill leaves the old profile or the new one, never half of one.
    const std::string dir = c_.campaign.out + "/profile", fresh = dir + ".tmp", old = dir + ".old";
    fs::remove_all(fresh);
    (void)CampaignWithValues(c_.campaign, Assignments(outcome_.candidates[outcome_.best].values), fresh);
    fs::remove_all(old);
    if (fs::exists(dir)) fs::rename(dir, old);
    fs::rename(fresh, dir);
    fs::remove_all(old);
  }

 private:
  // The files' own text for a value the search has not moved (no rounding).
  const std::string& StartText(std::size_t i) const { return params_[i].start_text; }

  std::vector<std::string> Assignments(const std::vector<std::string>& values) const {
    std::vector<std::string> a;
    for (std::size_t i = 0; i < params_.size(); ++i) a.push_back(params_[i].name + "=" + values[i]);
    return a;
  }

  // One campaign a seed on the candidate's files; rank 0 scores them and
  // tells every rank the loss.
  void RunCandidate(Candidate* k) {
    const std::string dir = c_.campaign.rank > 0 ? RankDir() + EvalDir("", k->index) : EvalDir(c_.campaign.out, k->index);
    const CampaignConfig base = CampaignWithValues(c_.campaign, Assignments(k->values), dir + "/inputs");
    std::vector<Json> summaries;
    for (const std::uint64_t seed : c_.seeds) {
      CampaignConfig s = base;
      s.seed = seed;
      s.trials = k->trials;
      s.out = dir + "/seed_" + std::to_string(seed);
      const CampaignOutcome o = RunCampaign(s, {}, {}, ranks_);
      outcome_.trials_run += k->trials;
      if (c_.campaign.rank == 0) summaries.push_back(Json::parse(ReadFileBytes(s.out + "/summary.json", "calibrate-errors:")));
      (void)o;
    }
    if (c_.campaign.rank == 0) Judge(summaries, k);
    if (ranks_) k->loss = std::bit_cast<double>(ranks_->Broadcast(std::bit_cast<long long>(k->loss)));
    if (c_.campaign.rank > 0) fs::remove_all(dir);
  }

  // Each target's loss on its figure's mean over the seeds (the seeds' own
  // noise averages out; a seed that gave no figure is left out of the mean).
  void Judge(const std::vector<Json>& summaries, Candidate* k) const {
    k->loss = 0.0;
    for (const Target& t : targets_.targets) {
      double sum = 0.0;
      int given = 0;
      for (std::size_t i = 0; i < summaries.size(); ++i) {
        const double v = FigureOf(summaries[i], t.figure, "seed " + std::to_string(c_.seeds[i]));
        if (std::isfinite(v)) sum += v, ++given;
      }
      const double figure = given > 0 ? sum / given : std::numeric_limits<double>::quiet_NaN();
      k->scores.push_back({.name = t.name, .figure = figure, .loss = t.weight * TargetLoss(t, figure)});
      k->loss += k->scores.back().loss;
    }
  }

  std::string RankDir() {
    if (rank_dir_.empty()) {
      char dir_template[] = "/tmp/mearm_calibrate_rank_XXXXXX";
      const char* tmp = mkdtemp(dir_template);
      if (!tmp) throw TrialError("calibrate-errors: rank " + std::to_string(c_.campaign.rank) + ": cannot make a folder in /tmp");
      rank_dir_ = tmp;
    }
    return rank_dir_;
  }

  void WriteFiles() const {
    if (c_.campaign.rank > 0) return;
    Json all = Json::array();
    std::string csv = "index,stage,trials";
    for (const FitParam& p : params_) csv += "," + p.name;
    csv += ",loss\n";
    for (const Candidate& k : outcome_.candidates) {
      all.push_back(CandidateJson(k, params_));
      csv += std::to_string(k.index) + "," + std::to_string(k.stage) + "," + std::to_string(k.trials);
      for (const std::string& v : k.values) csv += "," + v;
      char loss[32];
      std::snprintf(loss, sizeof loss, "%.6g", k.loss);
      csv += std::string(",") + loss + "\n";
    }
    Json doc = {{"settings", SettingsJson(c_, params_, targets_.path)}, {"candidates", all}};
    if (outcome_.best >= 0 && outcome_.best < static_cast<int>(outcome_.candidates.size()) && done_) {
      doc["start"] = outcome_.start;
      doc["best"] = outcome_.best;
      doc["trials_run"] = outcome_.trials_run;
      doc["wall_s"] = outcome_.wall_s;
    }
    io::WriteFileAtomically(c_.campaign.out + "/evaluations.csv", csv);
    io::WriteFileAtomically(c_.campaign.out + "/calibration.json", doc.dump(2) + "\n");
  }

 public:
  void Finish() {
    done_ = true;
    WriteFiles();
    if (c_.campaign.rank == 0) {
      std::vector<std::string> names;
      for (const FitParam& p : params_) names.push_back(p.name);
      io::WriteFileAtomically(c_.campaign.out + "/loss.md", LossTable(outcome_, names));
    }
    if (!rank_dir_.empty()) fs::remove_all(rank_dir_);
  }

 private:
  const CalibrationConfig& c_;
  std::vector<FitParam> params_;
  Targets targets_;
  CampaignRanks* ranks_;
  CalibrationProgress progress_;
  std::map<int, double> best_loss_;  ///< by stage
  std::vector<double> start_u_;
  std::map<std::pair<int, std::vector<std::string>>, int> scored_;
  CalibrationOutcome outcome_;
  std::string rank_dir_;
  bool done_ = false;
};

// One stage of the compass search from `u`; returns the best point.
std::vector<double> SearchStage(Search& search, std::vector<double> u, int stage, const CalibrationConfig& c) {
  double best = search.Score(u, stage).loss;
  for (double step = kFirstStep / std::pow(2.0, stage); step >= c.min_step && search.Evaluations() < c.max_evaluations;) {
    bool moved = false;
    for (std::size_t i = 0; i < u.size() && search.Evaluations() < c.max_evaluations; ++i) {
      for (const double sign : {1.0, -1.0}) {
        std::vector<double> v = u;
        v[i] = std::clamp(u[i] + sign * step, 0.0, 1.0);
        if (v[i] == u[i] || search.Evaluations() >= c.max_evaluations) continue;
        const double loss = search.Score(v, stage).loss;
        if (loss < best) {
          best = loss;
          u = v;
          moved = true;
          break;
        }
      }
    }
    if (!moved) step /= 2.0;
  }
  return u;
}

}  // namespace

std::vector<std::string> PaperFitParams() {
  return {"servos.profiles.paper.base.deadband_deg=0:2.4", "servos.profiles.paper.shoulder.deadband_deg=0:4.4",
          "servos.profiles.paper.elbow.deadband_deg=0:3", "servos.profiles.paper.shoulder.backlash_deg=0:2",
          "errors.profiles.paper.camera_shake_std_deg[0]=0:1", "errors.profiles.paper.camera_shake_std_deg[1]=0:1.5"};
}

std::string LossTable(const CalibrationOutcome& o, const std::vector<std::string>& param_names) {
  const Candidate& start = o.candidates.at(static_cast<std::size_t>(o.start));
  const Candidate& best = o.candidates.at(static_cast<std::size_t>(o.best));
  std::string t = "| target | start figure | start loss | fitted figure | fitted loss |\n|---|---|---|---|---|\n";
  char row[256];
  for (std::size_t i = 0; i < best.scores.size(); ++i) {
    std::snprintf(row, sizeof row, "| %s | %.4g | %.3f | %.4g | %.3f |\n", best.scores[i].name.c_str(), start.scores[i].figure,
                  start.scores[i].loss, best.scores[i].figure, best.scores[i].loss);
    t += row;
  }
  std::snprintf(row, sizeof row, "| loss | | %.3f | | %.3f |\n\nfitted (candidate %d, %d trials a seed):", start.loss,
                best.loss, best.index, best.trials);
  t += row;
  for (std::size_t i = 0; i < param_names.size() && i < best.values.size(); ++i) t += " " + param_names[i] + "=" + best.values[i];
  std::snprintf(row, sizeof row, "\n%zu candidates, %d trials\n", o.candidates.size(), o.trials_run);
  return t + row;
}

double TargetLoss(const Target& t, double figure) {
  if (!std::isfinite(figure)) return kLossOfAMissingFigure;
  if (t.kind == Target::Kind::kAtLeast) {
    if (figure >= t.value) return 0.0;
    const double scale = t.value > 0.0 && t.value < 1.0 ? 1.0 - t.value : std::max(std::abs(t.value), 1.0);
    const double d = (t.value - figure) / scale;
    return d * d;
  }
  const double half_band = (t.Hi() - t.Lo()) / 2.0;
  const double d = (figure - t.value) / half_band;
  return d * d;
}

CalibrationOutcome RunCalibration(const CalibrationConfig& config, const CalibrationProgress& progress,
                                  const JoinRanks& join) {
  const auto t0 = std::chrono::steady_clock::now();
  if (config.campaign.ranks > 1 && !join) {
    throw TrialError("calibrate-errors: " + std::to_string(config.campaign.ranks) + " ranks, but no MPI to join them");
  }
  ValidateSettings(config);
  Targets targets = LoadTargets(config.targets.empty() ? config::ShippedPaperTargetsPath() : config.targets);
  std::vector<FitParam> params = ParseFitParams(config);
  const CampaignConfig& out = config.campaign;
  if (out.rank == 0) {
    io::CheckOutputDir(out.out, {.option = "calibrate-errors: --out",
                                 .own_names = {"calibration.json", "evaluations.csv", "loss.md", "eval_*", "profile", "profile.tmp", "profile.old"},
                                 .force = out.force || out.resume});
    const std::string path = out.out + "/calibration.json";
    if (!out.resume && !out.force && fs::exists(path)) {
      throw TrialError("calibrate-errors: --out " + out.out + " holds a calibration: add --resume to finish it, or --force "
                       "to start it again");
    }
    if (out.resume && fs::exists(path)) {
      const Json before = Json::parse(ReadFileBytes(path, "calibrate-errors:"), nullptr, false);
      if (before.is_discarded() || !before.contains("settings") ||
          before["settings"] != SettingsJson(config, params, targets.path)) {
        throw TrialError("calibrate-errors: --resume with other targets, seeds, params, trials or settings than " + path +
                         " holds: give the same, or start again in another --out");
      }
    }
    fs::create_directories(out.out);
  }
  std::unique_ptr<CampaignRanks> ranks;
  if (out.ranks > 1) ranks = join();
  // Resuming: each candidate's campaigns resume (the search replays itself,
  // so the candidates are the same); without it every campaign starts anew.
  CalibrationConfig c = config;
  c.campaign.resume = true;
  c.campaign.force = false;
  if (!config.campaign.resume && out.rank == 0) {
    for (const auto& entry : fs::directory_iterator(out.out)) {
      if (entry.path().filename().string().rfind("eval_", 0) == 0) fs::remove_all(entry.path());
    }
  }
  Search search(c, std::move(params), std::move(targets), ranks.get(), progress);
  std::vector<double> u = search.StartU();
  for (int stage = 0; stage < c.stages; ++stage) {
    if (stage > 0 && search.Evaluations() >= c.max_evaluations) break;  // the last stage searched holds the best
    u = SearchStage(search, u, stage, c);
    CalibrationOutcome& o = search.outcome();
    o.best = search.Score(u, stage).index;
    o.start = search.Score(search.StartU(), stage).index;  // the files' values, on this stage's trials
  }
  CalibrationOutcome& o = search.outcome();
  o.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  o.rank_share_only = out.rank > 0;
  search.WriteProfile();
  search.Finish();
  return o;
}

}  // namespace mearm::trial
