// A campaign's summary.json against counts made without the summary code: a
// fixture campaign counted by hand, and a real campaign's routes.csv counted
// again here.
#include <cmath>
#include <filesystem>
#include <algorithm>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "core/json.h"

#include <gtest/gtest.h>

#include "../support/csv.h"
#include "../support/run_command.h"

namespace mearm::testing::campaign_summary_test {
namespace {

using Json = nlohmann::json;
namespace fs = std::filesystem;

const std::string kMearm = std::string(MEARM_BINARY_DIR) + "/bin/mearm";
const std::string kFixture = std::string(MEARM_SOURCE_DIR) + "/tests/support/campaign_fixture";

CommandResult Mearm(const std::string& args) { return RunCommand(kMearm + " " + args); }

// A fresh folder name under the test's temporary folder (nothing there).
std::string Tmp(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/" + name;
  fs::remove_all(dir);
  return dir;
}

// A copy of the fixture campaign to report on (`report` writes beside it).
std::string CopyFixture(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/" + name;
  fs::remove_all(dir);
  fs::copy(kFixture, dir, fs::copy_options::recursive);
  return dir;
}

// tests/support/campaign_fixture: two trials, 13 routes. Each route's error
// lies along x, so |err_x| = err_xy = err_xyz. By hand:
//   trial 0: red picked at 0.5 and placed (-0.2); green missed at 1.5, then
//            picked at 0.4, placed (0.3); blue picked at 1.3 (-1.3 in x),
//            its place failed (0.6).
//   trial 1: red missed at 0.8, a place that carried nothing (0.1, no body:
//            not a place attempt), missed at 0.9 and 1.0; green picked at 0.3
//            (-0.3 in x), placed (0.2).
// First picks: red 1 of 2, green 1 of 2, blue 1 of 1: 3 of 5. Places that
// carried an object: red 1/1, green 2/2, blue 0/1: 3 of 4. First picks under
// 1.2 cm: 0.5, 0.8, 0.3 (2 of 3 lifted); at or above: 1.5, 1.3 (1 of 2).
TEST(CampaignSummary, AHandCountedFixtureGivesItsCounts) {
  const std::string dir = CopyFixture("summary_fixture");
  const CommandResult r = Mearm("report " + dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json s = Json::parse(ReadFile(dir + "/summary.json"));
  EXPECT_EQ(s["routes"], 13);
  EXPECT_EQ(s["trials"], 2);
  EXPECT_EQ(s["seed"], 7);
  // Sum of the 13 errors 8.1 cm, of their squares 7.43 cm²; x: sum 4.5 cm.
  const Json& xyz = s["error_cm"]["xyz"];
  EXPECT_NEAR(xyz["mean"].get<double>(), 8.1 / 13, 1e-12);
  EXPECT_NEAR(xyz["std"].get<double>(), std::sqrt((7.43 - 8.1 * 8.1 / 13) / 12), 1e-12);
  EXPECT_EQ(xyz["max"], 1.5);
  EXPECT_EQ(xyz["min"], 0.1);
  EXPECT_NEAR(s["error_cm"]["x"]["mean"].get<double>(), 4.5 / 13, 1e-12);
  EXPECT_EQ(s["error_cm"]["x"]["min"], -1.3);
  EXPECT_EQ(s["error_cm"]["y"]["max"], 0.0);
  EXPECT_EQ(s["pick_success"], Json::parse(R"({"red": 0.5, "green": 0.5, "blue": 1.0, "total": 0.6})"));
  EXPECT_EQ(s["place_success"], Json::parse(R"({"red": 1.0, "green": 1.0, "blue": 0.0, "total": 0.75})"));
  const Json& by_error = s["first_picks_by_error"];
  EXPECT_EQ(by_error["below_1_2cm"]["picks"], 3);
  EXPECT_EQ(by_error["below_1_2cm"]["lifted"], 2);
  EXPECT_EQ(by_error["at_or_above_1_2cm"]["picks"], 2);
  EXPECT_EQ(by_error["at_or_above_1_2cm"]["lifted"], 1);
  EXPECT_NEAR(s["p_error_below_1_2cm"].get<double>(), 11.0 / 13, 1e-12);
  // Every pick, retries included, binned by error: 8 picks, 4 lifted.
  int picks = 0;
  double lifted = 0;
  for (const Json& bin : s["pick_success_against_error"]) {
    picks += bin["picks"].get<int>();
    lifted += bin["picks"].get<int>() * bin["success"].get<double>();
  }
  EXPECT_EQ(picks, 8);
  EXPECT_NEAR(lifted, 4.0, 1e-9);
  EXPECT_TRUE(s["weibull"].is_object());
  EXPECT_TRUE(s["weibull_error"].is_null());
  const std::string html = ReadFile(dir + "/report.html");
  EXPECT_NE(html.find("66.67% of 3"), std::string::npos);  // first picks under 1.2 cm that lifted
  EXPECT_NE(html.find("50.00% of 2"), std::string::npos);  // at or above
}

// The intervals take the trial as the unit: with two trials, every resample
// is trial 0 twice, trial 1 twice or one of each, so a 95% interval runs
// from the lower of the two trials' own figures to the higher. By hand:
// first picks 2/3 and 1/2; places 2/3 and 1/1; first picks under 1.2 cm 1/1
// and 1/2; xyz error means 4.8/7 and 3.3/6 cm; neither trial sorted all.
TEST(CampaignSummary, IntervalsTakeTheTrialAsTheUnit) {
  const std::string dir = CopyFixture("summary_intervals");
  const CommandResult r = Mearm("report " + dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json s = Json::parse(ReadFile(dir + "/summary.json"));
  const Json& ci = s["intervals"];
  EXPECT_EQ(ci["unit"], "trial");
  EXPECT_EQ(ci["trials"], 2);
  auto expect_interval = [&](const Json& got, double lo, double hi, const char* what) {
    ASSERT_TRUE(got.is_array()) << what << ": " << got;
    EXPECT_NEAR(got[0].get<double>(), lo, 1e-12) << what;
    EXPECT_NEAR(got[1].get<double>(), hi, 1e-12) << what;
  };
  expect_interval(ci["pick_success"]["total"], 1.0 / 2, 2.0 / 3, "first picks");
  expect_interval(ci["place_success"]["total"], 2.0 / 3, 1.0, "places");
  expect_interval(ci["first_picks_by_error"]["below_1_2cm"], 1.0 / 2, 1.0, "first picks under 1.2 cm");
  expect_interval(ci["error_cm"]["xyz"]["mean"], 3.3 / 6, 4.8 / 7, "xyz mean");
  expect_interval(ci["trials_sorted_all"], 0.0, 0.0, "trials sorted all");
  EXPECT_EQ(s["trials_sorted_all"], 0.0);
  // Blue is picked in trial 0 only: its interval is trial 0's 1/1.
  expect_interval(ci["pick_success"]["blue"], 1.0, 1.0, "blue first picks");
  EXPECT_TRUE(ci["weibull"]["shape"].is_array());
  // ±8.3 points over 2 trials: ±1 point takes 2 × 8.33² = 138.9 trials.
  EXPECT_EQ(ci["trials_for_first_picks_within_1_point"], 139);
  const std::string html = ReadFile(dir + "/report.html");
  EXPECT_NE(html.find("60.00% <small>(50.00 – 66.67)</small>"), std::string::npos) << "first picks and their interval";
  EXPECT_NE(html.find("about 139 trials"), std::string::npos);
}

// `mearm targets` prints a campaign's figures against the paper's targets
// (models/mearm/paper_targets.yaml) and says by its exit whether all are met.
TEST(CampaignSummary, TheTargetsCommandMarksEachFigureAgainstThePapers) {
  const std::string dir = CopyFixture("summary_targets");
  ASSERT_EQ(Mearm("report " + dir).exit_code, 0);
  const CommandResult r = Mearm("targets " + dir + "=fixture");
  EXPECT_EQ(r.exit_code, 1) << r.err;  // the fixture misses most
  EXPECT_NE(r.out.find("| target | band | fixture |"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("| xyz error mean (cm) | 0.624 ± 10% | 0.623 ✓ |"), std::string::npos) << r.out;  // 8.1 / 13
  EXPECT_NE(r.out.find("| places | ≥ 0.99 | 0.750 ✗ |"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("| targets met | |"), std::string::npos) << r.out;
  // Its own targets file, which the fixture meets: exit 0.
  const std::string mine = dir + "/mine.yaml";
  std::ofstream(mine) << "targets:\n  - {name: first picks, figure: pick_success.total, value: 0.6, within: 0.01}\n";
  const CommandResult ok = Mearm("targets --target " + mine + " " + dir);
  EXPECT_EQ(ok.exit_code, 0) << ok.err << ok.out;
  EXPECT_NE(ok.out.find("| first picks | 0.6 ± 0.01 | 0.600 ✓ |"), std::string::npos) << ok.out;
  // Bad input: one line, exit 2.
  for (const std::string& bad : {"targets " + dir + "/nowhere", "targets --target " + dir + "/nowhere.yaml " + dir,
                                 "targets --target " + dir + "/summary.json " + dir, std::string("targets")}) {
    const CommandResult e = Mearm(bad);
    EXPECT_EQ(e.exit_code, 2) << bad << ": " << e.err;
    EXPECT_EQ(std::count(e.err.begin(), e.err.end(), '\n'), 1) << bad << ": " << e.err;
  }
}

// With trials on more than one arm, the arm is the unit: each resample
// draws arms, each with all its trials. The fixture again with a third
// trial, trial 1's rows once more, and trials 1 and 2 on arm 1: arm 0's
// figures are trial 0's, arm 1's trial 1's (twice the counts, the same
// ratios), so each interval again runs between those two, now over 2 arms.
TEST(CampaignSummary, OverSeveralArmsTheArmIsTheUnit) {
  const std::string dir = CopyFixture("summary_arms");
  // trials.csv: trial 1's row ends in its arm (",0"); it moves to arm 1, and trial 2 is a copy of it.
  const std::string trials = ReadFile(dir + "/trials.csv"), routes = ReadFile(dir + "/routes.csv");
  const std::size_t row1 = trials.find("\n1,") + 1;
  const std::string on_arm1 = trials.substr(row1, trials.size() - row1 - 3) + ",1\n";
  const std::string new_trials = trials.substr(0, row1) + on_arm1 + "2" + on_arm1.substr(1);
  std::string more;
  std::istringstream in(routes);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("1,", 0) == 0) more += "2" + line.substr(1) + "\n";
  }
  std::ofstream(dir + "/trials.csv") << new_trials;
  std::ofstream(dir + "/routes.csv") << routes + more;
  const CommandResult r = Mearm("report " + dir);
  ASSERT_EQ(r.exit_code, 0) << r.err << new_trials;
  const Json s = Json::parse(ReadFile(dir + "/summary.json"));
  const Json& ci = s["intervals"];
  EXPECT_EQ(s["trials"], 3);
  EXPECT_EQ(ci["unit"], "arm");
  EXPECT_EQ(ci["arms"], 2);
  EXPECT_EQ(ci["trials"], 3);
  ASSERT_TRUE(ci["pick_success"]["total"].is_array()) << ci;
  EXPECT_NEAR(ci["pick_success"]["total"][0].get<double>(), 1.0 / 2, 1e-12);
  EXPECT_NEAR(ci["pick_success"]["total"][1].get<double>(), 2.0 / 3, 1e-12);
  EXPECT_NEAR(ci["error_cm"]["xyz"]["mean"][0].get<double>(), 3.3 / 6, 1e-12);
  EXPECT_NEAR(ci["error_cm"]["xyz"]["mean"][1].get<double>(), 4.8 / 7, 1e-12);
  // ±8.3 points over 2 arms: ±1 point takes 2 × 8.33² = 138.9 arms (of 1.5 trials each).
  EXPECT_EQ(ci["arms_for_first_picks_within_1_point"], 139);
  EXPECT_FALSE(ci.contains("trials_for_first_picks_within_1_point"));
  const std::string html = ReadFile(dir + "/report.html");
  EXPECT_NE(html.find("a bootstrap over the 2 arms with all their 3 trials"), std::string::npos);
  EXPECT_NE(html.find("about 139 arms"), std::string::npos);
}

// A fit that cannot be made is an error, and the report says so: no curve
// stands in for the twin's fit.
TEST(CampaignSummary, AFailedWeibullFitIsAnErrorNotThePapersCurve) {
  const std::string dir = CopyFixture("summary_no_fit");
  const std::string csv = ReadFile(dir + "/routes.csv");
  std::ofstream(dir + "/routes.csv") << csv.substr(0, csv.find('\n', csv.find('\n') + 1) + 1);  // one route: no fit
  const std::string trials = ReadFile(dir + "/trials.csv");  // trial 0 alone, with its one route
  std::ofstream(dir + "/trials.csv") << trials.substr(0, trials.find('\n') + 1) << "0,101,3,1,0,1,1,0,1,40.0,0,201,750.0,0.0,0.0,0.0,0\n";
  const CommandResult r = Mearm("report " + dir);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("mearm report: the Weibull fit of the xyz errors failed"), std::string::npos) << r.err;
  const Json s = Json::parse(ReadFile(dir + "/summary.json"));
  EXPECT_TRUE(s["weibull"].is_null());
  EXPECT_NE(s["weibull_error"].get<std::string>().find("at least 2"), std::string::npos) << s["weibull_error"];
  const std::string gp = ReadFile(dir + "/plots/plots.gp");
  EXPECT_EQ(gp.find("twin Weibull fit"), std::string::npos);
  EXPECT_NE(gp.find("title 'paper (k 2.045"), std::string::npos);
  EXPECT_NE(ReadFile(dir + "/report.html").find("failed: weibull fit"), std::string::npos);
}

// The summary of a real campaign, counted again from its routes.csv.
struct Recount {
  std::map<std::string, std::pair<int, int>> first_picks, places;  // colour → (n, ok)
  std::pair<int, int> below{0, 0}, above{0, 0};                    // first picks by error: (n, lifted)
  double xyz_sum = 0;
  int routes = 0;
};

Recount CountRoutes(const Csv& csv) {
  Recount c;
  std::set<std::pair<std::string, std::string>> seen;  // (trial, body)
  for (std::size_t i = 0; i < csv.rows.size(); ++i) {
    const double xyz = csv.Num(i, "err_xyz_cm");
    const bool ok = csv.Str(i, "success") == "1";
    const std::string color = csv.Str(i, "color"), body = csv.Str(i, "body");
    c.xyz_sum += xyz;
    ++c.routes;
    if (csv.Str(i, "step") == "place") {
      if (body.empty()) continue;  // carried nothing
      for (const std::string& k : {color, std::string("total")}) ++c.places[k].first, c.places[k].second += ok;
      continue;
    }
    if (!seen.insert({csv.Str(i, "trial"), body}).second) continue;  // a retry
    for (const std::string& k : {color, std::string("total")}) ++c.first_picks[k].first, c.first_picks[k].second += ok;
    auto& bin = xyz < 1.2 ? c.below : c.above;
    ++bin.first;
    bin.second += ok;
  }
  return c;
}

void ExpectSummaryOf(const Json& s, const Recount& c) {
  EXPECT_EQ(s["routes"], c.routes);
  EXPECT_NEAR(s["error_cm"]["xyz"]["mean"].get<double>(), c.xyz_sum / c.routes, 1e-12);
  for (const auto& [color, n_ok] : c.first_picks) {
    EXPECT_DOUBLE_EQ(s["pick_success"][color].get<double>(), static_cast<double>(n_ok.second) / n_ok.first) << color;
  }
  for (const auto& [color, n_ok] : c.places) {
    EXPECT_DOUBLE_EQ(s["place_success"][color].get<double>(), static_cast<double>(n_ok.second) / n_ok.first) << color;
  }
  EXPECT_EQ(s["first_picks_by_error"]["below_1_2cm"]["picks"], c.below.first);
  EXPECT_EQ(s["first_picks_by_error"]["below_1_2cm"]["lifted"], c.below.second);
  EXPECT_EQ(s["first_picks_by_error"]["at_or_above_1_2cm"]["picks"], c.above.first);
  EXPECT_EQ(s["first_picks_by_error"]["at_or_above_1_2cm"]["lifted"], c.above.second);
}

TEST(CampaignSummary, SameSeedGivesIdenticalFilesWhateverTheJobsAndItsSummaryRecounts) {
  const std::string one = ::testing::TempDir() + "/mc_jobs1", two = ::testing::TempDir() + "/mc_jobs2";
  fs::remove_all(one);
  fs::remove_all(two);
  ASSERT_EQ(Mearm("montecarlo --trials 2 --seed 11 --per-color 2 --jobs 1 --out " + one).exit_code, 0);
  const CommandResult r = Mearm("montecarlo --trials 2 --seed 11 --per-color 2 --jobs 2 --json --out " + two);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(ReadFile(one + "/routes.csv"), ReadFile(two + "/routes.csv"));
  const Json s = Json::parse(r.out);
  EXPECT_EQ(s["trials"], 2);
  EXPECT_EQ(s["seed"], 11);
  EXPECT_EQ(s["profile"], "paper");  // the default: every error source on, pixel noise included
  EXPECT_EQ(s["error_pdf"]["bin_cm"], 0.05);
  EXPECT_EQ(Json::parse(ReadFile(two + "/summary.json")), s);
  // In a log (stderr not a terminal) progress is a line every 10%, not a line a trial.
  int progress_lines = 0;
  for (std::size_t at = r.err.find(" trials  "); at != std::string::npos; at = r.err.find(" trials  ", at + 1)) {
    ++progress_lines;
  }
  EXPECT_GE(progress_lines, 1) << r.err;
  EXPECT_LE(progress_lines, 2) << r.err;  // 1 of 2, 2 of 2
  EXPECT_EQ(r.err.find('\r'), std::string::npos);  // no redrawing outside a terminal
  const Recount c = CountRoutes(ReadCsv(two + "/routes.csv"));
  EXPECT_GE(c.routes, 20);  // 6 picks and 6 places a trial, less anything lost, more for retries
  EXPECT_EQ(c.first_picks.at("total").first, 12);  // every object's first pick
  ExpectSummaryOf(s, c);
}

// The error sources at their level: every trial of a campaign runs on one
// arm (the profile's own, or `--arms K` drawn around it), and trials.csv's
// offsets, which each trial applied, are its arm's in arms.csv.
TEST(CampaignSummary, EachTrialRunsOnItsArmAndArmsCsvRecordsEveryDraw) {
  auto arms_of = [](const std::string& dir) { return ReadCsv(dir + "/arms.csv"); };
  auto expect_trials_on_their_arms = [](const Csv& trials, const Csv& arms, const std::vector<int>& arm_of_trial) {
    ASSERT_EQ(trials.rows.size(), arm_of_trial.size());
    for (std::size_t t = 0; t < trials.rows.size(); ++t) {
      const int a = arm_of_trial[t];
      EXPECT_EQ(trials.Num(t, "arm"), a) << "trial " << t;
      for (const char* joint : {"base", "shoulder", "elbow"}) {
        const std::string column = std::string("offset_") + joint + "_deg";
        EXPECT_NEAR(trials.Num(t, column), arms.Num(static_cast<std::size_t>(a), column), 0.6e-4) << column << " of trial " << t;
      }
    }
  };
  // --arms 1: both trials on one arm drawn around the paper's (nonzero uncertainty: the draw is off zero).
  const std::string one = Tmp("mc_arms1"), three = Tmp("mc_arms3");
  const CommandResult r1 = Mearm("montecarlo --arms 1 --trials 2 --seed 21 --per-color 1 --jobs 2 --out " + one);
  ASSERT_EQ(r1.exit_code, 0) << r1.err;
  const Csv arms1 = arms_of(one);
  ASSERT_EQ(arms1.rows.size(), 1u);
  EXPECT_EQ(arms1.Str(0, "drawn"), "1");
  EXPECT_GT(std::abs(arms1.Num(0, "offset_shoulder_deg")), 1e-3);
  expect_trials_on_their_arms(ReadCsv(one + "/trials.csv"), arms1, {0, 0});
  EXPECT_EQ(Json::parse(ReadFile(one + "/campaign.json"))["arms"], 1);
  EXPECT_EQ(Json::parse(ReadFile(one + "/summary.json"))["intervals"]["unit"], "trial");
  // --arms 3 --trials 1: three arms, each different, each trial naming its own.
  const CommandResult r3 = Mearm("montecarlo --arms 3 --trials 1 --seed 21 --per-color 1 --jobs 2 --out " + three);
  ASSERT_EQ(r3.exit_code, 0) << r3.err;
  const Csv arms3 = arms_of(three);
  ASSERT_EQ(arms3.rows.size(), 3u);
  for (std::size_t a = 0; a < 3; ++a) {
    EXPECT_EQ(arms3.Num(a, "arm"), static_cast<double>(a));
    for (std::size_t b = a + 1; b < 3; ++b) {
      EXPECT_NE(arms3.Num(a, "offset_shoulder_deg"), arms3.Num(b, "offset_shoulder_deg"));
      EXPECT_NE(arms3.Num(a, "link_a2_cm"), arms3.Num(b, "link_a2_cm"));
      EXPECT_NE(arms3.Num(a, "camera_dx_cm"), arms3.Num(b, "camera_dx_cm"));
    }
  }
  EXPECT_EQ(arms3.Str(0, "seed"), arms1.Str(0, "seed"));  // arm 0 of seed 21, whatever K
  expect_trials_on_their_arms(ReadCsv(three + "/trials.csv"), arms3, {0, 1, 2});
  EXPECT_EQ(Json::parse(ReadFile(three + "/summary.json"))["intervals"]["arms"], 3);
  // Out of range or not splitting: one line, exit 2, nothing run.
  for (const char* bad : {"--arms -1 --trials 2", "--arms 10001 --trials 1", "--arms 1000 --trials 1001",
                          "--arms 2 --trials 0", "--arms x"}) {
    const CommandResult r = Mearm(std::string("montecarlo ") + bad + " --out " + Tmp("mc_arms_bad"));
    EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.err;
    EXPECT_NE(r.err.find("--arms"), std::string::npos) << bad << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << bad << ": " << r.err;
  }
}

// `report` refuses a trials.csv and a routes.csv that are not one
// campaign's (a route missing, one trial's rows from another campaign), and
// a cell that is not a finite number, naming the files.
TEST(CampaignSummary, FilesOfTwoCampaignsOrNonFiniteCellsAreRefused) {
  const std::string missing = CopyFixture("fixture_missing_route");
  std::string routes;
  {
    std::ifstream in(missing + "/routes.csv");
    std::string line;
    for (int n = 0; std::getline(in, line); ++n) {
      if (n != 3) routes += line + "\n";
    }
  }
  std::ofstream(missing + "/routes.csv") << routes;
  const CommandResult r = Mearm("report " + missing);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("are not one campaign's"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(missing + "/summary.json"));

  const std::string nan = CopyFixture("fixture_nan");
  std::string text;
  {
    std::ifstream in(nan + "/routes.csv");
    std::stringstream s;
    s << in.rdbuf();
    text = s.str();
  }
  const std::string errors = ",0.5000,0.0000,0.0000,0.5000,0.5000,0.5000,";  // trial 0's first route: err_x_cm...
  ASSERT_NE(text.find(errors), std::string::npos);
  text.replace(text.find(errors), errors.size(), ",nan,0.0000,0.0000,0.5000,0.5000,0.5000,");
  std::ofstream(nan + "/routes.csv") << text;
  const CommandResult n = Mearm("report " + nan);
  EXPECT_EQ(n.exit_code, 2) << n.err;
  EXPECT_NE(n.err.find("routes.csv:2: err_x_cm: 'nan' must be a finite number"), std::string::npos) << n.err;
}

// Every cell is checked against what montecarlo writes, and the line names
// the file, its line and its column: edits a user (or another tool) could
// make, each refused with exit 2 and no summary written.
TEST(CampaignSummary, EveryCellIsCheckedAgainstWhatMontecarloWrites) {
  struct Edit {
    const char* file;
    int line;  // 1 = the header
    const char* column;
    const char* value;  // nullptr: a column added
    const char* expected;
  };
  const Edit edits[] = {
      {"routes.csv", 2, "step", "drop", "routes.csv:2: step: 'drop' must be pick or place"},
      {"routes.csv", 3, "success", "2", "routes.csv:3: success: '2' must be 0 or 1"},
      {"routes.csv", 2, "err_xyz_cm", "-0.5", "routes.csv:2: err_xyz_cm: '-0.5' must be a finite number, 0 or more"},
      {"routes.csv", 4, "err_xyz_cm", "1e309", "routes.csv:4: err_xyz_cm: '1e309' must be a finite number"},
      {"routes.csv", 2, "iterations", "-4", "routes.csv:2: iterations: '-4' must be a whole number from 0 to 2^31-1"},
      {"trials.csv", 2, "seed", "99999999999999999999999", "trials.csv:2: seed: '99999999999999999999999' must be a whole number from 0 to 2^64-1"},
      {"trials.csv", 3, "picked", "nan", "trials.csv:3: picked: 'nan' must be a whole number"},
      {"trials.csv", 2, "objects", "-12", "trials.csv:2: objects: '-12' must be a whole number"},
      {"routes.csv", 1, "mood", nullptr, "routes.csv: column 21 'mood' is not one montecarlo writes"},
  };
  for (const Edit& e : edits) {
    const std::string dir = CopyFixture(std::string("cells_") + e.column);
    const std::string path = dir + "/" + e.file;
    std::ifstream in(path);
    std::string text, line, header;
    for (int n = 1; std::getline(in, line); ++n) {
      std::vector<std::string> cells;
      std::stringstream ss(line);
      for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
      if (line.back() == ',') cells.push_back("");
      if (n == 1) header = line;
      if (e.value == nullptr) {
        cells.push_back(n == 1 ? e.column : "happy");
      } else if (n == e.line) {
        std::stringstream hs(header);
        int k = 0;
        for (std::string c; std::getline(hs, c, ','); ++k) {
          if (c == e.column) cells[static_cast<std::size_t>(k)] = e.value;
        }
      }
      for (std::size_t k = 0; k < cells.size(); ++k) text += (k ? "," : "") + cells[k];
      text += "\n";
    }
    in.close();
    std::ofstream(path) << text;
    const CommandResult r = Mearm("report " + dir);
    EXPECT_EQ(r.exit_code, 2) << e.expected << ": " << r.err;
    EXPECT_NE(r.err.find(e.expected), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(dir + "/summary.json")) << e.column;
  }
}

}  // namespace
}  // namespace mearm::testing::campaign_summary_test
