// The whole view as workspace: single objects across the admitted area —
// a grid over all of it, the strip beside the bins and its corners — each
// sorted 1/1 by the whole closed loop with the nominal model; the pick map's
// files, and the same map whatever the number of workers.
#include "trial/pickmap.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include "core/json.h"

#include "kinematics/arm_model.h"
#include "sim/workspace.h"
#include "trial/cell.h"
#include "trial/run_trial.h"
#include "trial/workers.h"

namespace mearm::trial {
namespace {

namespace fs = std::filesystem;

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

PickmapConfig Map(double step_cm, const std::string& out) {
  PickmapConfig c;
  c.step_cm = step_cm;
  c.color = "red";
  c.jobs = 2;
  c.out = ::testing::TempDir() + "/" + out;
  fs::remove_all(c.out);
  return c;
}

// The admitted area's hard places, each alone, each colour in turn: its
// corners, and the strip 1 cm from the bins' walls from the view's bottom to
// its top (where the open pad struck a wall before the approach from above).
TEST(Pickmap, TheStripBesideTheBinsAndTheCornersAreSortedOneOfOne) {
  const std::unique_ptr<sim::Twin> empty = LoadEmptyCell();
  const sim::Workspace w(*empty, kinematics::PaperArm(), "overhead");
  std::vector<Eigen::Vector2d> points;
  const double x_strip = -13.15;  // the disc's edge 1.05 cm from the walls' face at x = -15.2 cm
  for (double y = 20; y <= 70; y += 0.05) {
    if (!w.Check({x_strip, y})) points.push_back({x_strip, y});
    if (!points.empty() && points.back().y() != y) break;
  }
  ASSERT_GE(points.size(), 400u);  // 20 cm and more of strip
  const Eigen::Vector2d low = points.front(), high = points.back();
  std::vector<Eigen::Vector2d> chosen = {low, high};
  for (double f : {0.2, 0.4, 0.6, 0.8}) chosen.push_back(low + f * (high - low));
  for (const double y : {low.y(), high.y()}) {  // the far corners
    double x = 10;
    while (!w.Check({x + 0.05, y})) x += 0.05;
    chosen.push_back({x, y});
  }
  const char* colors[] = {"red", "green", "blue"};
  for (std::size_t k = 0; k < chosen.size(); ++k) {
    TrialInputs in = LoadTrialInputs(TrialConfig{});
    in.layout = sim::Layout{};
    in.layout->objects.push_back({colors[k % 3], chosen[k].x(), chosen[k].y()});
    const TrialResult r = RunTrial(in);
    EXPECT_EQ(r.twin.picked, 1) << colors[k % 3] << " at " << chosen[k].transpose();
    EXPECT_EQ(r.twin.placed, 1) << colors[k % 3] << " at " << chosen[k].transpose();
    EXPECT_TRUE(r.expected_lost.empty());
  }
}

// In this process (jobs 1): a coarse map over the whole view, its files;
// bad options named before anything runs; workers refused once this
// process has rendered (they would hang on the renderer's locks).
TEST(Pickmap, ACoarseMapInThisProcessAndItsRefusals) {
  PickmapConfig c = Map(8.0, "pickmap8");
  c.jobs = 1;
  const PickmapResult r = RunPickmap(c);
  EXPECT_GE(r.admitted_points, 12);
  EXPECT_EQ(r.pickable_admitted, r.admitted_points);
  const std::string csv = ReadText(c.out + "/pickmap.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "x_cm,y_cm,color,admitted,rule,trials,attempts,picks,places,mean_error_cm,neighbours_moved");
  EXPECT_EQ(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')), r.points.size() + 1);
  const nlohmann::json j = nlohmann::json::parse(ReadText(c.out + "/pickmap.json"));
  EXPECT_EQ(j["admitted_points"], r.admitted_points);
  EXPECT_DOUBLE_EQ(j["admitted_fraction"].get<double>(), 1.0);
  EXPECT_GT(fs::file_size(c.out + "/pickmap.png"), 5000u);

  PickmapConfig bad = Map(0.1, "pickmap_bad");
  try {
    RunPickmap(bad);
    ADD_FAILURE() << "--step-cm 0.1 was taken";
  } catch (const TrialError& e) {
    EXPECT_EQ(std::string(e.what()), "pickmap: --step-cm 0.100 must be in [0.25, 10]");
  }
  bad = Map(2.0, "pickmap_bad");
  bad.color = "purple";
  EXPECT_THROW(RunPickmap(bad), TrialError);
  EXPECT_FALSE(fs::exists(bad.out + "/pickmap.csv"));
  // jobs 2, and this process has rendered: refused while the renderer runs
  // threads here (llvmpipe starts one a core; a one-core machine none).
  bad = Map(8.0, "pickmap_forked");
  if (ThreadCount() > 1) {
    try {
      RunPickmap(bad);
      ADD_FAILURE() << "workers forked from a process running " << ThreadCount() << " threads";
    } catch (const TrialError& e) {
      EXPECT_NE(std::string(e.what()).find("it has rendered"), std::string::npos) << e.what();
    }
  } else {
    EXPECT_EQ(RunPickmap(bad).pickable_admitted, r.pickable_admitted);
  }
}

}  // namespace
}  // namespace mearm::trial
