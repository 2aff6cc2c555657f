#include "trial/summary.h"

#include <array>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <vector>

#include "trial/run_trial.h"
#include "control/sorting_controller.h"
#include "stats/descriptive.h"
#include "stats/weibull.h"

namespace mearm::trial {

namespace {

using Json = nlohmann::ordered_json;

// The paper's threshold: every first pick with an xyz error under 1.2 cm
// lifted its object (Table 9's discussion).
constexpr double kLiftErrorCm = 1.2;

std::vector<std::string> SplitCsv(const std::string& line) {
  // Every comma separates two cells: "a,b," is three, the last empty.
  std::vector<std::string> cells(1);
  for (const char c : line) {
    if (c == ',') cells.emplace_back();
    else cells.back() += c;
  }
  return cells;
}

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int Column(const std::string& path, const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) return static_cast<int>(i);
    }
    throw TrialError(path + ": no column '" + name + "'");
  }
};

Table ReadCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw TrialError(path + ": cannot read it");
  Table t;
  std::string line;
  if (!std::getline(in, line)) throw TrialError(path + ": empty (no header)");
  t.header = SplitCsv(line);
  for (int n = 2; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    t.rows.push_back(SplitCsv(line));
    if (t.rows.back().size() != t.header.size()) {
      throw TrialError(path + ":" + std::to_string(n) + ": " + std::to_string(t.rows.back().size()) + " cells, the header has " +
                       std::to_string(t.header.size()));
    }
  }
  return t;
}

double Number(const std::string& path, const std::string& cell) {
  try {
    std::size_t used = 0;
    const double v = std::stod(cell, &used);
    if (used == cell.size()) return v;
  } catch (const std::exception&) {
  }
  throw TrialError(path + ": '" + cell + "' is not a number");
}

Json SummaryJson(const stats::Summary& s) {
  return {{"mean", s.mean}, {"std", s.std}, {"max", s.max}, {"min", s.min}};
}

}  // namespace

std::vector<std::string> SummaryColors() {
  std::vector<std::string> colors = control::SortingOptions{}.color_order;
  colors.push_back("total");
  return colors;
}

std::string TrialsCsvHeader() {
  return "trial,seed,objects,picked,placed,first_picks,first_picks_ok,skipped,routes,sim_s,wall_s,warnings,error_seed,lux,"
         "offset_base_deg,offset_shoulder_deg,offset_elbow_deg\n";
}

Json SummariseCampaign(const std::string& dir, std::uint64_t seed, const std::string& profile) {
  const std::string routes_path = dir + "/routes.csv", trials_path = dir + "/trials.csv";
  const Table routes = ReadCsv(routes_path);
  const Table trials = ReadCsv(trials_path);
  const int c_trial = routes.Column(routes_path, "trial"), c_body = routes.Column(routes_path, "body");
  const int c_color = routes.Column(routes_path, "color"), c_step = routes.Column(routes_path, "step");
  const int c_success = routes.Column(routes_path, "success");
  const char* axes[] = {"err_x_cm", "err_y_cm", "err_z_cm", "err_xy_cm", "err_xyz_cm"};
  std::map<std::string, std::vector<double>> err;
  std::vector<double> xyz;
  std::vector<double> pick_err;
  std::vector<char> pick_ok;
  std::map<std::string, std::array<int, 4>> by_color;  // first picks, ok; places, ok
  std::map<std::pair<int, std::string>, bool> seen_pick;  // (trial, body) → its first pick already counted
  std::array<int, 4> first_by_error{};  // first picks below 1.2 cm, lifted; at or above, lifted
  int c_axis[5];
  for (int k = 0; k < 5; ++k) c_axis[k] = routes.Column(routes_path, axes[k]);
  for (const auto& r : routes.rows) {
    for (int k = 0; k < 5; ++k) err[axes[k]].push_back(Number(routes_path, r[c_axis[k]]));
    const bool ok = r[c_success] == "1";
    const std::string& color = r[c_color];
    if (r[c_step] == "pick") {
      const auto key = std::make_pair(static_cast<int>(Number(routes_path, r[c_trial])), r[c_body]);
      pick_err.push_back(err["err_xyz_cm"].back());
      pick_ok.push_back(ok);
      if (!seen_pick[key]) {
        seen_pick[key] = true;
        const int bin = err["err_xyz_cm"].back() < kLiftErrorCm ? 0 : 2;
        ++first_by_error[bin];
        first_by_error[bin + 1] += ok;
        ++by_color[color][0];
        by_color[color][1] += ok;
        ++by_color["total"][0];
        by_color["total"][1] += ok;
      }
    } else if (!r[c_body].empty()) {  // a place after a missed pick carried nothing: not a place attempt
      ++by_color[color][2];
      by_color[color][3] += ok;
      ++by_color["total"][2];
      by_color["total"][3] += ok;
    }
  }
  if (routes.rows.empty()) throw TrialError(routes_path + ": no routes yet");
  Json error_cm = Json::object();
  for (const char* a : axes) {
    std::string key = a;
    key = key.substr(4, key.size() - 7);  // err_x_cm → x
    error_cm[key] = SummaryJson(stats::Describe(err[a]));
  }
  const std::vector<double>& e = err["err_xyz_cm"];
  Json weibull = nullptr, weibull_error = nullptr;
  try {
    const stats::WeibullFit w = stats::FitWeibull(e);
    weibull = {{"shape", w.shape},
               {"scale", w.scale},
               {"confidence", w.confidence},
               {"shape_ci", {w.shape_ci.lo, w.shape_ci.hi}},
               {"scale_ci", {w.scale_ci.lo, w.scale_ci.hi}}};
  } catch (const stats::StatsError& fit_error) {
    weibull_error = fit_error.what();  // fewer than two routes, all equal, or one at zero: no fit
  }
  auto rates = [&](int n, int ok) {
    Json j = Json::object();
    for (const std::string& c : SummaryColors()) {
      const auto it = by_color.find(c);
      j[c] = it == by_color.end() || it->second[n] == 0 ? Json(nullptr)
                                                         : Json(static_cast<double>(it->second[ok]) / it->second[n]);
    }
    return j;
  };
  auto by_error = [&](int k) {
    const int n = first_by_error[k], lifted = first_by_error[k + 1];
    return Json{{"picks", n}, {"lifted", lifted}, {"rate", n == 0 ? Json(nullptr) : Json(static_cast<double>(lifted) / n)}};
  };
  const stats::Histogram h = stats::MakeHistogram(e, 0.05);
  Json pdf = Json::array();
  for (std::size_t k = 0; k < h.count.size(); ++k) {
    pdf.push_back({{"error_cm", h.BinCentre(k)}, {"count", h.count[k]}, {"density", h.density[k]}});
  }
  const std::unique_ptr<bool[]> ok_arr(new bool[pick_ok.size()]);
  for (std::size_t i = 0; i < pick_ok.size(); ++i) ok_arr[i] = pick_ok[i] != 0;
  Json vs = Json::array();
  if (!pick_err.empty()) {
    for (const stats::SuccessBin& b :
         stats::SuccessAgainstError(pick_err, std::span<const bool>(ok_arr.get(), pick_ok.size()), 0.1)) {
      vs.push_back({{"error_lo_cm", b.error_lo}, {"error_hi_cm", b.error_hi}, {"picks", b.n}, {"success", b.rate()}});
    }
  }
  return {{"routes", routes.rows.size()},
          {"trials", trials.rows.size()},
          {"seed", seed},
          {"profile", profile},
          {"error_cm", error_cm},
          {"weibull", weibull},
          {"weibull_error", weibull_error},
          {"pick_success", rates(0, 1)},
          {"place_success", rates(2, 3)},
          {"p_error_below_1_2cm", stats::FractionBelow(e, kLiftErrorCm)},
          {"first_picks_by_error", {{"below_1_2cm", by_error(0)}, {"at_or_above_1_2cm", by_error(2)}}},
          {"pick_success_against_error", vs},
          {"error_pdf", {{"bin_cm", 0.05}, {"bins", pdf}}}};
}

}  // namespace mearm::trial
