#include "trial/sweep.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <random>
#include <sstream>

#include "core/json.h"
#include <yaml-cpp/yaml.h>

#include "config/paths.h"
#include "config/yaml_edit.h"
#include "io/atomic_file.h"
#include "io/output_dir.h"
#include "stats/bootstrap.h"
#include "stats/seeding.h"
#include "config/vision_config.h"
#include "sim/camera.h"
#include "sim/scene.h"
#include "trial/campaign_files.h"
#include "trial/model_files.h"
#include "trial/report.h"
#include "trial/run_trial.h"
#include "trial/summary.h"

namespace mearm::trial {

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

// A model file a sweep can edit: the prefix of its names and where it is
// (or, for what is built in, its text).
struct ModelFile {
  std::string prefix;  ///< "errors"
  std::string path;
  std::string text;    ///< a built-in detection profile, the scene's camera mount
};

// The detection profile as a file: the campaign's, or the built-in one written out.
ModelFile DetectionFile(const CampaignConfig& c) {
  if (const auto built_in = vision::BuiltInProfile(c.detection)) {
    return {"detection", "the built-in detection profile '" + c.detection + "'", config::DetectionProfileYaml(*built_in)};
  }
  return {"detection", c.detection, ""};
}

// The overhead camera's mount: the campaign's file, or where the scene hangs it.
ModelFile CameraFile(const CampaignConfig& c) {
  if (!c.camera_mount.empty()) return {"camera", c.camera_mount, ""};
  const std::unique_ptr<sim::Twin> cell = sim::LoadLayoutScene(sim::Layout{}, "the default cell");
  return {"camera", "the scene's overhead camera", CameraMountYaml(sim::MountOf(cell->model(), "overhead"))};
}

std::vector<ModelFile> ModelFiles(const CampaignConfig& c) {
  auto or_shipped = [](const std::string& p, const std::string& shipped) { return p.empty() ? shipped : p; };
  return {{"errors", or_shipped(c.errors_file, config::ShippedErrorConfigPath()), ""},
          {"servos", or_shipped(c.servo_file, config::ShippedServoConfigPath()), ""},
          {"arm", or_shipped(c.arm_config, config::ShippedArmConfigPath()), ""},
          DetectionFile(c),
          CameraFile(c)};
}

YAML::Node LoadModel(const ModelFile& f) {
  try {
    return f.text.empty() ? YAML::LoadFile(f.path) : YAML::Load(f.text);
  } catch (const YAML::Exception& e) {
    throw TrialError("sweep: " + f.path + ": not YAML (" + std::string(e.what()) + ")");
  }
}

bool IsFiniteNumber(const std::string& text, double* value = nullptr) {
  if (text.empty() || text.size() > 64) return false;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (*end != '\0' || errno == ERANGE || !std::isfinite(v)) return false;
  if (value) *value = v;
  return true;
}

// The names of `f`'s numeric values (not a solver's name), in file order.
std::vector<std::string> NumericNames(const ModelFile& f) {
  const YAML::Node root = LoadModel(f);
  const std::vector<std::string> leaves = config::ScalarLeafPaths(root);  // the walk below visits them in this order
  std::vector<std::string> numeric;
  std::size_t k = 0;
  std::function<void(const YAML::Node&)> walk = [&](const YAML::Node& n) {
    if (n.IsScalar()) {
      const std::string t = n.Scalar();
      if (IsFiniteNumber(t) || t == ".inf" || t == "-.inf") numeric.push_back(f.prefix + "." + leaves[k]);
      ++k;
    } else if (n.IsMap()) {
      for (const auto& kv : n) walk(kv.second);
    } else if (n.IsSequence()) {
      for (std::size_t i = 0; i < n.size(); ++i) walk(n[i]);
    }
  };
  walk(root);
  return numeric;
}

struct Param {
  std::string name;               ///< "errors.profiles.paper.lux[0]"
  std::size_t file = 0;           ///< into ModelFiles
  std::string path;               ///< within the file
  std::vector<std::string> values;  ///< grid values, as given
  double lo = 0, hi = 0;          ///< --random range
};

// One line naming a bad name, with the names under its longest valid prefix.
[[noreturn]] void RefuseName(const std::string& name, const std::vector<std::string>& names) {
  std::string prefix = name;
  std::vector<std::string> near;
  while (true) {
    for (const std::string& n : names) {
      if (n.rfind(prefix, 0) == 0 && (n.size() == prefix.size() || n[prefix.size()] == '.' || n[prefix.size()] == '[')) {
        near.push_back(n);
      }
    }
    if (!near.empty() || prefix.empty()) break;
    const std::size_t cut = prefix.find_last_of(".[");
    prefix = cut == std::string::npos ? "" : prefix.substr(0, cut);
  }
  std::string listed;
  if (prefix.empty()) {
    listed = "errors.*, servos.*, arm.*, detection.*, camera.*";
  } else {
    for (std::size_t i = 0; i < near.size() && i < 40; ++i) listed += (i ? ", " : "") + near[i];
    if (near.size() > 40) listed += ", ... (" + std::to_string(near.size()) + " in all)";
  }
  throw TrialError("sweep: --param '" + name + "' is not a value of the model files; valid names" +
                   (prefix.empty() ? "" : " under '" + prefix + "'") + ": " + listed +
                   " (every name: mearm sweep --list-params)");
}

std::vector<std::string> SplitAt(const std::string& text, char sep) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(text);
  while (std::getline(in, part, sep)) parts.push_back(part);
  if (!text.empty() && text.back() == sep) parts.push_back("");
  return parts;
}

std::vector<Param> ParseParams(const SweepConfig& s, const std::vector<ModelFile>& files) {
  if (s.params.empty()) throw TrialError("sweep: give at least one --param NAME=V1,V2,...");
  std::vector<std::string> names;
  for (const ModelFile& f : files) {
    for (const std::string& n : NumericNames(f)) names.push_back(n);
  }
  std::vector<Param> params;
  for (const std::string& text : s.params) {
    const std::size_t eq = text.find('=');
    Param p{.name = text.substr(0, eq), .file = 0, .path = {}, .values = {}};
    if (std::find(names.begin(), names.end(), p.name) == names.end()) RefuseName(p.name, names);
    for (const Param& q : params) {
      if (q.name == p.name) throw TrialError("sweep: --param " + p.name + " is given twice: give its values once");
    }
    const std::size_t dot = p.name.find('.');
    for (std::size_t i = 0; i < files.size(); ++i) {
      if (files[i].prefix == p.name.substr(0, dot)) p.file = i;
    }
    p.path = p.name.substr(dot + 1);
    const std::string rhs = eq == std::string::npos ? "" : text.substr(eq + 1);
    if (s.random_points > 0) {
      const std::vector<std::string> r = SplitAt(rhs, ':');
      if (r.size() != 2 || !IsFiniteNumber(r[0], &p.lo) || !IsFiniteNumber(r[1], &p.hi) || !(p.lo <= p.hi)) {
        throw TrialError("sweep: --param " + p.name + "='" + rhs + "': with --random, give a range LO:HI of finite "
                         "numbers, LO <= HI");
      }
    } else {
      p.values = SplitAt(rhs, ',');
      if (p.values.empty()) p.values.push_back("");
      for (const std::string& v : p.values) {
        if (!IsFiniteNumber(v)) {
          throw TrialError("sweep: --param " + p.name + ": '" + v + "' is not a finite number: give NAME=V1,V2,...");
        }
      }
    }
    params.push_back(p);
  }
  return params;
}

// Each point's values, in the params' order: the grid (the last param
// varying fastest) or K draws from the sweep's own stream of the seed.
std::vector<std::vector<std::string>> Points(const SweepConfig& s, const std::vector<Param>& params) {
  std::vector<std::vector<std::string>> points;
  if (s.random_points > 0) {
    std::mt19937_64 rng(stats::DeriveSeed(s.campaign.seed, 1ull << 41));
    for (int k = 0; k < s.random_points; ++k) {
      std::vector<std::string> v;
      for (const Param& p : params) {
        char text[32];
        std::snprintf(text, sizeof text, "%.6g", std::uniform_real_distribution<double>(p.lo, p.hi)(rng));
        v.push_back(text);
      }
      points.push_back(v);
    }
    return points;
  }
  points.push_back({});
  for (const Param& p : params) {
    std::vector<std::vector<std::string>> next;
    for (const auto& head : points) {
      for (const std::string& v : p.values) {
        next.push_back(head);
        next.back().push_back(v);
      }
    }
    points = std::move(next);
    if (points.size() > static_cast<std::size_t>(SweepConfig::kMaxPoints)) {
      throw TrialError("sweep: the grid has more than " + std::to_string(SweepConfig::kMaxPoints) +
                       " points: give fewer values, or --random K");
    }
  }
  return points;
}

std::string PointDir(const std::string& out, int k) {
  char name[32];
  std::snprintf(name, sizeof name, "/point_%03d", k);
  return out + name;
}

// `base` reading copies of the files `params` edit, set to `values`, in `dir`.
CampaignConfig WithValues(const CampaignConfig& base, const std::vector<ModelFile>& files,
                          const std::vector<Param>& params, const std::vector<std::string>& values,
                          const std::string& dir) {
  CampaignConfig c = base;
  std::map<std::size_t, YAML::Node> edited;
  for (std::size_t i = 0; i < params.size(); ++i) {
    const Param& p = params[i];
    if (!edited.count(p.file)) edited[p.file] = YAML::Clone(LoadModel(files[p.file]));
    config::SetScalarAt(edited[p.file], p.path, values[i]);
  }
  fs::create_directories(dir);
  for (const auto& [file, root] : edited) {
    const std::string path = dir + "/" + files[file].prefix + ".yaml";
    io::WriteFileAtomically(path, config::EmitYaml(root));
    if (files[file].prefix == "errors") c.errors_file = path;
    if (files[file].prefix == "servos") c.servo_file = path;
    if (files[file].prefix == "arm") c.arm_config = path;
    if (files[file].prefix == "detection") c.detection = path;
    if (files[file].prefix == "camera") c.camera_mount = path;
  }
  return c;
}

// Point k's campaign: the sweep's, reading copies of the files it edits.
CampaignConfig PointCampaign(const SweepConfig& s, const std::vector<ModelFile>& files, const std::vector<Param>& params,
                             const std::vector<std::string>& values, int k) {
  CampaignConfig c = WithValues(s.campaign, files, params, values, PointDir(s.campaign.out, k) + "/inputs");
  c.out = PointDir(s.campaign.out, k);
  return c;
}

std::string PointName(const std::vector<Param>& params, const std::vector<std::string>& values) {
  std::string s;
  for (std::size_t i = 0; i < params.size(); ++i) s += (i ? ", " : "") + params[i].name + "=" + values[i];
  return s;
}

Json SweepJson(const SweepConfig& s, const std::vector<Param>& params) {
  Json p = Json::array();
  for (const Param& q : params) {
    p.push_back(s.random_points > 0 ? Json{{"name", q.name}, {"range", {q.lo, q.hi}}}
                                    : Json{{"name", q.name}, {"values", q.values}});
  }
  Json j = {{"params", p},
            {"random_points", s.random_points},
            {"trials", s.campaign.trials},
            {"seed", s.campaign.seed},
            {"profile", s.campaign.profile},
            {"area", s.campaign.area},
            {"backend", ToString(s.campaign.backend)}};
  if (s.campaign.per_color != 4) j["per_color"] = s.campaign.per_color;  // sweeps of the paper's 12 read as before
  return j;
}

// The figures of points.csv, each a function of some trials (a bootstrap resample).
struct Figure {
  const char* column;
  std::function<double(const std::vector<TrialFigures>&, const std::vector<int>&)> of;
};

std::vector<Figure> Figures() {
  auto ratio = [](auto num, auto den) {
    return [num, den](const std::vector<TrialFigures>& t, const std::vector<int>& picks) {
      double n = 0, d = 0;
      for (int i : picks) {
        n += num(t[static_cast<std::size_t>(i)]);
        d += den(t[static_cast<std::size_t>(i)]);
      }
      return d > 0 ? 100.0 * n / d : std::nan("");
    };
  };
  auto errors = [](const std::vector<TrialFigures>& t, const std::vector<int>& picks) {
    std::vector<double> e;
    for (int i : picks) e.insert(e.end(), t[static_cast<std::size_t>(i)].err_xyz_cm.begin(), t[static_cast<std::size_t>(i)].err_xyz_cm.end());
    return e;
  };
  return {
      {"first_pick_pct", ratio([](const TrialFigures& f) { return f.first_lifted; }, [](const TrialFigures& f) { return f.first_picks; })},
      {"place_pct", ratio([](const TrialFigures& f) { return f.places_ok; }, [](const TrialFigures& f) { return f.places; })},
      {"sorted_all_pct", ratio([](const TrialFigures& f) { return f.sorted_all ? 1 : 0; }, [](const TrialFigures&) { return 1; })},
      {"err_xyz_mean_cm",
       [errors](const std::vector<TrialFigures>& t, const std::vector<int>& picks) {
         const std::vector<double> e = errors(t, picks);
         double sum = 0;
         for (double x : e) sum += x;
         return e.empty() ? std::nan("") : sum / static_cast<double>(e.size());
       }},
      {"err_xyz_p95_cm",
       [errors](const std::vector<TrialFigures>& t, const std::vector<int>& picks) { return stats::Quantile(errors(t, picks), 0.95); }},
  };
}

std::string Num(double v) {
  if (!std::isfinite(v)) return "";
  char text[32];
  std::snprintf(text, sizeof text, "%.4f", v);
  return text;
}

// points.csv: the values, then each figure and its 95% interval. The same
// bootstrap draws for every point (paired, like the trials).
std::string PointsCsv(const SweepConfig& s, const std::vector<Param>& params,
                      const std::vector<std::vector<std::string>>& points) {
  std::string csv = "point";
  for (const Param& p : params) csv += "," + p.name;
  csv += ",trials";
  for (const Figure& f : Figures()) csv += std::string(",") + f.column + "," + f.column + "_lo," + f.column + "_hi";
  csv += "\n";
  for (std::size_t k = 0; k < points.size(); ++k) {
    const std::vector<TrialFigures> trials = FiguresByTrial(PointDir(s.campaign.out, static_cast<int>(k)));
    csv += std::to_string(k);
    for (const std::string& v : points[k]) csv += "," + v;
    csv += "," + std::to_string(trials.size());
    for (const Figure& f : Figures()) {
      const stats::BootstrapInterval b = stats::ClusterBootstrap(
          static_cast<int>(trials.size()), [&](const std::vector<int>& picks) { return f.of(trials, picks); },
          stats::DeriveSeed(s.campaign.seed, kBootstrapStream));
      csv += "," + Num(b.estimate) + "," + Num(b.lo) + "," + Num(b.hi);
    }
    csv += "\n";
  }
  return csv;
}

void DrawSweep(const SweepConfig& s, const std::vector<Param>& params) {
  const std::string plots = s.campaign.out + "/plots";
  fs::create_directories(plots);
  std::vector<std::string> names;
  for (std::size_t i = 0; i < params.size(); ++i) names.push_back("param_" + std::to_string(i));
  // points.csv columns: point, the params, trials, then (estimate, lo, hi) per figure.
  const int first_figure = static_cast<int>(params.size()) + 3;
  DrawWithGnuplot(plots, "sweep.gp", names, "sweep", [&](std::map<std::string, std::string> out) {
    std::ostringstream gp;
    gp << "set datafile separator ','\nset terminal png size 1200,500 noenhanced\nset grid\nset key bottom left\n"
       << "set offsets graph 0.05, graph 0.05, graph 0.1, graph 0.1\n";
    for (std::size_t i = 0; i < params.size(); ++i) {
      const int x = static_cast<int>(i) + 2;
      auto col = [&](int figure, int part) { return first_figure + 3 * figure + part; };
      gp << out[names[i]] << "set multiplot layout 1,2 title '" << params[i].name << " (" << s.campaign.trials
         << " trials a point, 95% intervals over trials)'\n"
         << "set xlabel '" << params[i].name << "'\nset ylabel 'success (%)'\n"
         << "plot '../points.csv' every ::1 using " << x << ":" << col(0, 0) << ":" << col(0, 1) << ":" << col(0, 2)
         << " with yerrorbars pt 7 title 'first-attempt picks', '' every ::1 using " << x << ":" << col(1, 0) << ":"
         << col(1, 1) << ":" << col(1, 2) << " with yerrorbars pt 5 title 'places'\n"
         << "set ylabel 'xyz error (cm)'\n"
         << "plot '../points.csv' every ::1 using " << x << ":" << col(3, 0) << ":" << col(3, 1) << ":" << col(3, 2)
         << " with yerrorbars pt 7 title 'mean', '' every ::1 using " << x << ":" << col(4, 0) << ":" << col(4, 1)
         << ":" << col(4, 2) << " with yerrorbars pt 5 title 'p95'\nunset multiplot\n";
    }
    gp << "set output\n";
    return gp.str();
  });
}

void WriteSweepHtml(const SweepConfig& s, const std::vector<Param>& params, const std::string& csv) {
  std::ostringstream h;
  h << "<!doctype html>\n<html><head><meta charset=\"utf-8\"><title>mearm-twin sweep</title>\n"
    << "<style>body{font-family:sans-serif;max-width:70em;margin:2em auto}table{border-collapse:collapse}"
       "td,th{border:1px solid #bbb;padding:0.2em 0.5em;text-align:right}img{max-width:100%}</style></head><body>\n"
    << "<h1>Sweep</h1>\n<p>" << s.campaign.trials << " trials a point, seed " << s.campaign.seed << ", profile <code>"
    << s.campaign.profile << "</code>; every point runs the same seed (common random numbers: the same layouts and "
    << "draws but the swept values). Intervals: 95%, a bootstrap over trials (the trial is the unit).</p>\n<table>\n";
  bool header = true;
  for (const std::string& line : SplitAt(csv, '\n')) {
    if (line.empty()) continue;
    h << "<tr>";
    for (const std::string& cell : SplitAt(line, ',')) h << (header ? "<th>" : "<td>") << cell << (header ? "</th>" : "</td>");
    h << "</tr>\n";
    header = false;
  }
  h << "</table>\n";
  for (std::size_t i = 0; i < params.size(); ++i) {
    h << "<h2>" << params[i].name << "</h2>\n<img src=\"plots/param_" << i << ".png\" alt=\"" << params[i].name << "\">\n";
  }
  h << "<p>Each point's campaign: <code>point_KKK/report.html</code>.</p>\n</body></html>\n";
  io::WriteFileAtomically(s.campaign.out + "/report.html", h.str());
}

// Point k's inputs checked by the files' own loaders (nothing runs).
void CheckPointInputs(const CampaignConfig& c) { (void)LoadCampaignInputs(c); }

// Rank 0: the folder claimed, sweep.json, and every point's inputs written
// and checked before any trial runs.
std::vector<CampaignConfig> PrepareSweep(const SweepConfig& s, const std::vector<ModelFile>& files,
                                         const std::vector<Param>& params,
                                         const std::vector<std::vector<std::string>>& points, const Json& sweep) {
  io::CheckOutputDir(s.campaign.out, {.option = "sweep: --out",
                                      .own_names = {"sweep.json", "points.csv", "point_*", "plots", "report.html"},
                                      .force = s.campaign.force});
  const std::string sweep_path = s.campaign.out + "/sweep.json";
  if (s.campaign.resume && fs::exists(sweep_path)) {
    const Json before = Json::parse(ReadFileBytes(sweep_path, "sweep:"), nullptr, false);
    if (before != sweep) {
      throw TrialError("sweep: --resume with other parameters, values, seed, trials, profile, area or backend than " + sweep_path +
                       " holds: give the same, or start a new sweep in another --out");
    }
  }
  const bool made = !fs::exists(s.campaign.out);
  fs::create_directories(s.campaign.out);
  std::vector<CampaignConfig> campaigns;
  for (std::size_t k = 0; k < points.size(); ++k) {
    campaigns.push_back(PointCampaign(s, files, params, points[k], static_cast<int>(k)));
    try {
      CheckPointInputs(campaigns.back());
    } catch (const TrialError& e) {
      fs::remove_all(made ? s.campaign.out : campaigns.back().out);  // a refused sweep leaves what was there
      throw TrialError("sweep: point " + std::to_string(k) + " (" + PointName(params, points[k]) + "): " + e.what());
    }
  }
  io::WriteFileAtomically(sweep_path, sweep.dump(2) + "\n");
  return campaigns;
}

// A rank other than 0: its share of every point's campaign, the inputs in a
// folder of its own (rank 0 alone writes the sweep's folder).
SweepOutcome RunRankShares(const SweepConfig& s, const std::vector<ModelFile>& files, const std::vector<Param>& params,
                           const std::vector<std::vector<std::string>>& points, const JoinRanks& join) {
  char dir_template[] = "/tmp/mearm_sweep_rank_XXXXXX";
  const char* tmp = mkdtemp(dir_template);
  if (!tmp) throw TrialError("sweep: rank " + std::to_string(s.campaign.rank) + ": cannot make a folder in /tmp");
  const std::string dir = tmp;
  SweepConfig local = s;
  local.campaign.out = dir;
  std::vector<CampaignConfig> campaigns;
  try {
    for (std::size_t k = 0; k < points.size(); ++k) {
      campaigns.push_back(PointCampaign(local, files, params, points[k], static_cast<int>(k)));
      CheckPointInputs(campaigns.back());  // before the job starts: a refusal here ends it
    }
  } catch (...) {
    fs::remove_all(dir);
    throw;
  }
  SweepOutcome outcome;
  outcome.points = static_cast<int>(points.size());
  outcome.rank_share_only = true;
  {
    const std::unique_ptr<CampaignRanks> ranks = join();
    for (const CampaignConfig& c : campaigns) {
      if (RunCampaign(c, {}, {}, ranks.get()).stopped_by_rank0) {
        outcome.stopped_by_rank0 = true;
        break;
      }
    }
  }
  fs::remove_all(dir);
  return outcome;
}

}  // namespace

std::vector<std::string> SweepParamNames(const CampaignConfig& campaign) {
  std::vector<std::string> names;
  for (const ModelFile& f : ModelFiles(campaign)) {
    for (const std::string& n : NumericNames(f)) names.push_back(n);
  }
  return names;
}

CampaignConfig CampaignWithValues(const CampaignConfig& base, const std::vector<std::string>& values,
                                  const std::string& dir) {
  SweepConfig s;
  s.params = values;
  s.campaign = base;
  const std::vector<ModelFile> files = ModelFiles(base);
  const std::vector<Param> params = ParseParams(s, files);
  std::vector<std::string> texts;
  for (const Param& p : params) texts.push_back(p.values.at(0));
  CampaignConfig c = WithValues(base, files, params, texts, dir);
  CheckPointInputs(c);
  return c;
}

std::string ModelValue(const CampaignConfig& base, const std::string& name) {
  const std::vector<ModelFile> files = ModelFiles(base);
  std::vector<std::string> names;
  for (const ModelFile& f : files) {
    for (const std::string& n : NumericNames(f)) names.push_back(n);
  }
  if (std::find(names.begin(), names.end(), name) == names.end()) RefuseName(name, names);
  const std::size_t dot = name.find('.');
  for (const ModelFile& f : files) {
    if (f.prefix == name.substr(0, dot)) return config::ScalarAt(LoadModel(f), name.substr(dot + 1));
  }
  RefuseName(name, names);
}

SweepOutcome RunSweep(const SweepConfig& s, const SweepProgress& progress, const JoinRanks& join) {
  if (s.campaign.ranks > 1 && !join) {
    throw TrialError("sweep: " + std::to_string(s.campaign.ranks) + " ranks, but no MPI to join them");
  }
  if (s.random_points < 0 || s.random_points > SweepConfig::kMaxPoints) {
    throw TrialError("sweep: --random " + std::to_string(s.random_points) + " must be in 1.." +
                     std::to_string(SweepConfig::kMaxPoints));
  }
  try {
    s.campaign.Validate();
  } catch (const std::invalid_argument& e) {
    throw TrialError("sweep: " + std::string(e.what()));
  }
  const std::vector<ModelFile> files = ModelFiles(s.campaign);
  const std::vector<Param> params = ParseParams(s, files);
  const std::vector<std::vector<std::string>> points = Points(s, params);
  const Json sweep = SweepJson(s, params);
  if (s.campaign.rank > 0) return RunRankShares(s, files, params, points, join);
  std::vector<CampaignConfig> campaigns;
  try {
    campaigns = PrepareSweep(s, files, params, points, sweep);
  } catch (...) {  // the other ranks wait for the first point: they stop too
    if (s.campaign.ranks > 1) join()->Broadcast(-1);
    throw;
  }
  std::unique_ptr<CampaignRanks> ranks;
  if (s.campaign.ranks > 1) ranks = join();
  SweepOutcome outcome;
  outcome.points = static_cast<int>(points.size());
  for (std::size_t k = 0; k < campaigns.size(); ++k) {
    const CampaignOutcome o = RunCampaign(
        campaigns[k],
        [&](int done, int total, int, double elapsed_s) {
          if (progress) progress(static_cast<int>(k), outcome.points, done, total, elapsed_s);
        },
        {}, ranks.get());
    if (!o.report_incomplete.empty()) outcome.incomplete.push_back("point " + std::to_string(k) + ": " + o.report_incomplete);
  }
  ranks.reset();  // every point is in: the job ends (MPI_Finalize)
  const std::string csv = PointsCsv(s, params, points);
  io::WriteFileAtomically(s.campaign.out + "/points.csv", csv);
  DrawSweep(s, params);
  WriteSweepHtml(s, params, csv);
  return outcome;
}

}  // namespace mearm::trial
