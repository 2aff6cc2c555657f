// The admitted area, rule by rule: the table, the camera's whole view, 1 cm
// from every bin wall and every other object, and within reach.
#include "sim/workspace.h"

#include <gtest/gtest.h>

#include "kinematics/arm_model.h"
#include "sim/scene.h"

namespace mearm::sim {
namespace {

std::vector<LayoutProblem> Problems(const std::vector<LayoutObject>& objects) {
  Layout layout;
  layout.objects = objects;
  const std::unique_ptr<Twin> cell = LoadLayoutScene(layout, "test");
  return FindLayoutProblems(*cell, kinematics::PaperArm(), "overhead");
}

LayoutObject Red(double x_cm, double y_cm) { return {"red", x_cm, y_cm}; }

TEST(AdmittedArea, EveryRuleIsNamedWithItsNumbers) {
  // The bins' walls end at x = -15.2 cm (bins at x = -20 cm, 4.5 cm walls 0.3 cm thick).
  const auto bin = Problems({Red(-14.0, 45.0)});
  ASSERT_EQ(bin.size(), 1u);
  EXPECT_EQ(bin[0].rule, "bin");
  EXPECT_EQ(bin[0].ToString(), "objects[0] (obj00_red) at (-14.00, 45.00) cm: its edge 0.20 cm from bin_green's wall "
                               "(the admitted area keeps 1.00 cm)");
  EXPECT_TRUE(Problems({Red(-13.19, 45.0)}).empty());  // edge 1.01 cm from the wall
  const auto on_wall = Problems({Red(-15.5, 45.0)});
  ASSERT_EQ(on_wall.size(), 1u);
  EXPECT_NE(on_wall[0].what.find("stands on bin_green's wall"), std::string::npos) << on_wall[0].what;
  const auto spacing = Problems({Red(0.0, 45.0), {"blue", 2.5, 45.0}});
  ASSERT_EQ(spacing.size(), 2u);
  EXPECT_EQ(spacing[0].rule, "spacing");
  EXPECT_NE(spacing[0].what.find("its edge 0.50 cm from objects[1] (obj01_blue)"), std::string::npos) << spacing[0].what;
  EXPECT_TRUE(Problems({Red(0.0, 45.0), {"blue", 3.0, 45.0}}).empty());  // 1 cm edge to edge: the paper's spacing
  const auto view = Problems({Red(0.0, 75.0)});
  ASSERT_EQ(view.size(), 1u);
  EXPECT_EQ(view[0].rule, "view");
  EXPECT_NE(view[0].what.find("not wholly inside the camera's 640x480 view"), std::string::npos);
}

TEST(AdmittedArea, ThePapersLayoutAndRandomLayoutsAreAdmitted) {
  const std::unique_ptr<Twin> paper = Twin::LoadFile(ResolveScenePath("paper12"));
  EXPECT_TRUE(FindLayoutProblems(*paper, kinematics::PaperArm(), "overhead").empty());
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const std::unique_ptr<Twin> cell = LoadLayoutScene(RandomLayout(seed, kinematics::PaperArm()), "random");
    const auto problems = FindLayoutProblems(*cell, kinematics::PaperArm(), "overhead");
    EXPECT_TRUE(problems.empty()) << "seed " << seed << ": " << problems.front().ToString();
  }
}

// The view is where the camera sees a whole object: its edges, found by
// walking out from the centre of the table, lie within the frame's.
TEST(AdmittedArea, TheViewEndsWhereAnObjectsRimLeavesTheFrame) {
  double y_top = 45.0;
  while (Problems({Red(0.0, y_top + 0.1)}).empty()) y_top += 0.1;
  double y_bottom = 45.0;
  while (Problems({Red(0.0, y_bottom - 0.1)}).empty()) y_bottom -= 0.1;
  // The overhead camera looks straight down from 52 cm over (−0.5, 44) cm, fovy 32.2°: at an object's
  // top (z = 1 cm) the frame spans 51 tan(16.1°) = ±14.72 cm about y = 44, less the 1 cm radius:
  // 30.28 .. 57.72 cm (walked in 0.1 cm steps).
  EXPECT_NEAR(y_top, 57.72, 0.15);
  EXPECT_NEAR(y_bottom, 30.28, 0.15);
}

}  // namespace
}  // namespace mearm::sim
