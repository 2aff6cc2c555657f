// Stepping without the sleepers (reduced_stepping.h): the arm and the awake
// objects move as the full model moves them, the sleepers stay where they
// sleep, and whatever cannot be taken reduced is stepped full.
#include <filesystem>
#include <functional>
#include <fstream>
#include <limits>

#include <gtest/gtest.h>

#include "kinematics/arm_model.h"
#include "sim/reduced_stepping.h"
#include "sim/scene.h"
#include "sim/sim_backend.h"
#include "sim/twin.h"
#include "sim/workspace.h"

namespace mearm::sim {
namespace {

// Two twins of one scene: reduced stepping on (the default) and off.
struct Pair {
  std::unique_ptr<Twin> reduced, full;
  explicit Pair(const std::function<std::unique_ptr<Twin>()>& load) : reduced(load()), full(load()) {
    full->SetSleep({.step_without_sleepers = false});
    for (Twin* t : {reduced.get(), full.get()}) t->SetArmPose(HomePose(kinematics::PaperArm()));
  }
  void Step(int n) {
    reduced->Step(n);
    full->Step(n);
  }
  // Wakes every object of both (the reduced twin stepping without its
  // sleepers, the full one not), then `move`s each twin's state.
  void WakeAndMove(const std::function<void(const mjModel*, mjData*)>& move) {
    for (Twin* t : {reduced.get(), full.get()}) {
      t->SetSleep({.step_without_sleepers = t == reduced.get()});
      move(t->model(), t->data());
      mj_forward(t->model(), t->data());
    }
  }
  // Both at the same time, the arm and every object within tol_m of each other.
  void ExpectSame(double tol_m, const std::string& when) const {
    ASSERT_EQ(reduced->time_s(), full->time_s()) << when;
    EXPECT_LT((reduced->ArmJointsRad() - full->ArmJointsRad()).cwiseAbs().maxCoeff(), tol_m) << when;
    EXPECT_NEAR(reduced->FingerHalfGapM(), full->FingerHalfGapM(), tol_m) << when;
    EXPECT_LT((reduced->SitePositionCm("grip") - full->SitePositionCm("grip")).norm(), 100 * tol_m) << when;
    const std::vector<ObjectState> a = reduced->Objects(), b = full->Objects();
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_LT((a[i].p_B_cm - b[i].p_B_cm).norm(), 100 * tol_m) << when << ": " << a[i].name;
    }
    EXPECT_EQ(reduced->SleepingObjects(), full->SleepingObjects()) << when;
  }
};

// `xml` (a layout's scene) with its <size> asking for this room.
std::string WithSize(std::string xml, int nconmax, int njmax) {
  const std::size_t at = xml.find("<size ");
  EXPECT_NE(at, std::string::npos);
  if (at == std::string::npos) return xml;
  return xml.replace(at, xml.find("/>", at) + 2 - at,
                     "<size nconmax=\"" + std::to_string(nconmax) + "\" njmax=\"" + std::to_string(njmax) + "\"/>");
}

std::unique_ptr<Twin> Paper12() { return Twin::LoadFile(ResolveScenePath("paper12")); }

// The objects paper12 stands on the table settle each alone and sleep from
// the first step (SleepOptions::start_resting): where they would have come to
// rest together in the full model (within 1e-9 m and 1e-9 of their
// orientations), and woken there they stay at rest.
TEST(ReducedStepping, ObjectsStandingOnTheTableSleepFromTheStartWhereTheyWouldSettle) {
  auto at_once = Paper12(), settled = Paper12();
  settled->SetSleep({.step_without_sleepers = false, .start_resting = false});
  for (Twin* t : {at_once.get(), settled.get()}) t->SetArmPose(HomePose(kinematics::PaperArm()));
  at_once->Step(1);
  EXPECT_EQ(at_once->SleepingObjects(), 12);
  EXPECT_EQ(at_once->FullSteps(), 0);
  at_once->Step(249);
  settled->Step(250);  // settle together, rest 0.2 s, sleep
  ASSERT_EQ(settled->SleepingObjects(), 12);
  EXPECT_EQ(settled->FullSteps(), 250);  // the full model's
  const mjModel* m = at_once->model();
  double worst_m = 0, worst_quat = 0;
  for (int b = 0; b < m->nbody; ++b) {
    if (m->body_jntnum[b] != 1 || m->jnt_type[m->body_jntadr[b]] != mjJNT_FREE) continue;
    const int q = m->jnt_qposadr[m->body_jntadr[b]];
    for (int k = 0; k < 3; ++k) worst_m = std::max(worst_m, std::abs(at_once->data()->qpos[q + k] - settled->data()->qpos[q + k]));
    for (int k = 3; k < 7; ++k) worst_quat = std::max(worst_quat, std::abs(at_once->data()->qpos[q + k] - settled->data()->qpos[q + k]));
  }
  EXPECT_LT(worst_m, 1e-9);
  EXPECT_LT(worst_quat, 1e-9);
}

// Only what stands still on the table alone starts asleep: not two objects
// 0.5 mm apart, not one held 1 cm above the table (it falls), not one with
// a velocity, not one whose pose is not finite.
TEST(ReducedStepping, WhatDoesNotStandStillAloneOnTheTableStartsAwake) {
  Layout layout;
  layout.objects = {{"red", 0.0, 45.0}, {"green", 8.0, 45.0}, {"blue", 10.05, 45.0}, {"red", -8.0, 40.0},
                    {"green", 0.0, 36.0}};
  auto twin = LoadLayoutScene(layout, "edge cases");
  twin->SetArmPose(HomePose(kinematics::PaperArm()));
  auto adr = [&](Twin* t, const std::string& name, bool dof) {
    const mjModel* m = t->model();
    const int j = m->body_jntadr[mj_name2id(m, mjOBJ_BODY, name.c_str())];
    return dof ? m->jnt_dofadr[j] : m->jnt_qposadr[j];
  };
  std::vector<std::string> names;
  for (const ObjectState& o : twin->Objects()) names.push_back(o.name);
  ASSERT_EQ(names.size(), 5u);
  const std::string lifted = names[3], moving = names[4];
  twin->data()->qpos[adr(twin.get(), lifted, false) + 2] += 0.01;  // held 1 cm above the table
  twin->data()->qvel[adr(twin.get(), moving, true)] = 1e-6;         // moving, however slowly
  twin->Step(1);
  EXPECT_EQ(twin->SleepingObjects(), 1);  // the one standing alone
  const double z_m = twin->data()->qpos[adr(twin.get(), lifted, false) + 2];
  twin->Step(20);
  EXPECT_LT(twin->data()->qpos[adr(twin.get(), lifted, false) + 2], z_m - 1e-4);  // awake: it falls

  Layout two;
  two.objects = {{"red", 0.0, 45.0}, {"blue", 8.0, 45.0}};
  auto other = LoadLayoutScene(two, "a pose that is not one");
  other->SetArmPose(HomePose(kinematics::PaperArm()));
  other->data()->qpos[adr(other.get(), other->Objects()[1].name, false)] = std::numeric_limits<double>::quiet_NaN();
  other->Step(1);  // MuJoCo resets the state after the bad pose; the settling saw it first
  EXPECT_EQ(other->SleepingObjects(), 1);
}

TEST(ReducedStepping, WhileEverythingSleepsTheArmMovesAsInTheFullModel) {
  Pair p(Paper12);
  p.Step(250);  // every object standing on the table: asleep from the first step
  ASSERT_EQ(p.reduced->SleepingObjects(), 12);
  EXPECT_EQ(p.reduced->FullSteps(), 0);
  p.ExpectSame(1e-12, "asleep");
  ArmPose swing = HomePose(kinematics::PaperArm());
  swing.q_rad += Eigen::Vector3d(0.6, -0.3, 0.4);
  swing.gripper_pitch_rad = -0.5;
  swing.finger_half_gap_m = 0.005;
  for (Twin* t : {p.reduced.get(), p.full.get()}) t->SetServoTargets(swing);
  const long before = p.reduced->ReducedSteps();
  for (int k = 0; k < 6; ++k) {
    p.Step(250);
    p.ExpectSame(1e-9, "swing, step " + std::to_string(250 * (k + 1)));
  }
  EXPECT_EQ(p.reduced->ReducedSteps() - before, 1500);  // every step without the sleepers
  EXPECT_EQ(p.full->ReducedSteps(), 0);
  EXPECT_EQ(p.reduced->WarningCount(), 0) << p.reduced->WarningSummary();
}

// Twins of one cell share their reduced models whatever their layouts: the
// models compiled for a random layout of 6 serve another random layout, of
// 36 (another object first, other places, more of them).
TEST(ReducedStepping, LayoutsOfOneCellShareTheirReducedModels) {
  const auto run = [](const Layout& layout) {
    auto twin = LoadLayoutScene(layout, "shared models");
    twin->SetArmPose(HomePose(kinematics::PaperArm()));
    twin->Step(50);
    EXPECT_EQ(twin->SleepingObjects(), static_cast<int>(layout.objects.size()));
    EXPECT_GT(twin->ReducedSteps(), 0);
    EXPECT_EQ(twin->FullSteps(), 0);
  };
  const Layout few = RandomLayout(21, kinematics::PaperArm(), {.per_color = 2});
  const Layout many = RandomLayout(22, kinematics::PaperArm(), {.per_color = 12});
  ASSERT_NE(few.objects.front().color + std::to_string(few.objects.front().x_cm),
            many.objects.front().color + std::to_string(many.objects.front().x_cm));
  run(few);
  const long compiled = ReducedStepping::ModelsCompiled();
  EXPECT_GT(compiled, 0);
  run(many);
  EXPECT_EQ(ReducedStepping::ModelsCompiled(), compiled);
}

// Three objects awake, one of them dropped
// from 2 cm: it falls, lands and sleeps as in the full model.
TEST(ReducedStepping, ProxiesStandInForTheAwakeObjects) {
  Layout layout;
  layout.objects = {{"red", 0.0, 45.0}, {"blue", 8.0, 45.0}, {"green", -8.0, 40.0}};
  Pair p([&] { return LoadLayoutScene(layout, "proxy test"); });
  p.Step(250);
  ASSERT_EQ(p.reduced->SleepingObjects(), 3);
  p.WakeAndMove([](const mjModel* m, mjData* d) {  // all three awake, the blue one 2 cm up
    d->qpos[m->jnt_qposadr[m->body_jntadr[mj_name2id(m, mjOBJ_BODY, "obj01_blue")]] + 2] += 0.02;
  });
  int most_awake_reduced = 0;
  for (int k = 0; k < 1000; ++k) {
    const long r = p.reduced->ReducedSteps();
    const int awake = 3 - p.reduced->SleepingObjects();
    p.Step(1);
    if (p.reduced->ReducedSteps() > r) most_awake_reduced = std::max(most_awake_reduced, awake);
  }
  EXPECT_EQ(most_awake_reduced, 3);  // three awake: three proxies
  p.ExpectSame(1e-7, "after the drop");
  EXPECT_EQ(p.reduced->SleepingObjects(), 3);
  EXPECT_NEAR(p.reduced->Objects()[1].p_B_cm.z(), 0.5, 0.02);  // landed on the table
  EXPECT_EQ(p.reduced->WarningCount(), 0) << p.reduced->WarningSummary();
}

// A bin's worth awake at once: twelve objects, each lifted 2 cm and
// dropped together, fall and sleep in the reduced model (twelve stand-ins,
// kMaxProxies) where the full model has them.
TEST(ReducedStepping, TwelveAwakeAreTwelveStandIns) {
  Layout layout;
  for (int i = 0; i < 12; ++i) layout.objects.push_back({"red", -10.0 + 4.0 * (i % 6), 38.0 + 6.0 * (i / 6)});
  Pair p([&] { return LoadLayoutScene(layout, "twelve awake"); });
  p.Step(250);
  ASSERT_EQ(p.reduced->SleepingObjects(), 12);
  p.WakeAndMove([](const mjModel* m, mjData* d) {  // all twelve awake and 2 cm up
    for (int j = 0; j < m->njnt; ++j) {
      if (m->jnt_type[j] == mjJNT_FREE) d->qpos[m->jnt_qposadr[j] + 2] += 0.02;
    }
  });
  const long full_before = p.reduced->FullSteps();
  int most_awake = 0;
  for (int k = 0; k < 1000; ++k) {
    most_awake = std::max(most_awake, 12 - p.reduced->SleepingObjects());
    p.Step(1);
  }
  EXPECT_EQ(most_awake, 12);
  EXPECT_EQ(p.reduced->FullSteps(), full_before);  // every step with twelve awake a reduced one
  p.ExpectSame(1e-7, "after the drop");
  EXPECT_EQ(p.reduced->SleepingObjects(), 12);
  EXPECT_EQ(p.reduced->WarningCount(), 0) << p.reduced->WarningSummary();
}

// A scene whose own bodies touch at their first pose (forty free blocks,
// not objects, standing on the table: 160 contacts) fills the little room
// a reduced model's text asks for (the compiler's test step) and the room
// a reduced model is given (RoomForContacts): it is compiled, and steps,
// with the full model's room, silently, as the full model moves it.
TEST(ReducedStepping, AScenesOwnBodiesInManyContactsStepReducedWithTheFullModelsRoom) {
  Layout layout;
  layout.objects = {{"red", 0.0, 45.0}};
  std::string xml = WithSize(SceneXml(layout), 400, 2000);
  std::string blocks;
  for (int i = 0; i < 40; ++i) {
    blocks += "<body name=\"block" + std::to_string(i) + "\" pos=\"" + std::to_string(0.30 + 0.03 * (i % 8)) + " " +
              std::to_string(0.10 + 0.03 * (i / 8)) +
              " 0.005\"><freejoint/><geom type=\"box\" size=\"0.005 0.005 0.005\"/></body>\n";
  }
  xml.insert(xml.rfind("</worldbody>"), blocks);
  testing::internal::CaptureStdout();
  Pair p([&] { return Twin::LoadText(xml, "blocks"); });
  p.Step(200);
  const std::string printed = testing::internal::GetCapturedStdout();
  EXPECT_EQ(printed.find("WARNING"), std::string::npos) << printed;
  EXPECT_EQ(p.reduced->FullSteps(), 0);
  EXPECT_GT(p.reduced->ReducedSteps(), 150);
  EXPECT_GT(p.full->data()->ncon, 150);  // the blocks' contacts, in the full model
  p.ExpectSame(1e-7, "after 200 steps");
  EXPECT_EQ(p.reduced->WarningCount(), 0) << p.reduced->WarningSummary();
}

// A model compiled from a text asking for little room and given its room
// after (GiveRoom) is, byte for byte, the one its text compiles to with that
// room in its <size>: the sizes only size the mjData made from it.
TEST(ReducedStepping, AModelGivenItsRoomAfterCompilingIsTheOneCompiledWithIt) {
  const Layout layout = RandomLayout(23, kinematics::PaperArm(), {.per_color = 2});
  const std::string xml = SceneXml(layout), small = WithSize(xml, 60, 300);
  ASSERT_NE(small, xml);
  std::string error;
  mjModel* with_room = CompileMjcfText(xml, &error);
  ASSERT_NE(with_room, nullptr) << error;
  EXPECT_EQ(error, "");
  mjModel* given_room = CompileMjcfText(small, &error);
  ASSERT_NE(given_room, nullptr) << error;
  EXPECT_EQ(error, "");
  EXPECT_LT(given_room->njmax, with_room->njmax);
  EXPECT_LT(given_room->nstack, with_room->nstack);
  GiveRoom(given_room, with_room->nconmax, with_room->njmax);
  EXPECT_EQ(given_room->nstack, with_room->nstack);
  const auto bytes = [](const mjModel* m) {
    std::vector<unsigned char> b(static_cast<std::size_t>(mj_sizeModel(m)));
    mj_saveModel(m, nullptr, b.data(), static_cast<int>(b.size()));
    return b;
  };
  EXPECT_TRUE(bytes(given_room) == bytes(with_room));
  GiveRoom(given_room, 100, std::numeric_limits<int>::max());  // no overflow: the stack at its most
  EXPECT_EQ(given_room->nstack, std::numeric_limits<int>::max());
  EXPECT_THROW(GiveRoom(given_room, -1, 100), std::invalid_argument);
  EXPECT_THROW(GiveRoom(given_room, 100, -1), std::invalid_argument);
  mj_deleteModel(with_room);
  mj_deleteModel(given_room);
}

// With piles, a sleeper an awake object may touch is a fixed stand-in in
// the reduced model: a blue cylinder dropped on a sleeping red one lands on
// it, as in the full model, and the steps while it falls and rests on it are
// reduced ones.
TEST(ReducedStepping, WithPilesASleeperHoldsUpWhatLandsOnItAsInTheFullModel) {
  Layout layout;
  layout.objects = {{"red", 0.0, 45.0}, {"blue", 8.0, 45.0}};
  Pair p([&] { return LoadLayoutScene(layout, "pile test"); });
  for (Twin* t : {p.reduced.get(), p.full.get()}) t->SetSleep({.piles = true, .step_without_sleepers = t == p.reduced.get()});
  p.Step(250);
  ASSERT_EQ(p.reduced->SleepingObjects(), 2);
  for (Twin* t : {p.reduced.get(), p.full.get()}) {
    mjData* d = t->data();
    const mjModel* m = t->model();
    const int blue_body = mj_name2id(m, mjOBJ_BODY, "obj01_blue");
    t->SetSleep({.piles = true, .step_without_sleepers = t == p.reduced.get()});  // wakes both
    const int blue = m->jnt_qposadr[m->body_jntadr[blue_body]];
    d->qpos[blue + 0] = 0.0, d->qpos[blue + 1] = 0.45, d->qpos[blue + 2] = 0.018;  // 3 mm above the red one
    mj_forward(m, d);
  }
  p.Step(150);  // the red one rests and sleeps; the blue one lands on it
  const long full_before = p.reduced->FullSteps();
  p.Step(1000);
  EXPECT_LT(p.reduced->FullSteps() - full_before, 10);  // the red one asleep under it: reduced
  p.ExpectSame(1e-5, "on the pile");  // 0.001 cm: a fixed stand-in for one a million times heavier
  const std::vector<ObjectState> o = p.reduced->Objects();
  EXPECT_NEAR(o[1].p_B_cm.z(), 1.5, 0.05);  // standing on the red one
  EXPECT_EQ(p.reduced->SleepingObjects(), 2);
  EXPECT_EQ(p.reduced->WarningCount(), 0) << p.reduced->WarningSummary();
}

// Objects the scene's own text does not hold (an included file) cannot be
// cut out: every step is the full model's, and sleeping works as ever.
TEST(ReducedStepping, ObjectsInAnIncludedFileAreSteppedFull) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "mearm_reduced_include";
  std::filesystem::create_directories(dir);
  const std::string data = std::filesystem::path(MEARM_SOURCE_DIR).string();
  const std::string rel = std::filesystem::relative(data, dir).string();
  std::ofstream(dir / "objects.xml") << "<mujoco><worldbody><body name=\"obj00_red\" pos=\"0 0.45 0.005\" "
                                        "childclass=\"cell\"><joint type=\"free\"/><geom class=\"object\" "
                                        "material=\"red\"/></body></worldbody></mujoco>\n";
  std::ofstream(dir / "scene.xml") << "<mujoco model=\"included\"><include file=\"" << rel
                                   << "/models/mearm/mearm.xml\"/><include file=\"" << rel
                                   << "/scenes/table.xml\"/><include file=\"objects.xml\"/></mujoco>\n";
  const auto twin = Twin::LoadFile((dir / "scene.xml").string());
  twin->SetArmPose(HomePose(kinematics::PaperArm()));
  twin->Step(500);
  EXPECT_EQ(twin->SleepingObjects(), 1);
  EXPECT_EQ(twin->ReducedSteps(), 0);
  EXPECT_GT(twin->FullSteps(), 250);
  std::filesystem::remove_all(dir);
}

// A scene text that hides a body tag in comments (so an object's element,
// read naively, swallows the others): no reduced stepping, no error, and the
// objects sleep as ever. An adversary's find.
TEST(ReducedStepping, BodyTagsInCommentsLeaveTheFullModel) {
  std::string xml = SceneXml(ParseLayoutJson(R"({"objects": [{"color": "red", "x_cm": 0, "y_cm": 45},
      {"color": "blue", "x_cm": 8, "y_cm": 45}]})", "comments.json"));
  xml.insert(xml.find("<body name=\"obj00_red\""), "<!-- <body name=\"obj00_red\"> -->\n");
  xml.insert(xml.rfind("</worldbody>"), "<!-- </body> -->\n");
  const auto twin = Twin::LoadText(xml, "comments.xml");
  twin->SetArmPose(HomePose(kinematics::PaperArm()));
  ASSERT_NO_THROW(twin->Step(500));
  EXPECT_EQ(twin->SleepingObjects(), 2);
  EXPECT_EQ(twin->ReducedSteps(), 0);
  EXPECT_EQ(twin->WarningCount(), 0) << twin->WarningSummary();
}

TEST(ReducedStepping, FilePathsAreMadeAbsolute) {
  EXPECT_EQ(AbsoluteFilePaths("<include file=\"../a/b.xml\"/> <mesh file=\"/abs/m.stl\"/>", "/x/y"),
            "<include file=\"/x/a/b.xml\"/> <mesh file=\"/abs/m.stl\"/>");
}

}  // namespace
}  // namespace mearm::sim
