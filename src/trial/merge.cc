#include "trial/merge.h"

#include <algorithm>
#include <filesystem>
#include <string>

#include "core/json.h"

#include "io/atomic_file.h"
#include "io/journal.h"
#include "io/output_dir.h"
#include "trial/campaign.h"
#include "trial/campaign_files.h"
#include "trial/outputs.h"
#include "trial/report.h"
#include "trial/run_trial.h"

namespace mearm::trial {

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

struct Slice {
  std::string dir;
  Json campaign;  ///< its campaign.json, without "slice"
  int trials = 0, first = 0, end = 0;
};

// "trial 3 is", "trials 2..3 are".
std::string RangeIs(int first, int end) {
  return end - first == 1 ? "trial " + std::to_string(first) + " is"
                          : "trials " + std::to_string(first) + ".." + std::to_string(end - 1) + " are";
}

int SliceInt(const Json& slice, const char* key, const std::string& path) {
  const Json v = slice.value(key, Json());
  if (!v.is_number_integer() || v.get<long long>() < 0 || v.get<long long>() > CampaignConfig::kMaxTrials) {
    throw TrialError("merge: " + path + ": slice." + key + " " + v.dump() + " must be a trial count in 0.." +
                     std::to_string(CampaignConfig::kMaxTrials) + ": give a folder montecarlo --trials-range wrote");
  }
  return v.get<int>();
}

Slice ReadSlice(const std::string& dir) {
  const std::string path = dir + "/campaign.json";
  if (!fs::exists(path)) {
    throw TrialError("merge: " + dir + (fs::exists(path + ".partial") ? " is a slice still running or stopped: finish it "
                                                                       "with montecarlo --resume, then merge"
                                                                     : " holds no campaign.json: give the --out folders "
                                                                       "of montecarlo --trials-range"));
  }
  Slice s{.dir = dir, .campaign = {}};
  try {
    s.campaign = Json::parse(ReadFileBytes(path, "merge:"));
  } catch (const nlohmann::json::exception&) {
    throw TrialError("merge: " + path + ": not the JSON a campaign writes: give a folder montecarlo wrote");
  }
  const Json slice = s.campaign.is_object() ? s.campaign.value("slice", Json()) : Json();
  if (!slice.is_object()) {
    throw TrialError("merge: " + dir + " is a whole campaign, not a slice: give the --out folders of montecarlo "
                     "--trials-range A:B");
  }
  s.trials = SliceInt(slice, "trials", path);
  s.first = SliceInt(slice, "first", path);
  s.end = SliceInt(slice, "end", path);
  if (s.first >= s.end || s.end > s.trials) {
    throw TrialError("merge: " + path + ": slice " + slice.dump() + " is not A:B with A < B <= trials");
  }
  s.campaign.erase("slice");
  return s;
}

// The slices are one campaign's: what montecarlo's --resume checks, alike
// (the files by content: the paths may differ from machine to machine).
void CheckOneCampaign(const Slice& a, const Slice& b) {
  if (a.trials != b.trials) {
    throw TrialError("merge: " + b.dir + " is a slice of " + std::to_string(b.trials) + " trials, " + a.dir + " of " +
                     std::to_string(a.trials) + ": slices of different campaigns");
  }
  for (const char* key : {"seed", "profile", "area", "per_color", "fingerprints"}) {
    if (a.campaign.value(key, Json()) != b.campaign.value(key, Json())) {
      throw TrialError("merge: " + b.dir + " has " + key + " " + b.campaign.value(key, Json()).dump() + ", " + a.dir +
                       " has " + key + " " + a.campaign.value(key, Json()).dump() + ": slices of different campaigns");
    }
  }
}

// Ordered by their first trial, the slices cover 0..trials-1 once each.
void CheckCover(const std::vector<Slice>& slices) {
  int next = 0;
  for (std::size_t i = 0; i < slices.size(); ++i) {
    const Slice& s = slices[i];
    if (s.first > next) {
      throw TrialError("merge: " + RangeIs(next, s.first) + " in no slice (" + s.dir + " begins at trial " +
                       std::to_string(s.first) + "): run montecarlo --trials-range " + std::to_string(next) + ":" +
                       std::to_string(s.first) + " and merge it too");
    }
    if (s.first < next) {
      throw TrialError("merge: " + RangeIs(s.first, std::min(next, s.end)) + " in both " + slices[i - 1].dir + " and " +
                       s.dir + ": give each trial once");
    }
    next = s.end;
  }
  if (next != slices.front().trials) {
    throw TrialError("merge: " + RangeIs(next, slices.front().trials) + " in no slice (the campaign has " +
                     std::to_string(slices.front().trials) + " trials): run montecarlo --trials-range " + std::to_string(next) + ":" +
                     std::to_string(slices.front().trials) + " and merge it too");
  }
}

}  // namespace

MergeOutcome MergeCampaigns(const MergeConfig& c, const config::ArmConfig& arm) {
  if (c.slices.empty()) throw TrialError("merge: give the slices' folders");
  std::vector<Slice> slices;
  for (const std::string& dir : c.slices) {
    slices.push_back(ReadSlice(dir));
    CheckOneCampaign(slices.front(), slices.back());
  }
  std::stable_sort(slices.begin(), slices.end(), [](const Slice& a, const Slice& b) { return a.first < b.first; });
  CheckCover(slices);
  std::string trials = CampaignCsvHeader(CampaignCsv::kTrials), routes = RoutesCsvHeader(Backend::kSim),
              timing = "trial,wall_s\n";
  for (const Slice& s : slices) {
    const KeptRows kept = KeepAgreeingRows(s.dir + "/trials.csv", s.dir + "/routes.csv", s.dir + "/timing.csv", s.first);
    if (kept.trials != s.end - s.first || !kept.notes.empty()) {
      throw TrialError("merge: " + s.dir + " holds " + std::to_string(kept.trials) + " of its " +
                       std::to_string(s.end - s.first) + " trials whole" +
                       (kept.notes.empty() ? "" : " (" + kept.notes.front() + ")") +
                       ": finish it with montecarlo --resume, then merge");
    }
    trials += kept.trials_rows;
    routes += kept.routes_rows;
    timing += kept.timing_rows;
  }
  io::CheckOutputDir(c.out, {.option = "merge: --out", .own_names = CampaignOutputNames(), .force = c.force});
  fs::create_directories(c.out);
  const FolderLock lock(c.out, "merge: --out " + c.out);
  for (const char* name : {"/trials.csv.partial", "/routes.csv.partial", "/timing.csv.partial", "/campaign.json.partial"}) {
    fs::remove(c.out + name);  // a stopped campaign's there (--force): the merged campaign replaces it
  }
  fs::remove_all(c.out + "/.workers");
  // The rows first, campaign.json last: a kill before it leaves no folder `report` takes for whole.
  fs::remove(c.out + "/campaign.json");
  io::WriteFileAtomically(c.out + "/routes.csv", routes);
  io::WriteFileAtomically(c.out + "/timing.csv", timing);
  io::WriteFileAtomically(c.out + "/trials.csv", trials);
  // Every slice lists the same arms (the whole campaign's, from the config they share).
  if (fs::exists(slices.front().dir + "/arms.csv")) {
    io::WriteFileAtomically(c.out + "/arms.csv", ReadFileBytes(slices.front().dir + "/arms.csv", "merge:"));
  }
  io::WriteFileAtomically(c.out + "/campaign.json", slices.front().campaign.dump(2) + "\n");
  return {.trials = slices.front().trials, .report_incomplete = WriteReport(c.out, arm)};
}

}  // namespace mearm::trial
