// Sleeping of resting objects: who sleeps, how still, and who wakes them.
#include <algorithm>

#include <gtest/gtest.h>

#include "kinematics/analytic_ik.h"
#include "kinematics/arm_model.h"
#include "sim/scene.h"
#include "sim/sim_backend.h"
#include "sim/twin.h"

namespace mearm::sim {
namespace {

using kinematics::DegToRad;

TEST(ObjectSleep, RestingObjectsSleepAndHoldExactlyStill) {
  const auto twin = Twin::LoadFile(ResolveScenePath("paper12"));
  twin->SetArmPose(HomePose(kinematics::PaperArm()));
  EXPECT_EQ(twin->SleepingObjects(), 0);
  twin->Step(250);  // 0.5 s: they settle in a few steps, then rest 0.2 s
  EXPECT_EQ(twin->SleepingObjects(), 12);
  EXPECT_EQ(twin->IdleStride(), 2);  // only the arm moves: two steps may be taken as one
  const std::vector<ObjectState> before = twin->Objects();
  twin->Step(1000);
  const std::vector<ObjectState> after = twin->Objects();
  for (std::size_t i = 0; i < before.size(); ++i) {
    EXPECT_EQ(before[i].p_B_cm, after[i].p_B_cm) << before[i].name;
    EXPECT_NEAR(after[i].p_B_cm.z(), 0.5, 0.02) << after[i].name;  // standing on the table
  }
  EXPECT_EQ(twin->WarningCount(), 0) << twin->WarningSummary();
}

// Sleeping without the double step: every object still sleeps, every step is
// the base one (the like-for-like peer of the trial benchmark).
TEST(ObjectSleep, MergingIdleStepsCanBeTurnedOff) {
  const auto twin = Twin::LoadFile(ResolveScenePath("paper12"));
  twin->SetArmPose(HomePose(kinematics::PaperArm()));
  twin->SetSleep({.merge_idle_steps = false});
  twin->Step(250);
  EXPECT_EQ(twin->SleepingObjects(), 12);
  EXPECT_EQ(twin->IdleStride(), 1);
  const double t0 = twin->time_s();
  twin->Step(2);
  EXPECT_NEAR(twin->time_s() - t0, 2 * twin->model()->opt.timestep, 1e-12);
}

TEST(ObjectSleep, OffKeepsEveryObjectInTheSolver) {
  const auto twin = Twin::LoadFile(ResolveScenePath("paper12"));
  twin->SetArmPose(HomePose(kinematics::PaperArm()));
  twin->SetSleep({.enabled = false});
  twin->Step(500);
  EXPECT_EQ(twin->SleepingObjects(), 0);
  EXPECT_EQ(twin->IdleStride(), 1);
  EXPECT_GT(twin->data()->ncon, 12);  // every object on the table has its contacts
}

// Two objects side by side, each trembling in place (its tilt chattering
// ±4 mrad a step, as cylinders leaning in a pile do: 2 rad/s, far above the
// rest speeds): trembling for jitter_time_s is rest, and a trembler does not
// keep its neighbour awake, so both sleep (before, each kept the other awake
// for ever: a 36-object table's bins stayed awake for 100 s).
TEST(ObjectSleep, TremblersSideBySideSleep) {
  Layout layout;
  layout.objects = {{"red", 0.0, 45.0}, {"blue", 2.4, 45.0}};  // bounding spheres 1.6 mm apart
  const auto twin = LoadLayoutScene(layout, "two tremblers");
  twin->SetArmPose(HomePose(kinematics::PaperArm()));
  twin->Step(1);
  ASSERT_EQ(twin->SleepingObjects(), 2);  // standing still on the table: asleep from the start
  twin->SetSleep({});                     // wakes both
  const mjModel* m = twin->model();
  double slept_s = -1;
  for (int k = 0; k < 1000 && slept_s < 0; ++k) {
    for (const ObjectState& o : twin->Objects()) {
      twin->data()->qvel[m->jnt_dofadr[m->body_jntadr[o.body_id]] + 3] = k % 2 ? 2.0 : -2.0;
    }
    twin->Step(1);
    if (twin->SleepingObjects() == 2) slept_s = twin->time_s() - 0.002;
  }
  const SleepOptions rules;
  EXPECT_GE(slept_s, rules.jitter_time_s);
  EXPECT_LT(slept_s, rules.jitter_time_s + 0.05);
}

// The group rule (piles off): whole groups sleep and wake.
TEST(ObjectSleep, ADroppedObjectWakesTheOneBelowAndComesToRestOnIt) {
  Layout layout;
  layout.objects = {{"red", 0.0, 45.0}, {"blue", 8.0, 45.0}};
  const auto twin = LoadLayoutScene(layout, "drop test");
  twin->SetArmPose(HomePose(kinematics::PaperArm()));
  twin->SetSleep({.piles = false});
  twin->Step(250);
  ASSERT_EQ(twin->SleepingObjects(), 2);
  // Hold the blue one 1 cm above the red one and let it fall.
  mjData* d = twin->data();
  const mjModel* m = twin->model();
  const int blue = m->jnt_qposadr[m->body_jntadr[mj_name2id(m, mjOBJ_BODY, "obj01_blue")]];
  twin->SetSleep({.piles = false});  // wake both; the blue one is moved while awake
  d->qpos[blue + 0] = 0.002, d->qpos[blue + 1] = 0.45, d->qpos[blue + 2] = 0.025;
  mj_forward(m, d);
  int min_asleep = 2;
  for (int k = 0; k < 1250; ++k) {  // the red one wakes as the blue one comes near, and holds it up
    twin->Step();
    min_asleep = std::min(min_asleep, twin->SleepingObjects());
  }
  EXPECT_EQ(min_asleep, 0);
  const std::vector<ObjectState> o = twin->Objects();
  EXPECT_NEAR(o[0].p_B_cm.z(), 0.5, 0.05);
  // On top of the red one, leaning on it, or beside it: never through it.
  const double apart_cm = (o[1].p_B_cm.head<2>() - o[0].p_B_cm.head<2>()).norm();
  EXPECT_TRUE(o[1].p_B_cm.z() > 1.2 || apart_cm > 1.9) << "z " << o[1].p_B_cm.z() << " apart " << apart_cm;
  EXPECT_EQ(twin->SleepingObjects(), 2);  // and both went back to sleep together
  EXPECT_EQ(twin->WarningCount(), 0) << twin->WarningSummary();
}

// With piles: a blue cylinder dropped onto a sleeping red one wakes it as it
// comes near, comes to rest on it or beside it, never through it, and both
// sleep again; a sleeper is a million times heavier, and its mass and
// contacts are the model's own once awake or back on the default rules.
TEST(ObjectSleep, WithPilesADroppedObjectRestsOnTheOneBelowAndBothSleep) {
  Layout layout;
  layout.objects = {{"red", 0.0, 45.0}, {"blue", 8.0, 45.0}};
  const auto twin = LoadLayoutScene(layout, "pile test");
  twin->SetArmPose(HomePose(kinematics::PaperArm()));
  twin->SetSleep({.piles = false});  // the model's own contacts
  const mjModel* m = twin->model();
  const int red_body = mj_name2id(m, mjOBJ_BODY, "obj00_red");
  const int red_geom = m->body_geomadr[red_body];
  const double mass = m->body_mass[red_body], world_mass = m->body_subtreemass[0];
  const int conaffinity = m->geom_conaffinity[red_geom];
  twin->SetSleep({.piles = true});
  twin->Step(250);
  ASSERT_EQ(twin->SleepingObjects(), 2);
  EXPECT_DOUBLE_EQ(m->body_mass[red_body], mass * 1e6);  // asleep: a million times heavier,
  EXPECT_DOUBLE_EQ(m->body_subtreemass[red_body], mass * 1e6);  // and so its subtree (its centre's divisor)
  mjData* d = twin->data();
  const int blue = m->jnt_qposadr[m->body_jntadr[mj_name2id(m, mjOBJ_BODY, "obj01_blue")]];
  twin->SetSleep({.piles = true});  // wake both; the blue one is moved while awake
  EXPECT_DOUBLE_EQ(m->body_mass[red_body], mass);
  d->qpos[blue + 0] = 0.002, d->qpos[blue + 1] = 0.45, d->qpos[blue + 2] = 0.025;
  mj_forward(m, d);
  int min_asleep = 2;
  for (int k = 0; k < 1500; ++k) {
    twin->Step();
    min_asleep = std::min(min_asleep, twin->SleepingObjects());
  }
  EXPECT_EQ(min_asleep, 0);  // the red one woke as the blue one came near, moving
  const std::vector<ObjectState> o = twin->Objects();
  EXPECT_NEAR(o[0].p_B_cm.z(), 0.5, 0.05);
  const double apart_cm = (o[1].p_B_cm.head<2>() - o[0].p_B_cm.head<2>()).norm();
  EXPECT_TRUE(o[1].p_B_cm.z() > 1.2 || apart_cm > 1.9) << "z " << o[1].p_B_cm.z() << " apart " << apart_cm;
  EXPECT_EQ(twin->SleepingObjects(), 2);
  EXPECT_EQ(twin->WarningCount(), 0) << twin->WarningSummary();
  // Back to the group rule: the model's own contacts and mass, whatever slept.
  twin->SetSleep({.piles = false});
  EXPECT_EQ(m->geom_conaffinity[red_geom], conaffinity);
  EXPECT_DOUBLE_EQ(m->body_mass[red_body], mass);
  EXPECT_EQ(m->body_subtreemass[0], world_mass);  // exactly the model's again
}

// The pick of the grasp tests, through the sim backend and its servo model:
// the fingers close on a sleeping cylinder, it lifts, and stays in the
// gripper while the base swings at the controller's top speed.
TEST(Grasp, AHeldObjectStaysInTheGripperThroughTheControllersFastestCarry) {
  Layout layout;
  layout.objects = {{"green", 0.0, 45.0}, {"red", 6.0, 40.0}};
  const auto twin = LoadLayoutScene(layout, "carry test");
  const kinematics::ArmModel arm = kinematics::PaperArm();
  const Eigen::Vector3d q_pick =
      kinematics::SolveAnalytic(arm, {0.0, 45.0, 12.73}, arm.initial_q_rad, kinematics::IkOptions{}).q_rad;
  const Eigen::Vector3d q_lift =
      kinematics::SolveAnalytic(arm, {0.0, 45.0, 20.0}, q_pick, kinematics::IkOptions{}).q_rad;
  auto deg = [](const Eigen::Vector3d& q, double pitch, double gripper) {
    return backend::ServoDegrees{kinematics::RadToDeg(q[0]), kinematics::RadToDeg(q[1]), kinematics::RadToDeg(q[2]),
                                 pitch, gripper};
  };
  ArmPose up = HomePose(arm);
  up.q_rad = q_pick;
  twin->SetArmPose(up);
  SimBackend b(twin.get(), NominalServos(arm));
  b.Connect();
  b.Arm(deg(q_pick, 30, 60));
  b.Wait(0.5);
  ASSERT_EQ(twin->SleepingObjects(), 2);
  b.Send(deg(q_pick, -60, 60));  // lower the gripper arm onto the sleeping cylinder
  b.Wait(0.5);
  EXPECT_EQ(twin->SleepingObjects(), 1);  // the pads woke it; the other one sleeps on
  b.Send(deg(q_pick, -60, 0));
  b.Wait(0.5);
  b.Send(deg(q_pick, 30, 0));
  b.Wait(0.5);
  b.Send(deg(q_lift, 30, 0));
  b.Wait(1.0);
  ASSERT_GT(twin->Objects()[0].p_B_cm.z(), 3.0);
  double min_z_cm = 1e9, max_off_cm = 0;
  b.SetStepHook([&](const Twin& t) {
    const Eigen::Vector3d p = t.Objects()[0].p_B_cm;
    min_z_cm = std::min(min_z_cm, p.z());
    max_off_cm = std::max(max_off_cm, (p - t.SitePositionCm("grip")).norm());
  });
  // The controller's fastest carry: the base 10° per 72 ms control period
  // (max_joint_step_deg, 139°/s), over the widest swing a sort needs: to the
  // bins' side (125°), across to the right edge of the workspace (60°) and back.
  double base_deg = kinematics::RadToDeg(q_lift[0]);
  for (double goal_deg : {125.0, 60.0, 90.0}) {
    while (std::abs(goal_deg - base_deg) > 1e-9) {
      base_deg += std::clamp(goal_deg - base_deg, -10.0, 10.0);
      Eigen::Vector3d q = q_lift;
      q[0] = DegToRad(base_deg);
      b.Send(deg(q, 30, 0));
      b.Wait(0.072);
    }
  }
  b.Wait(0.5);
  EXPECT_GT(min_z_cm, 3.0);     // never dropped
  EXPECT_LT(max_off_cm, 1.5);   // never slid out from between the pads (held 0.95 cm from G)
  EXPECT_NEAR(kinematics::RadToDeg(twin->ArmJointsRad()[0]), 90.0, 1.0);
  EXPECT_EQ(twin->WarningCount(), 0) << twin->WarningSummary();
}

}  // namespace
}  // namespace mearm::sim
