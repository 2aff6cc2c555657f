// Panel scripts: what they say, every mistake named by file and line, and
// the player's triggers (never the wall clock).
#include <gtest/gtest.h>

#include "panel/script.h"

namespace mearm::panel {
namespace {

std::string ErrorOf(const std::string& text) {
  try {
    ParseScript(text, "s.txt");
  } catch (const ScriptError& e) {
    return e.what();
  }
  return "";
}

TEST(Script, StepsTriggersAndActionsAreRead) {
  const Script s = ParseScript(
      "# a comment\n"
      "start: click Connect\n"
      "connected: click Start   # trailing comment\n"
      "after route 3: click Pause; screenshot paused_a\n"
      "after 50 frames: click Resume\n"
      "at sim 12.5: click camera 320 240; key space\n"
      "after route 4: click object blue\n"
      "end: quit\n",
      "s.txt");
  ASSERT_EQ(s.steps.size(), 7u);
  EXPECT_EQ(s.steps[0].trigger.kind, Trigger::Kind::kStart);
  EXPECT_EQ(s.steps[0].actions[0].text, "Connect");
  EXPECT_EQ(s.steps[2].trigger.kind, Trigger::Kind::kAfterRoute);
  EXPECT_EQ(s.steps[2].trigger.count, 3);
  ASSERT_EQ(s.steps[2].actions.size(), 2u);
  EXPECT_EQ(s.steps[2].actions[1].kind, Action::Kind::kScreenshot);
  EXPECT_EQ(s.steps[3].trigger.count, 50);
  EXPECT_EQ(s.steps[4].trigger.sim_s, 12.5);
  EXPECT_EQ(s.steps[4].actions[0].kind, Action::Kind::kClickCamera);
  EXPECT_EQ(s.steps[4].actions[0].u_px, 320);
  EXPECT_EQ(s.steps[4].actions[1].kind, Action::Kind::kKeySpace);
  EXPECT_EQ(s.steps[5].actions[0].kind, Action::Kind::kClickObject);
  EXPECT_EQ(s.steps[2].line, 4);
  // The steps that hold the trial set its breakpoints; those that pause keep it held.
  EXPECT_EQ(s.Breakpoints(), (std::vector<std::string>{"break route 3", "break sim 12.5", "break route 4"}));
  EXPECT_FALSE(s.steps[2].resumes_after());  // clicks Pause
  EXPECT_FALSE(s.steps[4].resumes_after());  // space is ESTOP
  EXPECT_TRUE(s.steps[5].resumes_after());
  EXPECT_FALSE(s.steps[1].resumes_after());  // held nothing
}

TEST(Script, EveryMistakeIsNamedByFileAndLine) {
  EXPECT_EQ(ErrorOf(""), "script s.txt: no steps (TRIGGER: ACTION, one a line)");
  EXPECT_EQ(ErrorOf("\n\nclick Start\n"), "script s.txt:3: 'click Start' has no ':' (TRIGGER: ACTION; ACTION)");
  EXPECT_EQ(ErrorOf("after 2 seconds: click Start"),
            "script s.txt:1: 'after 2 seconds' is not a trigger (start, connected, after route N, at sim T, after N "
            "frames, after notice N, end; never wall time)");
  EXPECT_EQ(ErrorOf("after notice 0: quit"), "script s.txt:1: after notice '0': a notice number from 1");
  EXPECT_EQ(ErrorOf("after route 0: quit"), "script s.txt:1: after route '0': a route number from 1");
  EXPECT_EQ(ErrorOf("after route 2.5: quit"), "script s.txt:1: after route '2.5': a route number from 1");
  EXPECT_EQ(ErrorOf("after -1 frames: quit"), "script s.txt:1: after '-1' frames: a whole number of UI frames from 0");
  EXPECT_EQ(ErrorOf("at sim nan: quit"), "script s.txt:1: at sim 'nan': simulated seconds, 0 or more");
  EXPECT_EQ(ErrorOf("at sim inf: quit"), "script s.txt:1: at sim 'inf': simulated seconds, 0 or more");
  EXPECT_EQ(ErrorOf("at sim -3: quit"), "script s.txt:1: at sim '-3': simulated seconds, 0 or more");
  const std::string actions = "(click LABEL, click camera U V, click object COLOR, key space, set jog_deg|jog_cm|servo "
                              "VALUE, screenshot NAME, quit)";
  EXPECT_EQ(ErrorOf("start:"), "script s.txt:1: no action after ':' " + actions);
  EXPECT_EQ(ErrorOf("start: dance"), "script s.txt:1: 'dance' is not an action " + actions);
  EXPECT_EQ(ErrorOf("start: set jog_deg lots"),
            "script s.txt:1: set 'jog_deg lots': jog_deg DEG, jog_cm CM (numbers within +-1000) or servo base|shoulder|elbow|"
            "gripper_pitch|gripper");
  EXPECT_EQ(ErrorOf("start: set jog_deg 1e40").rfind("script s.txt:1: set 'jog_deg 1e40'", 0), 0u);  // past a float
  EXPECT_EQ(ErrorOf("start: set servo wrist").rfind("script s.txt:1: set 'servo wrist'", 0), 0u);
  EXPECT_EQ(ErrorOf("start: screenshot ../../etc/x"),
            "script s.txt:1: screenshot '../../etc/x': a name of letters, digits, _ and - (the file NAME.png)");
  EXPECT_EQ(ErrorOf("start: click camera -1 5"), "script s.txt:1: click camera '-1 5': a frame pixel U V, from 0");
  EXPECT_EQ(ErrorOf(std::string("start: quit\n\0x", 14)), "script s.txt:2: a NUL byte: not a text file");
  EXPECT_NE(std::string(ErrorOf("after route 99999999999: quit")).find("a route number"), std::string::npos);
}

TEST(Script, AFileThatIsNotThereOrNotAScriptIsNamed) {
  try {
    LoadScript("/nonexistent/s.txt");
    FAIL();
  } catch (const ScriptError& e) {
    EXPECT_STREQ(e.what(), "script /nonexistent/s.txt: cannot be read (give a text file of steps)");
  }
  EXPECT_THROW(LoadScript("/"), ScriptError);
}

TEST(ScriptPlayer, StepsFireInOrderOnTheTrialsEventsNotTheClock) {
  ScriptPlayer p(ParseScript("start: click Connect\nconnected: click Start\nafter route 2: click Pause\n"
                             "after 10 frames: click Resume\nend: quit\n",
                             "s.txt"));
  ScriptWorld w;
  w.frame = 1;
  EXPECT_EQ(p.Due(w), nullptr);  // the widgets not laid out yet
  w.frame = 2;
  ASSERT_NE(p.Due(w), nullptr);
  EXPECT_EQ(p.Due(w), nullptr);  // "connected" has not come
  w.connected = true;
  ASSERT_NE(p.Due(w), nullptr);
  w.held = {"route 2"};
  EXPECT_EQ(p.Due(w), nullptr);  // the breakpoint reached, the trial not yet holding
  w.trial_paused = true;
  w.frame = 40;
  ASSERT_NE(p.Due(w), nullptr);
  w.frame = 49;
  EXPECT_EQ(p.Due(w), nullptr);
  w.frame = 50;
  ASSERT_NE(p.Due(w), nullptr);
  EXPECT_FALSE(p.Stuck(w));
  w.ended = true;
  ASSERT_NE(p.Due(w), nullptr);
  EXPECT_TRUE(p.done());
}

TEST(ScriptPlayer, AStepTheEndedTrialCanNoLongerReachIsStuck) {
  ScriptPlayer p(ParseScript("start: click Connect\nafter route 9: quit\n", "s.txt"));
  ScriptWorld w;
  w.frame = 2;
  ASSERT_NE(p.Due(w), nullptr);
  w.held = {"route 3"};
  EXPECT_FALSE(p.Stuck(w));
  w.ended = true;
  EXPECT_TRUE(p.Stuck(w));
  EXPECT_EQ(p.waiting()->line, 2);
}

TEST(ScriptPlayer, NoticeTriggersCountTheTrialsNotices) {
  ScriptPlayer p(ParseScript("after notice 2: quit\n", "s.txt"));
  ScriptWorld w;
  w.notices = 1;
  EXPECT_EQ(p.Due(w), nullptr);
  w.ended = true;
  EXPECT_TRUE(p.Stuck(w));
  w.notices = 2;
  EXPECT_FALSE(p.Stuck(w));
  EXPECT_NE(p.Due(w), nullptr);
}

TEST(ScriptPlayer, SimTimeTriggersMatchTheBreakpointTheTrialReached) {
  ScriptPlayer p(ParseScript("at sim 0.1: quit\n", "s.txt"));
  ScriptWorld w;
  w.trial_paused = true;
  w.held = {"sim 0.2"};
  EXPECT_EQ(p.Due(w), nullptr);
  w.held = {"sim 0.10000000000000001"};  // %.17g of 0.1
  EXPECT_NE(p.Due(w), nullptr);
}

}  // namespace
}  // namespace mearm::panel
