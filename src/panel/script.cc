#include "panel/script.h"

#include <algorithm>
#include <charconv>
#include <iterator>
#include <cmath>
#include <fstream>
#include <sstream>

#include "stream/wire.h"

namespace mearm::panel {

namespace {

constexpr const char* kTriggers = "start, connected, after route N, at sim T, after N frames, after notice N, end";
constexpr const char* kActions =
    "click LABEL, click camera U V, click object COLOR, key space, set jog_deg|jog_cm|servo VALUE, screenshot NAME, "
    "quit";

std::string Trim(const std::string& s) {
  const std::size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t\r") - a + 1);
}

std::optional<double> Number(const std::string& w) {
  double v = 0.0;
  const auto [end, ec] = std::from_chars(w.data(), w.data() + w.size(), v);
  if (ec != std::errc() || end != w.data() + w.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::optional<int> Count(const std::string& w, int lo, int hi) {
  const std::optional<double> v = Number(w);
  if (!v || *v != std::floor(*v) || *v < lo || *v > hi) return std::nullopt;
  return static_cast<int>(*v);
}

struct Where {
  const std::string& path;
  int line;
  [[noreturn]] void Fail(const std::string& what) const {
    throw ScriptError("script " + path + ":" + std::to_string(line) + ": " + what);
  }
};

Trigger ParseTrigger(const std::string& text, const Where& at) {
  const std::vector<std::string> w = stream::SplitWords(text);
  Trigger t;
  using K = Trigger::Kind;
  if (w.size() == 1 && w[0] == "start") return t;
  if (w.size() == 1 && w[0] == "connected") return t.kind = K::kConnected, t;
  if (w.size() == 1 && w[0] == "end") return t.kind = K::kEnd, t;
  if (w.size() == 3 && w[0] == "after" && w[1] == "route") {
    const std::optional<int> n = Count(w[2], 1, 100000);
    if (!n) at.Fail("after route '" + w[2] + "': a route number from 1");
    t.kind = K::kAfterRoute, t.count = *n;
    return t;
  }
  if (w.size() == 3 && w[0] == "after" && w[1] == "notice") {
    const std::optional<int> n = Count(w[2], 1, 1000000);
    if (!n) at.Fail("after notice '" + w[2] + "': a notice number from 1");
    t.kind = K::kAfterNotice, t.count = *n;
    return t;
  }
  if (w.size() == 3 && w[0] == "after" && w[2] == "frames") {
    const std::optional<int> n = Count(w[1], 0, 10000000);
    if (!n) at.Fail("after '" + w[1] + "' frames: a whole number of UI frames from 0");
    t.kind = K::kAfterFrames, t.count = *n;
    return t;
  }
  if (w.size() == 3 && w[0] == "at" && w[1] == "sim") {
    const std::optional<double> s = Number(w[2]);
    if (!s || *s < 0.0) at.Fail("at sim '" + w[2] + "': simulated seconds, 0 or more");
    t.kind = K::kAtSim, t.sim_s = *s;
    return t;
  }
  at.Fail("'" + text + "' is not a trigger (" + kTriggers + "; never wall time)");
}

bool IsName(const std::string& s) {
  if (s.empty() || s.size() > 64) return false;
  for (char c : s) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-') return false;
  }
  return true;
}

Action ParseAction(const std::string& text, const Where& at) {
  const std::vector<std::string> w = stream::SplitWords(text);
  Action a;
  using K = Action::Kind;
  if (w.size() == 4 && w[0] == "click" && w[1] == "camera") {
    const std::optional<double> u = Number(w[2]), v = Number(w[3]);
    if (!u || !v || *u < 0 || *v < 0) at.Fail("click camera '" + w[2] + " " + w[3] + "': a frame pixel U V, from 0");
    a.kind = K::kClickCamera, a.u_px = *u, a.v_px = *v;
    return a;
  }
  if (w.size() == 3 && w[0] == "click" && w[1] == "object") return a.kind = K::kClickObject, a.text = w[2], a;
  if (w.size() >= 2 && w[0] == "click") {
    a.text = Trim(text.substr(text.find("click") + 5));
    return a;
  }
  if (w.size() == 2 && w[0] == "key" && w[1] == "space") return a.kind = K::kKeySpace, a;
  if (w.size() == 2 && w[0] == "screenshot") {
    if (!IsName(w[1])) at.Fail("screenshot '" + w[1] + "': a name of letters, digits, _ and - (the file NAME.png)");
    a.kind = K::kScreenshot, a.text = w[1];
    return a;
  }
  if (w.size() == 1 && w[0] == "quit") return a.kind = K::kQuit, a;
  if (w.size() == 3 && w[0] == "set") {
    static const char* const kServos[] = {"base", "shoulder", "elbow", "gripper_pitch", "gripper"};
    const bool servo = w[1] == "servo" && std::find(std::begin(kServos), std::end(kServos), w[2]) != std::end(kServos);
    const std::optional<double> v = Number(w[2]);  // a float the jog field can hold: within ±1000
    const bool number = (w[1] == "jog_deg" || w[1] == "jog_cm") && v && std::abs(*v) <= 1000.0;
    if (!servo && !number) {
      at.Fail("set '" + w[1] + " " + w[2] + "': jog_deg DEG, jog_cm CM (numbers within +-1000) or servo base|shoulder|elbow|"
              "gripper_pitch|gripper");
    }
    a.kind = K::kSet, a.text = w[1], a.value = w[2];
    return a;
  }
  at.Fail("'" + text + "' is not an action (" + kActions + ")");
}

bool HeldAt(const Trigger& t, const std::vector<std::string>& held) {
  for (const std::string& h : held) {
    const std::vector<std::string> w = stream::SplitWords(h);
    if (w.size() != 2) continue;
    const std::optional<double> x = Number(w[1]);
    if (!x) continue;
    if (t.kind == Trigger::Kind::kAfterRoute && w[0] == "route" && *x == t.count) return true;
    if (t.kind == Trigger::Kind::kAtSim && w[0] == "sim" && *x == t.sim_s) return true;
  }
  return false;
}

}  // namespace

bool Step::resumes_after() const {
  if (!trigger.holds_trial()) return false;
  for (const Action& a : actions) {
    if (a.kind == Action::Kind::kClick && (a.text == "Pause" || a.text == "ESTOP" || a.text == "Stop")) return false;
    if (a.kind == Action::Kind::kKeySpace || a.kind == Action::Kind::kQuit) return false;
  }
  return true;
}

std::vector<std::string> Script::Breakpoints() const {
  std::vector<std::string> commands;
  for (const Step& s : steps) {
    char line[64];
    if (s.trigger.kind == Trigger::Kind::kAfterRoute) {
      std::snprintf(line, sizeof line, "break route %d", s.trigger.count);
      commands.emplace_back(line);
    } else if (s.trigger.kind == Trigger::Kind::kAtSim) {
      std::snprintf(line, sizeof line, "break sim %.17g", s.trigger.sim_s);
      commands.emplace_back(line);
    }
  }
  return commands;
}

Script ParseScript(const std::string& text, const std::string& path) {
  Script script;
  script.path = path;
  std::istringstream in(text);
  std::string raw;
  int line = 0;
  while (std::getline(in, raw)) {
    ++line;
    if (raw.find('\0') != std::string::npos) Where{path, line}.Fail("a NUL byte: not a text file");
    const std::string body = Trim(raw.substr(0, raw.find('#')));
    if (body.empty()) continue;
    const Where at{path, line};
    const std::size_t colon = body.find(':');
    if (colon == std::string::npos) at.Fail("'" + body + "' has no ':' (TRIGGER: ACTION; ACTION)");
    Step step;
    step.line = line;
    step.source = body;
    step.trigger = ParseTrigger(Trim(body.substr(0, colon)), at);
    std::string rest = body.substr(colon + 1);
    std::size_t from = 0;
    while (from <= rest.size()) {
      const std::size_t semi = std::min(rest.find(';', from), rest.size());
      const std::string action = Trim(rest.substr(from, semi - from));
      if (!action.empty()) step.actions.push_back(ParseAction(action, at));
      from = semi + 1;
    }
    if (step.actions.empty()) at.Fail("no action after ':' (" + std::string(kActions) + ")");
    script.steps.push_back(std::move(step));
  }
  if (script.steps.empty()) throw ScriptError("script " + path + ": no steps (TRIGGER: ACTION, one a line)");
  return script;
}

Script LoadScript(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw ScriptError("script " + path + ": cannot be read (give a text file of steps)");
  std::ostringstream text;
  text << f.rdbuf();
  if (text.str().size() > (1u << 20)) throw ScriptError("script " + path + ": larger than 1 MiB (not a script)");
  return ParseScript(text.str(), path);
}

bool ScriptPlayer::Holds(const Trigger& t, const ScriptWorld& w) const {
  using K = Trigger::Kind;
  switch (t.kind) {
    case K::kStart: return w.frame >= 2;  // the widgets have been laid out once
    case K::kConnected: return w.connected;
    case K::kAfterFrames: return w.frame >= last_fired_frame_ + t.count;
    case K::kAfterNotice: return w.notices >= t.count;
    case K::kEnd: return w.ended;
    case K::kAfterRoute:
    case K::kAtSim: return HeldAt(t, w.held) && (w.trial_paused || w.ended);
  }
  return false;
}

const Step* ScriptPlayer::Due(const ScriptWorld& world) {
  if (done() || !Holds(script_.steps[next_].trigger, world)) return nullptr;
  last_fired_frame_ = world.frame;
  return &script_.steps[next_++];
}

bool ScriptPlayer::Stuck(const ScriptWorld& world) const {
  if (done() || !world.ended) return false;
  const Trigger& t = script_.steps[next_].trigger;
  if (t.kind == Trigger::Kind::kAfterNotice) return world.notices < t.count;
  return t.kind == Trigger::Kind::kConnected ? !world.connected : t.holds_trial() && !HeldAt(t, world.held);
}

}  // namespace mearm::panel
