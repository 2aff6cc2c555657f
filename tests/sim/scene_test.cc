#include "sim/scene.h"
#include "sim/workspace.h"

#include <gtest/gtest.h>

#include "kinematics/target_check.h"

namespace mearm::sim {
namespace {

std::string Error(const std::string& json) {
  try {
    ParseLayoutJson(json, "layout.json");
  } catch (const SimError& e) {
    return e.what();
  }
  return "";
}

TEST(Layout, Paper12JsonGivesThePaper12SceneObjects) {
  const Layout layout = LoadLayout(std::string(MEARM_SOURCE_DIR) + "/scenes/paper12.json");
  ASSERT_EQ(layout.objects.size(), 12u);
  const auto from_json = LoadLayoutScene(layout, "paper12.json");
  const auto from_xml = Twin::LoadFile(ResolveScenePath("paper12"));
  const auto a = from_json->Objects(), b = from_xml->Objects();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].color, b[i].color);
    EXPECT_LT((a[i].p_B_cm - b[i].p_B_cm).norm(), 1e-6);
  }
  EXPECT_NEAR(a[0].p_B_cm.x(), -10.99, 1e-9);
  EXPECT_NEAR(a[0].p_B_cm.y(), 49.70, 1e-9);
  EXPECT_NEAR(a[0].p_B_cm.z(), 0.5, 1e-9);
}

TEST(Layout, BadInputNamesTheFieldAndFile) {
  EXPECT_NE(Error("{").find("layout.json:1: not valid JSON"), std::string::npos) << Error("{");
  EXPECT_NE(Error("{\n \"objects\": [\n  {\"color\": red}]}").find("layout.json:3: not valid JSON"), std::string::npos);
  EXPECT_NE(Error("[]").find("must be a JSON object"), std::string::npos);
  EXPECT_NE(Error(R"({"objects": [{"color": "pink", "x_cm": 0, "y_cm": 40}]})").find("objects[0].color \"pink\""),
            std::string::npos);
  EXPECT_NE(Error(R"({"objects": [{"color": "red", "x_cm": "a", "y_cm": 40}]})").find("objects[0].x_cm must be a number"),
            std::string::npos);
  EXPECT_NE(Error(R"({"objects": [{"color": "red", "x_cm": 0, "y_cm": 40, "z": 1}]})").find("unknown key \"z\""),
            std::string::npos);
  EXPECT_NE(Error(R"({"objects": [{"color": "red", "x_cm": 500, "y_cm": 40}]})").find("off the table"), std::string::npos);
  EXPECT_NE(Error(R"({"objects": [], "table_rgb": [2, 0, 0]})").find("table_rgb[0]"), std::string::npos);
  EXPECT_NE(Error(R"({"things": []})").find("unknown key \"things\""), std::string::npos);
}

// The limits MuJoCo cannot be asked to change, checked before it is called:
// the object count, objects inside each other, numbers past a double.
TEST(Layout, TooManyOverlappingOrOverflowingObjectsAreRefusedBeforeMuJoCo) {
  auto grid = [](std::size_t n) {
    std::string json = R"({"objects": [)";
    for (std::size_t i = 0; i < n; ++i) {
      json += (i ? ", " : "") + std::string(R"({"color": "red", "x_cm": )") + std::to_string(-24.0 + (i % 12) * 4.2) +
              R"(, "y_cm": )" + std::to_string(22.0 + (i / 12) * 4.5) + "}";
    }
    return json + "]}";
  };
  EXPECT_EQ(Error(grid(kMaxLayoutObjects)), "");
  EXPECT_NE(Error(grid(kMaxLayoutObjects + 1)).find("objects: 97 objects; a layout holds at most 96"), std::string::npos);
  EXPECT_NE(Error(grid(10000)).find("at most 96"), std::string::npos);
  EXPECT_NE(Error(R"({"objects": [{"color": "red", "x_cm": 0, "y_cm": 40}, {"color": "blue", "x_cm": 1.9, "y_cm": 40}]})")
                .find("objects[1] overlaps objects[0]: centres 1.90 cm apart"),
            std::string::npos);
  EXPECT_EQ(Error(R"({"objects": [{"color": "red", "x_cm": 0, "y_cm": 40}, {"color": "blue", "x_cm": 2.0, "y_cm": 40}]})"), "");
  const std::string overflow = Error(R"({"objects": [{"color": "red", "x_cm": 1e309, "y_cm": 40}]})");
  EXPECT_NE(overflow.find("layout.json:1: x_cm: 1e309 is past a double's range"), std::string::npos) << overflow;
  EXPECT_EQ(overflow.find("json.exception"), std::string::npos) << overflow;
  // The most objects a layout holds, packed as tight as the check admits
  // (touching, in rows offset by half a width: six neighbours each), awake
  // and in contact, run without running out of contacts or constraint rows
  // (a buffer too small overflows at the first contacts: a few steps tell).
  std::string packed = R"({"objects": [)";
  for (std::size_t i = 0; i < kMaxLayoutObjects; ++i) {
    const double row = static_cast<double>(i / 12), x = -12.0 + static_cast<double>(i % 12) * 2.0 + (i / 12 % 2) * 1.0;
    packed += (i ? ", " : "") + std::string(R"({"color": "green", "x_cm": )") + std::to_string(x) + R"(, "y_cm": )" +
              std::to_string(30.0 + row * 1.7321) + "}";
  }
  const std::unique_ptr<Twin> tight = LoadLayoutScene(ParseLayoutJson(packed + "]}", "packed.json"), "packed.json");
  tight->SetSleep({.enabled = false});
  for (int k = 0; k < 5; ++k) tight->Step();
  EXPECT_EQ(tight->WarningCount(), 0) << tight->WarningSummary();
  EXPECT_GT(tight->data()->ncon, 4 * static_cast<int>(kMaxLayoutObjects));  // the table and the neighbours
  EXPECT_THROW(LoadLayout(std::string(MEARM_SOURCE_DIR) + "/scenes"), SimError);  // a folder
}

TEST(Layout, JsonRoundTrip) {
  Layout l;
  l.objects = {{"red", 1.5, 40.25}, {"blue", -3, 50}};
  l.appearance.table_rgb = std::array<double, 3>{0.6, 0.45, 0.3};
  const Layout back = ParseLayoutJson(LayoutToJson(l), "x");
  ASSERT_EQ(back.objects.size(), 2u);
  EXPECT_EQ(back.objects[1].color, "blue");
  EXPECT_DOUBLE_EQ(back.objects[0].y_cm, 40.25);
  EXPECT_DOUBLE_EQ((*back.appearance.table_rgb)[2], 0.3);
}

TEST(Layout, MissingFileAndSceneAreNamed) {
  try {
    LoadLayout("/nonexistent.json");
    FAIL();
  } catch (const SimError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent.json: cannot open"), std::string::npos);
  }
  try {
    Twin::LoadFile(ResolveScenePath("no_such_scene"));
    FAIL();
  } catch (const SimError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_scene.xml: no such scene file"), std::string::npos);
  }
}

TEST(Layout, MalformedMjcfGivesMujocosMessageWithTheFile) {
  try {
    Twin::LoadText("<mujoco><worldbody><geom type=\"sphere\" size=\"x\"/></worldbody></mujoco>", "broken.xml");
    FAIL();
  } catch (const SimError& e) {
    EXPECT_NE(std::string(e.what()).find("broken.xml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("MuJoCo"), std::string::npos) << e.what();
  }
}

TEST(RandomLayout, SeededSpacedReachableAndRepeatable) {
  const kinematics::ArmModel arm = kinematics::PaperArm();
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    const Layout a = RandomLayout(seed, arm), b = RandomLayout(seed, arm);
    ASSERT_EQ(a.objects.size(), 12u);
    int per_color[3] = {0, 0, 0};
    for (std::size_t i = 0; i < a.objects.size(); ++i) {
      EXPECT_EQ(a.objects[i].x_cm, b.objects[i].x_cm);
      EXPECT_EQ(a.objects[i].y_cm, b.objects[i].y_cm);
      EXPECT_TRUE(kinematics::CheckTarget(arm, {a.objects[i].x_cm, a.objects[i].y_cm, 12.73}).ok());
      for (std::size_t j = 0; j < i; ++j) {
        EXPECT_GE(std::hypot(a.objects[i].x_cm - a.objects[j].x_cm, a.objects[i].y_cm - a.objects[j].y_cm), 3.0);
      }
      for (int c = 0; c < 3; ++c) per_color[c] += a.objects[i].color == LayoutColors()[c];
    }
    EXPECT_EQ(per_color[0], 4);
    EXPECT_EQ(per_color[1], 4);
    EXPECT_EQ(per_color[2], 4);
  }
  EXPECT_NE(RandomLayout(1, arm).objects[0].x_cm, RandomLayout(2, arm).objects[0].x_cm);
}

}  // namespace
}  // namespace mearm::sim
