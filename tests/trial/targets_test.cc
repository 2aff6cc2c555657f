// A campaign's figures against targets: the shipped paper targets load, a
// bad file is refused by entry and field, and the table marks each figure.
#include "trial/targets.h"

#include "trial/calibrate.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "config/paths.h"
#include "trial/run_trial.h"

namespace mearm::trial {
namespace {

using Json = nlohmann::ordered_json;

std::string ErrorOf(const std::string& text) {
  const std::string path = ::testing::TempDir() + "/targets_bad.yaml";
  std::ofstream(path) << text;
  try {
    LoadTargets(path);
  } catch (const TrialError& e) {
    return e.what();
  }
  return "";
}

TEST(Targets, ThePapersLoadWithTheIssuesBands) {
  const Targets t = LoadTargets(config::ShippedPaperTargetsPath());
  ASSERT_EQ(t.targets.size(), 17u);
  const Target& mean = t.targets[0];
  EXPECT_EQ(mean.figure, "error_cm.xyz.mean");
  EXPECT_DOUBLE_EQ(mean.Lo(), 0.624 * 0.9);
  EXPECT_DOUBLE_EQ(mean.Hi(), 0.624 * 1.1);
  EXPECT_EQ(mean.Band(), "0.624 ± 10%");
  EXPECT_TRUE(mean.Met(0.6864));  // the band's edges are in it
  EXPECT_FALSE(mean.Met(0.687));
  EXPECT_FALSE(mean.Met(0.561));
  for (const Target& target : t.targets) {
    if (target.figure == "error_cm.z.mean") {
      EXPECT_EQ(target.Band(), "0 ± 0.1");
      EXPECT_TRUE(target.Met(-0.1));
      EXPECT_FALSE(target.Met(-0.21));  // gravity sag uncorrected
    }
    if (target.figure == "place_success.total") {
      EXPECT_EQ(target.Band(), "≥ 0.99");
      EXPECT_TRUE(target.Met(1.0));
      EXPECT_FALSE(target.Met(0.985));
    }
  }
}

TEST(Targets, ABadFileIsRefusedByEntryAndField) {
  const std::string ok = "targets:\n  - {name: m, figure: error_cm.xyz.mean, value: 0.624, within_pct: 10}\n";
  EXPECT_EQ(ErrorOf(ok), "");
  auto with = [&](const std::string& from, const std::string& to) {
    std::string s = ok;
    s.replace(s.find(from), from.size(), to);
    return ErrorOf(s);
  };
  EXPECT_NE(with("value: 0.624", "value: .nan").find("targets[0].value: '.nan' must be a finite number"), std::string::npos);
  EXPECT_NE(with("within_pct: 10", "within_pct: -1").find("targets[0].within_pct: -1 must be above 0"), std::string::npos);
  EXPECT_NE(with("within_pct: 10", "within_pct: 10, at_least: 0.9").find("exactly one of"), std::string::npos);
  EXPECT_NE(with("figure: error_cm.xyz.mean, ", "").find("targets[0].figure: is required"), std::string::npos);
  EXPECT_NE(with("value: 0.624", "valu: 0.624").find("targets[0].valu: unknown field"), std::string::npos);
  EXPECT_NE(with("value: 0.624, within_pct: 10", "value: 1, at_least: 0.99").find("drop value"), std::string::npos);
  EXPECT_NE(ErrorOf(ok + "  - {name: n, figure: error_cm.xyz.mean, value: 1, within: 1}\n").find("has a target already"),
            std::string::npos);
  EXPECT_NE(with("within_pct: 10", "within_pct: 10, weight: -1").find("targets[0].weight: -1 must be 0 or more"), std::string::npos);
  EXPECT_NE(with("within_pct: 10", "within_pct: 10, weight: .inf").find("targets[0].weight"), std::string::npos);
  EXPECT_NE(ErrorOf("targets: []\n").find("a list of targets is required"), std::string::npos);
  EXPECT_NE(ErrorOf("targets: [\n").find("not YAML"), std::string::npos);
  EXPECT_NE(ErrorOf("").find("a list of targets is required"), std::string::npos);
  try {
    LoadTargets(::testing::TempDir() + "/no_such_targets.yaml");
    FAIL();
  } catch (const TrialError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_targets.yaml: cannot read the targets file"), std::string::npos);
  }
}

TEST(Targets, TheTableMarksEachFigureAndCountsTheMet) {
  const Targets t = {"t",
                     {{"xyz mean", "error_cm.xyz.mean", Target::Kind::kWithinPct, 0.624, 10},
                      {"z mean", "error_cm.z.mean", Target::Kind::kWithin, 0.0, 0.1},
                      {"places", "place_success.total", Target::Kind::kAtLeast, 0.99, 0},
                      {"shape", "weibull.shape", Target::Kind::kWithinPct, 2.045, 10}}};
  const Json good = Json::parse(R"({"error_cm": {"xyz": {"mean": 0.65}, "z": {"mean": -0.05}},
                                    "place_success": {"total": 0.995}, "weibull": {"shape": 2.0}})");
  const Json bad = Json::parse(R"({"error_cm": {"xyz": {"mean": 0.70}, "z": {"mean": -0.21}},
                                   "place_success": {"total": 0.95}, "weibull": null})");
  bool all_met = false;
  const std::string table = TargetsTable(t, {{"good", good}}, &all_met);
  EXPECT_TRUE(all_met);
  EXPECT_NE(table.find("| xyz mean | 0.624 ± 10% | 0.650 ✓ |"), std::string::npos) << table;
  EXPECT_NE(table.find("| targets met | | 4 of 4 |"), std::string::npos) << table;
  const std::string both = TargetsTable(t, {{"good", good}, {"bad", bad}}, &all_met);
  EXPECT_FALSE(all_met);
  EXPECT_NE(both.find("| z mean | 0 ± 0.1 | -0.050 ✓ | -0.210 ✗ |"), std::string::npos) << both;
  EXPECT_NE(both.find("| shape | 2.045 ± 10% | 2.000 ✓ | – ✗ |"), std::string::npos) << both;  // no fit: missed
  EXPECT_NE(both.find("| targets met | | 4 of 4 | 0 of 4 |"), std::string::npos) << both;
  // A figure the summary does not hold is an error naming the campaign and the path.
  try {
    TargetsTable({"t", {{"p", "pick_success.total", Target::Kind::kAtLeast, 0.9, 0}}}, {{"good", good}}, &all_met);
    FAIL();
  } catch (const TrialError& e) {
    EXPECT_NE(std::string(e.what()).find("good: summary.json has no pick_success.total (at 'pick_success')"),
              std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(std::isnan(FigureOf(bad, "weibull", "bad")));
}

// The calibration's loss of one figure: 1 at a band's edge, quadratic in
// the miss, nothing above a floor, 25 where the campaign gave no figure.
TEST(Targets, TheCalibrationsLossIsOneAtTheBandsEdge) {
  const Targets t = LoadTargets(config::ShippedPaperTargetsPath());
  const Target& mean = t.targets[0];     // 0.624 ± 10%
  const Target& z_mean = t.targets[9];   // 0 ± 0.1
  const Target& places = t.targets[14];  // at least 0.99
  ASSERT_EQ(places.kind, Target::Kind::kAtLeast);
  EXPECT_DOUBLE_EQ(TargetLoss(mean, 0.624), 0.0);
  EXPECT_NEAR(TargetLoss(mean, 0.624 * 1.1), 1.0, 1e-12);
  EXPECT_NEAR(TargetLoss(mean, 0.624 * 0.8), 4.0, 1e-12);
  EXPECT_NEAR(TargetLoss(z_mean, -0.1), 1.0, 1e-12);
  EXPECT_NEAR(TargetLoss(z_mean, 0.3), 9.0, 1e-12);
  EXPECT_DOUBLE_EQ(TargetLoss(places, 0.99), 0.0);
  EXPECT_DOUBLE_EQ(TargetLoss(places, 1.0), 0.0);
  EXPECT_NEAR(TargetLoss(places, 0.98), 1.0, 1e-9);   // a floor's shortfall in units of 1 - floor
  EXPECT_NEAR(TargetLoss(places, 0.95), 16.0, 1e-9);
  EXPECT_DOUBLE_EQ(mean.weight, 1.0);
  EXPECT_DOUBLE_EQ(t.targets.back().weight, 0.0);  // trials sorted 12/12: the gripper's, checked, not fitted
  EXPECT_DOUBLE_EQ(TargetLoss(mean, std::nan("")), 25.0);
  EXPECT_DOUBLE_EQ(TargetLoss(places, std::nan("")), 25.0);
}

}  // namespace
}  // namespace mearm::trial
