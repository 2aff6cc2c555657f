#pragma once
/// @file
/// A panel script: clicks and keys played into the window, each step keyed
/// to a trial event or to simulated time, never to the wall clock, so a
/// scripted run is the same run every time (tests, machines without a
/// display under Xvfb). One step a line, `#` starts a comment:
///
///     start: click Connect              # when the window is up
///     connected: click Start            # the trial is loaded, armed, held
///     after route 3: click Pause; screenshot paused
///     after 50 frames: screenshot still; click Resume
///     after route 5: click ESTOP
///     end: screenshot final
///
/// Triggers: start | connected | after route N (route N has ended) |
/// at sim T (simulated seconds) | after N frames (UI frames since the last
/// step played) | after notice N (the trial's Nth notice: a jog done or
/// refused, a chosen object) | end (the trial is over). "after route" and "at sim" hold the
/// trial there (a breakpoint in it) until the step has played; the trial
/// goes on afterwards unless the step clicked Pause.
/// Actions: click LABEL (a button as labelled) | click camera U V (a frame
/// pixel) | click object COLOR (the first detection of that colour in the
/// frame shown) | key space | set jog_deg D | set jog_cm C | set servo NAME
/// (the jog fields, as typed) | screenshot NAME | quit.

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace mearm::panel {

/// A script that cannot be played: FILE:LINE: what and the fix.
class ScriptError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct Trigger {
  enum class Kind { kStart, kConnected, kAfterRoute, kAtSim, kAfterFrames, kAfterNotice, kEnd };
  Kind kind = Kind::kStart;
  int count = 0;       ///< kAfterRoute: the route; kAfterFrames: the frames; kAfterNotice: the notices
  double sim_s = 0.0;  ///< kAtSim
  bool holds_trial() const { return kind == Kind::kAfterRoute || kind == Kind::kAtSim; }
};

struct Action {
  enum class Kind { kClick, kClickCamera, kClickObject, kKeySpace, kSet, kScreenshot, kQuit };
  Kind kind = Kind::kClick;
  std::string text;  ///< kClick: the label; kClickObject: the colour; kScreenshot: the name; kSet: the field
  std::string value;  ///< kSet: what is typed into it
  double u_px = 0.0, v_px = 0.0;
};

struct Step {
  int line = 0;
  std::string source;  ///< the line as written
  Trigger trigger;
  std::vector<Action> actions;
  /// The trial goes on after a step that held it, unless the step paused it.
  bool resumes_after() const;
};

struct Script {
  std::string path;
  std::vector<Step> steps;
  /// The commands that set the trial's breakpoints (sent once it is loaded).
  std::vector<std::string> Breakpoints() const;
};

/// Reads and checks a script; throws ScriptError naming the file and line.
Script LoadScript(const std::string& path);
Script ParseScript(const std::string& text, const std::string& path);

/// What the UI knows at a frame, for the triggers.
struct ScriptWorld {
  int frame = 0;                  ///< UI frames drawn
  bool connected = false;         ///< the trial's start event has come
  bool trial_paused = false;      ///< the trial says it holds
  bool ended = false;             ///< the trial's end event has come, or its process is gone
  double sim_s = 0.0;
  int notices = 0;                ///< the trial's notices so far
  std::vector<std::string> held;  ///< breakpoints the trial reached ("route 3", "sim 12.000000")
};

/// Plays a script's steps in order.
class ScriptPlayer {
 public:
  explicit ScriptPlayer(Script script) : script_(std::move(script)) {}
  /// The next step, once its trigger holds in `world`; each step once.
  const Step* Due(const ScriptWorld& world);
  /// The step Due gave has played (its clicks and screenshots): "after N
  /// frames" counts from here.
  void Played(int frame) { last_fired_frame_ = frame; }
  bool done() const { return next_ >= script_.steps.size(); }
  /// The step waited for, for a message when it never comes.
  const Step* waiting() const { return done() ? nullptr : &script_.steps[next_]; }
  /// True when the waited-for step can no longer fire (the trial ended before it).
  bool Stuck(const ScriptWorld& world) const;
  const Script& script() const { return script_; }

 private:
  bool Holds(const Trigger& t, const ScriptWorld& w) const;
  Script script_;
  std::size_t next_ = 0;
  int last_fired_frame_ = 0;
};

}  // namespace mearm::panel
