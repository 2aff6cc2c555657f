#include "trial/report.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <iterator>
#include <vector>
#include <sstream>

#include "core/json.h"

#include "io/atomic_file.h"
#include "trial/campaign.h"
#include "trial/summary.h"
#include "trial/run_trial.h"
#include "kinematics/forward_kinematics.h"
#include "kinematics/ik_solver.h"
#include "stats/weibull.h"

namespace mearm::trial {

namespace {

using Json = nlohmann::ordered_json;
namespace fs = std::filesystem;

// The paper's hardware campaign (FACTS.md): Table 8, the Weibull fit, Table 9.
struct PaperRow {
  const char* axis;
  double mean, std, max, min;
};
constexpr PaperRow kPaperTable8[] = {{"x", -0.0086, 0.41259, 1.40885, -1.596},
                                     {"y", -0.0047, 0.22245, 0.76329, -0.8509},
                                     {"z", -0.0022, 0.52336, 2.00255, -1.9053},
                                     {"xy", 0.39882, 0.24635, 1.60043, 0.01067},
                                     {"xyz", 0.62397, 0.32284, 2.15026, 0.02186}};
constexpr double kPaperShape = 2.0450, kPaperScale = 0.7059;
const std::map<std::string, double> kPaperPicks = {{"red", 0.96}, {"green", 0.94}, {"blue", 0.9275}, {"total", 0.9425}};

std::string Fmt(double v, int digits = 4) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(digits);
  s << v;
  return s.str();
}

std::string Pct(const Json& v) { return v.is_number() ? Fmt(100.0 * v.get<double>(), 2) + "%" : "–"; }

// " (a – b)" from an interval [a, b] (scaled), or nothing where there is none.
std::string Within(const Json& interval, double scale = 1.0, int digits = 4) {
  if (!interval.is_array()) return "";
  return " <small>(" + Fmt(scale * interval[0].get<double>(), digits) + " – " + Fmt(scale * interval[1].get<double>(), digits) +
         ")</small>";
}

// j[key], or null where j has no such key: the intervals hold some figures
// only for some campaigns (arms, a Weibull fit), and a const json's
// operator[] on a missing key is a broken precondition (core/json.h).
const Json& Opt(const Json& j, const std::string& key) {
  static const Json kNone;
  if (!j.is_object()) return kNone;
  const auto it = j.find(key);
  return it == j.end() ? kNone : *it;
}

// "92.78% of 1122" from {"picks", "lifted", "rate"}.
std::string FirstPicks(const Json& bin) { return Pct(bin["rate"]) + " of " + std::to_string(bin["picks"].get<int>()); }

void WriteDataFiles(const std::string& plots, const Json& summary, const config::ArmConfig& arm,
                    const std::string& routes_csv) {
  {
    std::ostringstream f;
    f << "# error_cm density count\n";
    for (const Json& b : summary["error_pdf"]["bins"]) f << b["error_cm"] << " " << b["density"] << " " << b["count"] << "\n";
    io::WriteFileAtomically(plots + "/error_pdf.dat", f.str());
  }
  {
    std::ostringstream f;
    f << "# error_mid_cm success picks\n";
    for (const Json& b : summary["pick_success_against_error"]) {
      f << 0.5 * (b["error_lo_cm"].get<double>() + b["error_hi_cm"].get<double>()) << " " << b["success"] << " "
        << b["picks"] << "\n";
    }
    io::WriteFileAtomically(plots + "/success_vs_error.dat", f.str());
  }
  // One route's iterations, solved again from the paper's initial pose: the
  // first pick target of the campaign.
  std::ifstream in(routes_csv);
  std::string line;
  std::getline(in, line);
  std::getline(in, line);
  std::vector<double> cells;
  {
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) cells.push_back(std::atof(c.c_str()));
  }
  const Eigen::Vector3d target = cells.size() > 6 ? Eigen::Vector3d(cells[4], cells[5], cells[6])
                                                  : Eigen::Vector3d(-10.99, 49.70, 12.73);
  const kinematics::IkResult ik = kinematics::SolveIk(arm.model, target, arm.model.initial_q_rad, arm.ik);
  std::ostringstream f;
  f << "# iteration error_cm x_cm y_cm z_cm theta1_deg theta2_deg theta3_deg   target " << target.transpose() << "\n";
  for (std::size_t k = 0; k < ik.path_rad.size(); ++k) {
    const Eigen::Vector3d p = kinematics::EndEffectorPosition(arm.model, ik.path_rad[k]);
    f << k << " " << (p - target).norm() << " " << p.x() << " " << p.y() << " " << p.z();
    for (int j = 0; j < 3; ++j) f << " " << kinematics::RadToDeg(ik.path_rad[k][j]);
    f << "\n";
  }
  io::WriteFileAtomically(plots + "/route_iterations.dat", f.str());
}

// The error PDF's plot command: the histogram, the twin's Weibull fit when
// there is one (never a stand-in), and the paper's fit.
std::string ErrorPdfPlot(const Json& weibull, bool routes) {
  std::ostringstream p;
  p << (routes ? "plot 'error_pdf.dat' using 1:2 with boxes title 'twin, 0.05 cm bins', " : "plot [0:3] ");
  if (weibull.is_object()) {
    const double k = weibull["shape"].get<double>(), lam = weibull["scale"].get<double>();
    p << "weib(x," << k << "," << lam << ") with lines lw 2 title 'twin Weibull fit (k " << Fmt(k, 3) << ", lambda "
      << Fmt(lam, 3) << ")', ";
  }
  p << "weib(x," << kPaperShape << "," << kPaperScale << ") with lines lw 2 dt 2 title 'paper (k 2.045, lambda 0.706)'\n";
  return p.str();
}

// 'PATH' for a shell, whatever PATH holds.
std::string ShellQuoted(const std::string& path) {
  std::string q = "'";
  for (char c : path) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// A PNG gnuplot finished: its signature first and its IEND chunk last (a
// full disk leaves it empty or cut short).
bool IsWholePng(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  return bytes.size() > 20 && bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0 &&
         bytes.compare(bytes.size() - 8, 4, "IEND") == 0;
}

// A plot of no routes (nothing was seen): its axes and a label saying so.
std::string NoRoutesPlot() { return "set label 1 'no routes: the trials found no object' at graph 0.5, 0.5 center\nplot [0:2] [0:1] NaN notitle\nunset label 1\n"; }

void RunGnuplot(const std::string& plots, const Json& summary) {
  const bool routes = summary["routes"].get<long>() > 0;
  DrawWithGnuplot(plots, "plots.gp", ReportPlots(), "report", [&](std::map<std::string, std::string> out) {
    std::ostringstream gp;
    gp << "set terminal png size 800,500\nset grid\nset key top right\n"
       << "weib(x,k,l) = x < 0 ? 0 : k/l*(x/l)**(k-1)*exp(-(x/l)**k)\n"
       << out["error_pdf"] << "set title 'Final EE-to-target error (all routes)'\n"
       << "set xlabel 'xyz error (cm)'\nset ylabel 'probability density (1/cm)'\nset style fill solid 0.5\n"
       << ErrorPdfPlot(summary["weibull"], routes)
       << out["success_vs_error"] << "set title 'Pick success against xyz error'\nset xlabel 'xyz error (cm)'\n"
       << "set ylabel 'success rate'\nset yrange [0:1.05]\n"
       << (routes ? "plot 'success_vs_error.dat' using 1:2 with linespoints lw 2 title 'twin (0.1 cm bins)'\n" : NoRoutesPlot())
       << "set yrange [*:*]\n"
       << out["error_vs_iteration"] << "set title 'One route: error against iteration'\nset xlabel 'iteration'\n"
       << "set ylabel 'error (cm)'\nset logscale y\n"
       << "plot 'route_iterations.dat' using 1:2 with lines lw 2 title 'PD-PIJ'\nunset logscale y\n"
       << out["ee_trajectory_3d"] << "set title 'One route: the trajectory of s'\n"
       << "set xlabel 'x (cm)'\nset ylabel 'y (cm)'\nset zlabel 'z (cm)'\n"
       << "set ticslevel 0\nsplot 'route_iterations.dat' using 3:4:5 with linespoints pt 7 ps 0.5 title 's'\n"
       << out["joint_angles"] << "set title 'One route: joint angles against iteration'\nset xlabel 'iteration'\n"
       << "set ylabel 'angle (deg)'\n"
       << "plot 'route_iterations.dat' using 1:6 with lines lw 2 title 'theta1', '' using 1:7 with lines lw 2 title "
          "'theta2', '' using 1:8 with lines lw 2 title 'theta3'\nset output\n";
    return gp.str();
  });
}

}  // namespace

void DrawWithGnuplot(const std::string& dir, const std::string& script, const std::vector<std::string>& plots,
                     const std::string& who, const std::function<std::string(std::map<std::string, std::string>)>& text) {
  // Each plot is drawn into a temporary file beside it and renamed over it
  // once whole: a full disk or a kill leaves the old plot or the new one.
  // The script kept in `dir` names the plots themselves (the same bytes for
  // the same data: run it again to redraw); gnuplot runs a copy naming the
  // temporary files.
  std::vector<std::unique_ptr<io::TempBeside>> pngs;
  std::map<std::string, std::string> out, kept;  // plot → "set output" its temporary file / its file in dir
  for (const std::string& p : plots) {
    pngs.push_back(std::make_unique<io::TempBeside>(dir + "/" + p + ".png"));
    out[p] = "set output '" + fs::path(pngs.back()->temp_path()).filename().string() + "'\n";
    kept[p] = "set output '" + p + ".png'\n";
  }
  io::WriteFileAtomically(dir + "/" + script, text(kept));
  const io::TempBeside run_script(dir + "/" + script);
  io::WriteFileAtomically(run_script.temp_path(), text(out));
  if (std::system("command -v gnuplot > /dev/null 2>&1") != 0) {
    throw TrialError(who + ": gnuplot is not installed: apt-get install gnuplot-nox (tools/setup.sh does)");
  }
  const std::string cmd = "cd " + ShellQuoted(dir) + " && gnuplot " +
                          ShellQuoted(fs::path(run_script.temp_path()).filename().string()) + " > gnuplot.log 2>&1";
  const int status = std::system(cmd.c_str());
  for (std::size_t i = 0; i < pngs.size(); ++i) {
    if (!IsWholePng(pngs[i]->temp_path())) {
      throw io::WriteError(who + ": " + pngs[i]->path() + ": gnuplot's PNG is missing or cut short (a full disk? " +
                           (status != 0 ? "gnuplot failed: see " + dir + "/gnuplot.log" : std::string("check the space")) +
                           ")");
    }
  }
  if (status != 0) throw TrialError(who + ": gnuplot failed: see " + dir + "/gnuplot.log");
  for (const auto& png : pngs) png->Commit();
}

namespace {

void WriteHtml(const std::string& dir, const Json& s) {
  std::ostringstream h;
  h << "<!doctype html>\n<html><head><meta charset=\"utf-8\"><title>mearm-twin Monte Carlo report</title>\n"
    << "<style>body{font-family:sans-serif;max-width:60em;margin:2em auto}table{border-collapse:collapse}"
       "td,th{border:1px solid #bbb;padding:0.3em 0.6em;text-align:right}img{max-width:100%}</style></head><body>\n"
    << "<h1>Monte Carlo campaign</h1>\n<p>" << s["trials"] << " trials, " << s["routes"] << " routes, seed "
    << s["seed"] << ", profile <code>" << s["profile"].get<std::string>() << "</code>.</p>\n"
    << "<h2>Final error, cm (paper Table 8)</h2>\n<table><tr><th></th><th colspan=4>twin</th><th colspan=4>paper</th></tr>\n"
    << "<tr><th></th><th>mean</th><th>std</th><th>max</th><th>min</th><th>mean</th><th>std</th><th>max</th><th>min</th></tr>\n";
  const Json& ci = Opt(s, "intervals");
  for (const PaperRow& p : kPaperTable8) {
    const Json& t = s["error_cm"][p.axis];
    h << "<tr><th>" << p.axis << "</th>";
    for (const char* k : {"mean", "std", "max", "min"}) {
      h << "<td>" << (t.is_object() ? Fmt(t[k].get<double>()) : "–");
      if (t.is_object() && Opt(Opt(ci, "error_cm"), p.axis).contains(k)) h << Within(Opt(Opt(ci, "error_cm"), p.axis)[k]);
      h << "</td>";
    }
    h << "<td>" << p.mean << "</td><td>" << p.std << "</td><td>" << p.max << "</td><td>" << p.min << "</td></tr>\n";
  }
  if (ci.value("unit", "trial") == "arm") {
    h << "</table>\n<p>In brackets: 95% intervals, a bootstrap over the " << Opt(ci, "arms") << " arms with all their "
      << Opt(ci, "trials") << " trials (the arm is the unit: its trials share its horns, links and camera).</p>\n";
  } else {
    h << "</table>\n<p>In brackets: 95% intervals, a bootstrap over the " << Opt(ci, "trials")
      << " trials (the trial is the unit: its routes share a layout and the light).</p>\n";
  }
  h
    << "<h2>Weibull fit of the xyz error</h2>\n<table><tr><th></th><th>twin</th><th>95% interval over trials</th>"
       "<th>95% interval, routes independent</th><th>paper</th></tr>\n";
  const Json& w = s["weibull"];
  if (w.is_object()) {
    h << "<tr><th>shape</th><td>" << Fmt(w["shape"].get<double>(), 3) << "</td><td>" << Within(Opt(Opt(ci, "weibull"), "shape"), 1, 3)
      << "</td><td>" << Fmt(w["shape_ci"][0].get<double>(), 3) << " – " << Fmt(w["shape_ci"][1].get<double>(), 3)
      << "</td><td>" << kPaperShape << "</td></tr>\n"
      << "<tr><th>scale (cm)</th><td>" << Fmt(w["scale"].get<double>(), 3) << "</td><td>" << Within(Opt(Opt(ci, "weibull"), "scale"), 1, 3)
      << "</td><td>" << Fmt(w["scale_ci"][0].get<double>(), 3) << " – " << Fmt(w["scale_ci"][1].get<double>(), 3)
      << "</td><td>" << kPaperScale << "</td></tr>\n";
  } else {
    h << "<tr><th>fit</th><td colspan=3>failed: " << s["weibull_error"].get<std::string>() << "</td><td>shape "
      << kPaperShape << ", scale " << kPaperScale << "</td></tr>\n";
  }
  h << "</table>\n<h2>Success (paper Table 9)</h2>\n<table><tr><th></th><th>first-attempt picks, twin</th>"
       "<th>paper</th><th>places, twin</th><th>paper</th></tr>\n";
  for (const std::string& c : SummaryColors()) {
    const auto paper = kPaperPicks.find(c);
    h << "<tr><th>" << c << "</th><td>" << Pct(Opt(Opt(s, "pick_success"), c)) << Within(Opt(Opt(ci, "pick_success"), c), 100, 2) << "</td><td>"
      << (paper == kPaperPicks.end() ? std::string("–") : Fmt(100 * paper->second, 2) + "%") << "</td><td>"
      << Pct(Opt(Opt(s, "place_success"), c)) << Within(Opt(Opt(ci, "place_success"), c), 100, 2) << "</td><td>100%</td></tr>\n";
  }
  h << "</table>\n<p>First picks with an xyz error under 1.2 cm that lifted their object: twin "
    << FirstPicks(s["first_picks_by_error"]["below_1_2cm"]) << Within(Opt(Opt(ci, "first_picks_by_error"), "below_1_2cm"), 100, 2)
    << ", paper 100%; at or above 1.2 cm: twin " << FirstPicks(s["first_picks_by_error"]["at_or_above_1_2cm"])
    << Within(Opt(Opt(ci, "first_picks_by_error"), "at_or_above_1_2cm"), 100, 2) << ", paper 48.12% of 133.</p>\n";
  h << "<p>P(xyz error &lt; 1.2 cm): twin " << Pct(s["p_error_below_1_2cm"]) << Within(Opt(ci, "p_error_below_1_2cm"), 100, 2)
    << ", paper 94.8% (from its Weibull fit). Trials that sorted every object: " << Pct(s["trials_sorted_all"])
    << Within(Opt(ci, "trials_sorted_all"), 100, 2) << ".</p>\n";
  if (Opt(ci, "trials_for_first_picks_within_1_point").is_number()) {
    h << "<p>A 95% interval of ±1 point on first-attempt picks takes about "
      << Opt(ci, "trials_for_first_picks_within_1_point").get<long>() << " trials (this campaign's interval, "
      << Opt(ci, "trials") << " trials, narrowed as 1/√trials).</p>\n";
  }
  const long arms = Opt(ci, "arms").is_number_integer() ? Opt(ci, "arms").get<long>() : 0;
  if (Opt(ci, "arms_for_first_picks_within_1_point").is_number() && arms > 0) {
    h << "<p>A 95% interval of ±1 point on first-attempt picks over arms built alike takes about "
      << Opt(ci, "arms_for_first_picks_within_1_point").get<long>() << " arms of " << Opt(ci, "trials").get<long>() / arms
      << " trials each (this campaign's interval, " << arms << " arms, narrowed as 1/√arms).</p>\n";
  }
  const char* captions[] = {"Error PDF with the Weibull curves (paper Fig. 17)", "Pick success against error (Fig. 18)",
                            "One route: error against iteration", "One route: the trajectory of s in 3D",
                            "One route: joint angles against iteration"};
  for (std::size_t i = 0; i < ReportPlots().size(); ++i) {
    h << "<h2>" << captions[i] << "</h2>\n<img src=\"plots/" << ReportPlots()[i] << ".png\" alt=\"" << ReportPlots()[i]
      << "\">\n";
  }
  h << "<p>Data: <a href=\"routes.csv\">routes.csv</a>, <a href=\"trials.csv\">trials.csv</a>, "
       "<a href=\"summary.json\">summary.json</a>. Rebuild with <code>mearm report DIR</code>.</p>\n</body></html>\n";
  io::WriteFileAtomically(dir + "/report.html", h.str());
}

}  // namespace

const std::vector<std::string>& ReportPlots() {
  static const std::vector<std::string> plots = {"error_pdf", "success_vs_error", "error_vs_iteration",
                                                 "ee_trajectory_3d", "joint_angles"};
  return plots;
}

// The first trial of a slice's campaign.json (0 for a whole campaign).
int SliceFirst(const Json& campaign, const std::string& path) {
  const Json slice = campaign.value("slice", Json());
  if (slice.is_null()) return 0;
  const Json first = slice.is_object() ? slice.value("first", Json()) : Json();
  if (!first.is_number_integer() || first.get<long long>() < 0 || first.get<long long>() > CampaignConfig::kMaxTrials) {
    throw TrialError("report: " + path + ": slice.first " + first.dump() + " must be a trial number in 0.." +
                     std::to_string(CampaignConfig::kMaxTrials) + ": give a folder montecarlo wrote");
  }
  return first.get<int>();
}

std::string WriteReport(const std::string& dir, const config::ArmConfig& arm) {
  const std::string campaign_path = dir + "/campaign.json";
  std::ifstream in(campaign_path);
  if (!in) throw TrialError("report: " + campaign_path + ": no such file: is " + dir + " a montecarlo --out folder?");
  Json campaign;
  try {
    campaign = Json::parse(in);
  } catch (const std::exception& e) {
    throw TrialError("report: " + campaign_path + ": not JSON: " + e.what());
  }
  const Json summary =
      SummariseCampaign(dir, campaign.value("seed", std::uint64_t{0}), campaign.value("profile", ""), SliceFirst(campaign, campaign_path));
  io::WriteFileAtomically(dir + "/summary.json", summary.dump(2) + "\n");
  const std::string plots = dir + "/plots";
  fs::create_directories(plots);
  WriteDataFiles(plots, summary, arm, dir + "/routes.csv");
  RunGnuplot(plots, summary);
  WriteHtml(dir, summary);
  if (summary["weibull"].is_object()) return "";
  if (summary["routes"].get<long>() == 0) return "no routes: the trials found no object to sort (the report says so)";
  return "the Weibull fit of the xyz errors failed (" + summary["weibull_error"].get<std::string>() +
         "): the report says so and draws no fitted curve";
}

}  // namespace mearm::trial
