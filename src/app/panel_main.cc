// mearm-panel: the paper's control panel (its Figure 6). One window: the
// camera frame with its detections, the twin in 3D, the end effector and its
// error, the routes, and Connect, Start, Pause, Stop and ESTOP for every
// backend. The trial is `mearm sort` in a child process serving its events
// (panel/trial_process.h): this process draws, it never computes a trial.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include "core/json.h"
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "app/panel_views.h"
#include "io/atomic_file.h"
#include "io/output_dir.h"
#include "media/codecs.h"
#include "panel/panel_model.h"
#include "panel/script.h"
#include "panel/trial_process.h"

namespace {

using namespace mearm;
using app::FrameTexture;
using app::TwinView;

// The window's fixed layout (px): the twin top left, the camera top right,
// controls, status and routes along the bottom.
constexpr int kWindowW = 1400, kWindowH = 900;
constexpr int kTwinW = 700, kTopH = 520;

struct Options {
  std::string scene = "paper12", layout, backend = "sim", port, camera, calibration, errors = "nominal";
  std::string seed = "1", pace = "fast", out = "panel_out", script, mearm = panel::MearmBesideMe();
  int max_frames = 200000;
  double fps_cap = 60.0;
};

const char* const kBackends[] = {"sim", "hil", "serial"};
const char* const kServoNames[] = {"base", "shoulder", "elbow", "gripper_pitch", "gripper"};
const char* const kPaces[] = {"real time", "10x", "fast"};
const char* const kPaceValues[] = {"1", "10", "0"};

// The script's view of the window: where each labelled widget was last drawn.
struct Widgets {
  std::map<std::string, ImVec2> centres;
  ImVec2 camera_min{0, 0};  // the camera image's top left on screen
  float camera_scale = 1.0f;
  void Note(const std::string& label) {
    const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
    centres[label] = ImVec2((a.x + b.x) / 2, (a.y + b.y) / 2);
  }
};

// Low-level input a script plays: a click is hover, press, release over three frames.
struct ScriptedInput {
  struct Event {
    ImVec2 pos;
    bool down = false, space = false;
  };
  std::vector<Event> queue;
  void Click(ImVec2 at) {
    queue.push_back({at, false, false});
    queue.push_back({at, true, false});
    queue.push_back({at, false, false});
  }
  void Space() {
    queue.push_back({ImVec2(-1, -1), false, true});
    queue.push_back({ImVec2(-1, -1), false, false});
  }
  // Before ImGui::NewFrame: the next event replaces the devices' input.
  void Apply(ImGuiIO& io) {
    io.MouseDown[0] = false;
    io.KeysDown[GLFW_KEY_SPACE] = false;
    if (queue.empty()) {
      io.MousePos = ImVec2(-FLT_MAX, -FLT_MAX);
      return;
    }
    const Event e = queue.front();
    queue.erase(queue.begin());
    io.MousePos = e.pos;
    io.MouseDown[0] = e.down;
    io.KeysDown[GLFW_KEY_SPACE] = e.space;
  }
  bool busy() const { return !queue.empty(); }
};

class Panel {
 public:
  Panel(Options options, std::optional<panel::Script> script, bool own_raster_threads)
      : o_(std::move(options)), trial_(&model_) {
    if (script) player_.emplace(std::move(*script));
    if (own_raster_threads) trial_.DropFromEnvironment("LP_NUM_THREADS");
    for (int i = 0; i < 3; ++i) backend_index_ = o_.backend == kBackends[i] ? i : backend_index_;
    for (int i = 0; i < 3; ++i) pace_index_ = o_.pace == kPaceValues[i] || o_.pace == kPaces[i] ? i : pace_index_;
  }
  int Run(GLFWwindow* window);

 private:
  void Frame(GLFWwindow* window);
  void DrawTwin(int fb_w, int fb_h, float scale);
  void CameraPane();
  void ControlsPane();
  void StatusPane();
  void RoutesPane();
  void ErrorPlot(ImVec2 size);
  void Connect();
  void Command(const std::string& c) { trial_.Send(c); }
  bool Button(const std::string& label, ImVec2 size = ImVec2(0, 0));
  void PickAt(double u_px, double v_px);
  void PlayScript();
  void PlayAction(const panel::Action& a);
  bool Screenshot(const std::string& name, int fb_w, int fb_h);
  panel::ScriptWorld World() const;
  std::string Phase() const;

  Options o_;
  panel::PanelModel model_;
  panel::TrialProcess trial_;
  panel::PanelState s_;  // this frame's copy
  TwinView twin_;
  FrameTexture frame_;
  Widgets widgets_;
  ScriptedInput input_;
  std::optional<panel::ScriptPlayer> player_;
  std::vector<panel::Action> pending_;  // the step being played
  bool release_after_ = false, step_playing_ = false;
  std::vector<std::string> pending_shots_;
  int frame_count_ = 0, model_version_ = 0;
  bool connected_once_ = false, breakpoints_sent_ = false, user_paused_ = false, started_ = false;
  bool quit_ = false;
  int exit_code_ = 0;
  int backend_index_ = 0, pace_index_ = 2, jog_servo_ = 0;
  float jog_deg_ = 5.0f, jog_cm_ = 1.0f;
  std::string picked_note_;
  std::string error_;  // a screenshot that could not be written
  // The UI's frame rate, measured over the last second.
  double fps_ = 0.0;
  std::vector<double> frame_times_;
  // Frames drawn while the trial ran (started, not paused, not ended), for panel.json.
  int running_frames_ = 0;
  double running_s_ = 0.0, last_frame_s_ = -1.0;
  void WriteStats();
};

bool Panel::Button(const std::string& label, ImVec2 size) {
  const bool pressed = ImGui::Button(label.c_str(), size);
  widgets_.Note(label.substr(0, label.find("##")));
  return pressed;
}

std::string Panel::Phase() const {
  if (!trial_.running() && !connected_once_) return "not connected";
  if (s_.end) return "ended: " + s_.end->end;
  if (!trial_.running()) {
    const std::optional<int> code = trial_.exit_status();
    return "trial gone (exit " + (code ? std::to_string(*code) : std::string("?")) + ")";
  }
  if (!s_.started) return "loading the cell";
  if (!started_) return "connected, armed, holding: press Start";
  return s_.paused ? "paused" : "running";
}

void Panel::Connect() {
  std::vector<std::string> args;
  const std::string backend = kBackends[backend_index_];
  if (backend != "serial") {  // the real arm's twin is the empty cell, mirroring it
    args = o_.layout.empty() ? std::vector<std::string>{"--scene", o_.scene} : std::vector<std::string>{"--layout", o_.layout};
  }
  args.insert(args.end(), {"--backend", backend, "--seed", o_.seed, "--out", o_.out + "/trial",
                           "--pace", kPaceValues[pace_index_]});
  if (backend != "serial") args.insert(args.end(), {"--errors", o_.errors});
  if (backend == "serial") args.insert(args.end(), {"--port", o_.port, "--camera", o_.camera});
  if (!o_.calibration.empty()) args.insert(args.end(), {"--calibration", o_.calibration});
  trial_.Close();  // an earlier trial's threads are done before its state goes
  model_.Reset();
  s_ = model_.State();  // this frame's copy too: nothing of the last trial is seen after Connect
  model_version_ = 0;  // the next trial's model and frames are new whatever their numbers
  frame_.Reset();
  connected_once_ = true;
  breakpoints_sent_ = started_ = user_paused_ = false;
  trial_.Start(o_.mearm, args);
}

void Panel::PickAt(double u_px, double v_px) {
  const panel::DetectionView* best = nullptr;
  double best_d2 = 20.0 * 20.0;  // within 20 px of a centroid, or inside its box
  for (const panel::DetectionView& d : s_.detections) {
    const double du = d.u_px - u_px, dv = d.v_px - v_px, d2 = du * du + dv * dv;
    const bool inside = u_px >= d.bbox_px[0] && u_px < d.bbox_px[0] + d.bbox_px[2] && v_px >= d.bbox_px[1] &&
                        v_px < d.bbox_px[1] + d.bbox_px[3];
    if ((inside || d2 < best_d2) && d.xy_cm) best = &d, best_d2 = inside ? 0.0 : d2;
  }
  if (!best) {
    picked_note_ = "no object there";
    return;
  }
  char line[160];
  std::snprintf(line, sizeof line, "pick %.4f %.4f", (*best->xy_cm)[0], (*best->xy_cm)[1]);
  Command(line);
  std::snprintf(line, sizeof line, "next: %s at (%.1f, %.1f) cm", best->color.c_str(), (*best->xy_cm)[0],
                (*best->xy_cm)[1]);
  picked_note_ = line;
}

void Panel::CameraPane() {
  ImGui::SetNextWindowPos(ImVec2(kTwinW, 0));
  ImGui::SetNextWindowSize(ImVec2(kWindowW - kTwinW, kTopH));
  ImGui::Begin("Camera", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  if (frame_.empty()) {
    ImGui::TextWrapped("No frame yet: Connect, then Start (the controller reads a frame before each pick).");
    ImGui::End();
    return;
  }
  ImGui::Text("frame %d, %zu detections: click an object to pick it next. %s", s_.frames, s_.detections.size(),
              picked_note_.c_str());
  const ImVec2 at = ImGui::GetCursorScreenPos();
  const float scale = std::min({1.0f, (kWindowW - kTwinW - 20.0f) / static_cast<float>(s_.frame_w),
                                 (kTopH - 8.0f - ImGui::GetCursorPosY()) / static_cast<float>(s_.frame_h)});
  widgets_.camera_min = at;
  widgets_.camera_scale = scale;
  ImGui::Image(reinterpret_cast<ImTextureID>(static_cast<intptr_t>(frame_.id())),
               ImVec2(s_.frame_w * scale, s_.frame_h * scale));
  if (ImGui::IsItemClicked()) {
    const ImVec2 m = ImGui::GetIO().MousePos;
    PickAt((m.x - at.x) / scale, (m.y - at.y) / scale);
  }
  ImDrawList* dl = ImGui::GetWindowDrawList();
  auto px = [&](double u, double v) { return ImVec2(at.x + static_cast<float>(u) * scale, at.y + static_cast<float>(v) * scale); };
  dl->PushClipRect(at, px(s_.frame_w, s_.frame_h), true);
  if (s_.roi_px) {
    const auto& r = *s_.roi_px;
    dl->AddRect(px(r[0], r[1]), px(r[0] + r[2], r[1] + r[3]), IM_COL32(255, 220, 0, 255), 0, 0, 2.0f);
  }
  auto col = [](const std::string& c) {
    return c == "red" ? IM_COL32(255, 60, 60, 255) : c == "green" ? IM_COL32(60, 255, 60, 255)
                                                                  : c == "blue" ? IM_COL32(80, 140, 255, 255)
                                                                                : IM_COL32(220, 220, 220, 255);
  };
  for (const panel::BinView& b : s_.bins) {
    std::vector<ImVec2> pts;
    for (const auto& c : b.corners_px) {
      if (c) pts.push_back(px((*c)[0], (*c)[1]));
    }
    if (pts.size() == 4) dl->AddPolyline(pts.data(), 4, col(b.color), ImDrawFlags_Closed, 2.0f);
  }
  for (const panel::DetectionView& d : s_.detections) {
    const auto& b = d.bbox_px;
    dl->AddRect(px(b[0], b[1]), px(b[0] + b[2], b[1] + b[3]), col(d.color), 0, 0, 2.0f);
    // The centroid: a filled magenta dot, the overlay's colour (tests look for it).
    dl->AddCircleFilled(px(d.u_px, d.v_px), 4.0f, IM_COL32(255, 0, 255, 255));
    char label[96];
    if (d.xy_cm) {
      std::snprintf(label, sizeof label, "%s (%.1f, %.1f)", d.color.c_str(), (*d.xy_cm)[0], (*d.xy_cm)[1]);
    } else {
      std::snprintf(label, sizeof label, "%s (off the table)", d.color.c_str());
    }
    dl->AddText(px(b[0], b[1] + b[3] + 2), IM_COL32(255, 255, 255, 255), label);
    if (s_.live && s_.live->step == "pick" && d.xy_cm && d.color == s_.live->color &&
        std::hypot((*d.xy_cm)[0] - s_.live->target_cm[0], (*d.xy_cm)[1] - s_.live->target_cm[1]) < 2.0) {
      dl->AddCircle(px(d.u_px, d.v_px), 18.0f, IM_COL32(255, 255, 255, 255), 0, 3.0f);  // the object in hand
    }
  }
  dl->PopClipRect();
  ImGui::End();
}

void Panel::ControlsPane() {
  ImGui::SetNextWindowPos(ImVec2(0, kTopH));
  ImGui::SetNextWindowSize(ImVec2(430, kWindowH - kTopH));
  ImGui::Begin("Controls", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  const bool running = trial_.running();
  ImGui::BeginDisabled(running);
  ImGui::SetNextItemWidth(90);
  ImGui::Combo("backend", &backend_index_, kBackends, 3);
  ImGui::SameLine();
  static char scene[256], layout[256], port[256], camera[256], errors[64], seed[32];
  auto text = [](const char* label, char* buf, std::size_t n, std::string* value, float width) {
    std::snprintf(buf, n, "%s", value->c_str());
    ImGui::SetNextItemWidth(width);
    if (ImGui::InputText(label, buf, n)) *value = buf;
  };
  text("seed", seed, sizeof seed, &o_.seed, 60);
  if (backend_index_ == 2) {
    text("port", port, sizeof port, &o_.port, 150);
    ImGui::SameLine();
    text("camera", camera, sizeof camera, &o_.camera, 120);
  } else {
    text("scene", scene, sizeof scene, &o_.scene, 110);
    ImGui::SameLine();
    text("errors", errors, sizeof errors, &o_.errors, 80);
    text("layout", layout, sizeof layout, &o_.layout, 250);
  }
  if (Button("Connect")) Connect();
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::Text("%s", Phase().c_str());
  if (!trial_.running() && !trial_.last_error().empty() && !s_.end) {
    ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.4f, 0.4f, 1.0f));
    ImGui::TextWrapped("%s", trial_.last_error().c_str());
    ImGui::PopStyleColor();
  }
  if (s_.end && !s_.end->error.empty()) {  // a board or camera lost mid-trial: sort's line, with its fix
    ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.4f, 0.4f, 1.0f));
    ImGui::TextWrapped("%s", s_.end->error.c_str());
    ImGui::PopStyleColor();
  }
  if (!s_.stream_error.empty()) ImGui::TextColored(ImVec4(1, 0.4f, 0.4f, 1), "%s", s_.stream_error.c_str());
  ImGui::Separator();
  const bool live = running && s_.started && !s_.end;
  ImGui::BeginDisabled(!live || started_);
  if (Button("Start")) Command("resume"), started_ = true;
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::BeginDisabled(!live || !started_);
  if (Button(user_paused_ ? "Resume" : "Pause")) {
    user_paused_ = !user_paused_;
    Command(user_paused_ ? "pause" : "resume");
  }
  ImGui::SameLine();
  if (Button("Stop")) Command("stop"), user_paused_ = false;  // a stop goes on to home, paused or not
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::PushStyleColor(ImGuiCol_Button, ImVec4(0.8f, 0.05f, 0.05f, 1));
  ImGui::PushStyleColor(ImGuiCol_ButtonHovered, ImVec4(1.0f, 0.1f, 0.1f, 1));
  const bool space = ImGui::IsKeyPressed(GLFW_KEY_SPACE, false) && !ImGui::GetIO().WantTextInput;  // not while typing
  if (Button("ESTOP", ImVec2(90, 0)) || space) Command("estop");
  ImGui::PopStyleColor(2);
  ImGui::SameLine();
  ImGui::TextDisabled("(space)");
  ImGui::SetNextItemWidth(110);
  if (ImGui::Combo("pace", &pace_index_, kPaces, 3) && running) Command(std::string("pace ") + kPaceValues[pace_index_]);
  ImGui::SameLine();
  ImGui::Text("UI %.0f fps", fps_);
  ImGui::Separator();
  ImGui::TextDisabled("Jog (while paused; refusals below)");
  ImGui::BeginDisabled(!live || !s_.paused);
  ImGui::SetNextItemWidth(120);
  ImGui::Combo("##servo", &jog_servo_, kServoNames, 5);
  ImGui::SameLine();
  ImGui::SetNextItemWidth(60);
  ImGui::InputFloat("deg", &jog_deg_, 0, 0, "%.1f");
  ImGui::SameLine();
  char c[96];
  if (Button("joint -")) std::snprintf(c, sizeof c, "jog servo %s %.3f", kServoNames[jog_servo_], -jog_deg_), Command(c);
  ImGui::SameLine();
  if (Button("joint +")) std::snprintf(c, sizeof c, "jog servo %s %.3f", kServoNames[jog_servo_], jog_deg_), Command(c);
  ImGui::SetNextItemWidth(60);
  ImGui::InputFloat("cm", &jog_cm_, 0, 0, "%.1f");
  const char* axes[] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    for (int sign : {-1, 1}) {
      ImGui::SameLine();
      const std::string label = std::string("s ") + axes[a] + (sign < 0 ? "-" : "+");
      if (Button(label)) {
        double d[3] = {0, 0, 0};
        d[a] = sign * jog_cm_;
        std::snprintf(c, sizeof c, "jog s %.3f %.3f %.3f", d[0], d[1], d[2]);
        Command(c);
      }
    }
  }
  ImGui::EndDisabled();
  if (s_.link) {
    const panel::LinkView& l = *s_.link;
    ImGui::Separator();
    std::string flags = l.armed ? "armed" : "disarmed";
    for (const auto& [on, name] : {std::pair{l.holding, "holding"}, {l.detached, "detached"}, {l.estop, "ESTOP"}}) {
      if (on) flags += std::string(", ") + name;
    }
    ImGui::Text("board: %s; reset cause 0x%02x", flags.c_str(), l.reset_cause);
    ImGui::Text("round trip %.1f ms (max %.1f), %d trips", l.last_round_trip_ms, l.max_round_trip_ms, l.round_trips);
  }
  ImGui::Separator();
  for (std::size_t i = s_.notices.size() > 4 ? s_.notices.size() - 4 : 0; i < s_.notices.size(); ++i) {
    ImGui::TextWrapped("%s", s_.notices[i].c_str());
  }
  ImGui::End();
}

void Panel::ErrorPlot(ImVec2 size) {
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 a = ImGui::GetCursorScreenPos(), b(a.x + size.x, a.y + size.y);
  dl->AddRectFilled(a, b, IM_COL32(30, 30, 36, 255));
  float max_err = 1.0f;
  std::size_t max_k = 10;
  for (const auto& series : s_.error_series) {
    for (float e : series) max_err = std::max(max_err, e);
    max_k = std::max(max_k, series.size());
  }
  for (std::size_t r = 0; r < s_.error_series.size(); ++r) {
    const auto& series = s_.error_series[r];
    const bool current = s_.live && static_cast<int>(r) == s_.live->route - 1;
    const ImU32 colour = current ? IM_COL32(255, 220, 0, 255) : IM_COL32(120, 160, 220, 110);
    for (std::size_t k = 1; k < series.size(); ++k) {
      auto pt = [&](std::size_t i) {
        return ImVec2(a.x + size.x * static_cast<float>(i) / static_cast<float>(max_k),
                      b.y - size.y * series[i] / max_err);
      };
      dl->AddLine(pt(k - 1), pt(k), colour, current ? 2.0f : 1.0f);
    }
  }
  char label[64];
  std::snprintf(label, sizeof label, "|target - s| cm, 0..%.1f; iterations 0..%zu", max_err, max_k);
  dl->AddText(ImVec2(a.x + 4, a.y + 2), IM_COL32(200, 200, 200, 255), label);
  ImGui::Dummy(size);
}

void Panel::StatusPane() {
  ImGui::SetNextWindowPos(ImVec2(430, kTopH));
  ImGui::SetNextWindowSize(ImVec2(490, kWindowH - kTopH));
  ImGui::Begin("End effector", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  ImGui::Text("s = (%.2f, %.2f, %.2f) cm   t = %.2f s simulated", s_.s_cm[0], s_.s_cm[1], s_.s_cm[2], s_.sim_s);
  if (s_.live) {
    const panel::LiveRoute& r = *s_.live;
    if (r.color.empty()) {  // the move home at the end
      ImGui::Text("going home, iteration %d", r.k);
    } else {
      ImGui::Text("route %d: object %d (%s), %s, iteration %d", r.route, r.object, r.color.c_str(), r.step.c_str(), r.k);
    }
    ImGui::Text("target (%.2f, %.2f, %.2f) cm, error %.3f cm", r.target_cm[0], r.target_cm[1], r.target_cm[2], r.error_cm);
    const int columns = s_.link ? 4 : 3;
    if (ImGui::BeginTable("joints", columns, ImGuiTableFlags_Borders | ImGuiTableFlags_SizingFixedFit)) {
      ImGui::TableSetupColumn("servo");
      ImGui::TableSetupColumn("commanded deg");
      ImGui::TableSetupColumn("read back deg");
      if (s_.link) ImGui::TableSetupColumn("board now deg");
      ImGui::TableHeadersRow();
      const char* names[] = {"base", "shoulder", "elbow", "gripper pitch", "gripper"};
      for (int i = 0; i < 5; ++i) {
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(names[i]);
        ImGui::TableNextColumn();
        ImGui::Text("%8.2f", r.commanded_deg[static_cast<std::size_t>(i)]);
        ImGui::TableNextColumn();
        ImGui::Text("%8.2f", r.measured_deg[static_cast<std::size_t>(i)]);
        if (s_.link) {
          ImGui::TableNextColumn();
          ImGui::Text("%8.2f", s_.link->applied_deg[static_cast<std::size_t>(i)]);
        }
      }
      ImGui::EndTable();
    }
  } else {
    ImGui::TextDisabled("no route yet");
  }
  ErrorPlot(ImVec2(470, 130));
  ImGui::End();
}

void Panel::RoutesPane() {
  ImGui::SetNextWindowPos(ImVec2(920, kTopH));
  ImGui::SetNextWindowSize(ImVec2(kWindowW - 920, kWindowH - kTopH));
  ImGui::Begin("Routes", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  int objects = 0;
  std::string totals;
  for (const auto& [color, t] : s_.totals) {
    char line[96];
    std::snprintf(line, sizeof line, "%s %d/%d  ", color.c_str(), t.picked, t.placed);
    totals += line;
    objects += t.placed;
  }
  ImGui::Text("placed %d; picked/placed by colour: %s", objects, totals.c_str());
  if (s_.end && s_.backend == "serial") {  // no physics: the routes and what the camera confirmed
    ImGui::Text("%s: %d routes (%d skipped), %.1f s", s_.end->end.c_str(), s_.end->routes, s_.end->skipped,
                s_.end->wall_s);
  } else if (s_.end) {
    ImGui::Text("%s: picked %d, placed %d of %d (%d skipped), %.1f s simulated", s_.end->end.c_str(), s_.end->picked,
                s_.end->placed, s_.end->objects, s_.end->skipped, s_.end->sim_s);
  }
  if (ImGui::BeginTable("routes", 6, ImGuiTableFlags_Borders | ImGuiTableFlags_ScrollY | ImGuiTableFlags_RowBg,
                        ImVec2(0, 300))) {
    ImGui::TableSetupScrollFreeze(0, 1);
    for (const char* h : {"#", "object", "step", "iter", "|err| cm", "ok"}) ImGui::TableSetupColumn(h);
    ImGui::TableHeadersRow();
    for (const panel::RouteRow& r : s_.routes) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::Text("%d", r.route);
      ImGui::TableNextColumn();
      ImGui::Text("%d %s", r.object, r.color.c_str());
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(r.step.c_str());
      ImGui::TableNextColumn();
      ImGui::Text("%d", r.iterations);
      ImGui::TableNextColumn();
      ImGui::Text("%.3f", r.err_xyz_cm);
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(r.success ? (*r.success ? "yes" : "NO") : "...");
    }
    if (!s_.routes.empty() && !s_.end) ImGui::SetScrollHereY(1.0f);
    ImGui::EndTable();
  }
  for (std::size_t i = s_.skips.size() > 3 ? s_.skips.size() - 3 : 0; i < s_.skips.size(); ++i) {
    ImGui::TextWrapped("skipped %s", s_.skips[i].c_str());
  }
  ImGui::End();
}

void Panel::DrawTwin(int fb_w, int fb_h, float scale) {
  (void)fb_w;
  const int w = static_cast<int>(kTwinW * scale), h = static_cast<int>(kTopH * scale);
  twin_.Draw(s_, 0, fb_h - h, w, h);
  ImGuiIO& io = ImGui::GetIO();
  const ImVec2 m = io.MousePos;
  if (!io.WantCaptureMouse && m.x >= 0 && m.x < kTwinW && m.y >= 0 && m.y < kTopH) {
    const int button = io.MouseDown[0] ? 0 : io.MouseDown[1] ? 1 : -1;
    twin_.Mouse(io.MouseDelta.x, io.MouseDelta.y, button, io.MouseWheel, kTopH);
  }
}

panel::ScriptWorld Panel::World() const {
  panel::ScriptWorld w;
  w.frame = frame_count_;
  w.connected = s_.started;
  w.trial_paused = s_.paused;
  w.ended = s_.end.has_value() || (connected_once_ && !trial_.running());
  w.sim_s = s_.sim_s;
  w.notices = s_.notice_count;
  w.held = s_.held;
  return w;
}

void Panel::PlayAction(const panel::Action& a) {
  using K = panel::Action::Kind;
  switch (a.kind) {
    case K::kClick: {
      const auto it = widgets_.centres.find(a.text);
      if (it == widgets_.centres.end()) {
        std::fprintf(stderr, "mearm-panel: script: no button '%s' on the panel now\n", a.text.c_str());
        quit_ = true, exit_code_ = 1;
        return;
      }
      input_.Click(it->second);
      return;
    }
    case K::kClickCamera:
      input_.Click(ImVec2(widgets_.camera_min.x + static_cast<float>(a.u_px) * widgets_.camera_scale,
                          widgets_.camera_min.y + static_cast<float>(a.v_px) * widgets_.camera_scale));
      return;
    case K::kClickObject:
      for (const panel::DetectionView& d : s_.detections) {
        if (d.color != a.text) continue;
        input_.Click(ImVec2(widgets_.camera_min.x + static_cast<float>(d.u_px) * widgets_.camera_scale,
                            widgets_.camera_min.y + static_cast<float>(d.v_px) * widgets_.camera_scale));
        return;
      }
      std::fprintf(stderr, "mearm-panel: script: no %s object in the frame shown\n", a.text.c_str());
      quit_ = true, exit_code_ = 1;
      return;
    case K::kKeySpace: input_.Space(); return;
    case K::kSet:
      if (a.text == "jog_deg") jog_deg_ = static_cast<float>(std::strtod(a.value.c_str(), nullptr));
      if (a.text == "jog_cm") jog_cm_ = static_cast<float>(std::strtod(a.value.c_str(), nullptr));
      for (int i = 0; i < 5 && a.text == "servo"; ++i) jog_servo_ = a.value == kServoNames[i] ? i : jog_servo_;
      return;
    case K::kScreenshot: pending_shots_.push_back(a.text); return;
    case K::kQuit: quit_ = true; return;
  }
}

// One action at a time, each after the input of the one before has played.
void Panel::PlayScript() {
  if (!player_) return;
  const panel::ScriptWorld world = World();
  if (s_.started && !breakpoints_sent_) {
    for (const std::string& c : player_->script().Breakpoints()) Command(c);
    breakpoints_sent_ = true;
  }
  if (input_.busy() || !pending_shots_.empty()) return;
  if (!pending_.empty()) {
    const panel::Action a = pending_.front();
    pending_.erase(pending_.begin());
    PlayAction(a);
    return;
  }
  if (step_playing_) {
    player_->Played(frame_count_);
    step_playing_ = false;
  }
  if (release_after_) {  // the step that held the trial has played
    if (!user_paused_) Command("resume");
    release_after_ = false;
    return;
  }
  if (player_->done()) {
    quit_ = true;
    return;
  }
  if (const panel::Step* step = player_->Due(world)) {
    pending_ = step->actions;
    release_after_ = step->resumes_after();
    step_playing_ = true;
    return;
  }
  if (player_->Stuck(world) || frame_count_ >= o_.max_frames) {
    const panel::Step* w = player_->waiting();
    std::fprintf(stderr, "mearm-panel: script %s:%d: '%s' never came (%s)\n", player_->script().path.c_str(), w->line,
                 w->source.c_str(), frame_count_ >= o_.max_frames ? "--max-frames reached" : "the trial ended first");
    quit_ = true, exit_code_ = 1;
  }
}

bool Panel::Screenshot(const std::string& name, int fb_w, int fb_h) {
  std::vector<unsigned char> rgb(static_cast<std::size_t>(fb_w) * static_cast<std::size_t>(fb_h) * 3);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_BACK);
  glReadPixels(0, 0, fb_w, fb_h, GL_RGB, GL_UNSIGNED_BYTE, rgb.data());
  cv::Mat img(fb_h, fb_w, CV_8UC3, rgb.data()), bgr;
  cv::flip(img, bgr, 0);
  cv::cvtColor(bgr, bgr, cv::COLOR_RGB2BGR);
  std::vector<uchar> png;
  if (!media::EncodeImage(".png", bgr, &png)) return false;
  nlohmann::ordered_json j;
  j["window_px"] = {fb_w, fb_h};
  j["twin_px"] = {0, 0, kTwinW, kTopH};
  j["camera_px"] = {widgets_.camera_min.x, widgets_.camera_min.y, widgets_.camera_scale};
  j["frame"] = s_.frames;
  j["sim_s"] = s_.sim_s;
  j["s_cm"] = s_.s_cm;
  j["paused"] = s_.paused;
  j["routes"] = s_.routes.size();
  j["ui_frame"] = frame_count_;
  j["fps"] = fps_;
  nlohmann::json dets = nlohmann::json::array();
  for (const panel::DetectionView& d : s_.detections) {
    dets.push_back({{"color", d.color},
                    {"u_px", d.u_px},
                    {"v_px", d.v_px},
                    {"x_win", widgets_.camera_min.x + d.u_px * widgets_.camera_scale},
                    {"y_win", widgets_.camera_min.y + d.v_px * widgets_.camera_scale},
                    {"xy_cm", d.xy_cm ? nlohmann::json(*d.xy_cm) : nlohmann::json(nullptr)}});
  }
  j["detections"] = dets;
  j["next"] = picked_note_;
  j["phase"] = Phase();
  j["trial_error"] = trial_.last_error();
  if (s_.end) j["trial_end_error"] = s_.end->error;  // what the window shows in red
  j["notices"] = s_.notices;
  if (s_.link) {
    j["link"] = {{"armed", s_.link->armed}, {"holding", s_.link->holding}, {"detached", s_.link->detached},
                 {"estop", s_.link->estop}, {"reset_cause", s_.link->reset_cause},
                 {"round_trips", s_.link->round_trips}, {"max_round_trip_ms", s_.link->max_round_trip_ms}};
  }
  try {
    const std::string base = o_.out + "/" + name;
    io::WriteFileAtomically(base + ".png", std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
    io::WriteFileAtomically(base + ".json", j.dump(2) + "\n");
  } catch (const io::WriteError& e) {
    error_ = e.what();
    return false;
  }
  return true;
}

void Panel::Frame(GLFWwindow* window) {
  s_ = model_.State();
  if (s_.model_version != model_version_) {
    model_version_ = s_.model_version;
    if (!twin_.Load(model_.Model())) model_.SetStreamError(twin_.why());
  }
  if (s_.frame_version != frame_.version()) frame_.Update(model_.Frame(), s_.frame_w, s_.frame_h, s_.frame_version);
  glfwPollEvents();
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  if (player_) input_.Apply(ImGui::GetIO());
  ImGui::NewFrame();
  int fb_w = 0, fb_h = 0, win_w = 0, win_h = 0;
  glfwGetFramebufferSize(window, &fb_w, &fb_h);
  glfwGetWindowSize(window, &win_w, &win_h);
  const float scale = win_w > 0 ? static_cast<float>(fb_w) / static_cast<float>(win_w) : 1.0f;
  glViewport(0, 0, fb_w, fb_h);
  glClearColor(0.08f, 0.08f, 0.1f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  DrawTwin(fb_w, fb_h, scale);
  ImGui::GetForegroundDrawList()->AddText(ImVec2(8, 6), IM_COL32(230, 230, 230, 255),
                                          twin_.loaded() ? "Twin: drag to orbit, right-drag to pan, wheel to zoom"
                                                         : "Twin: Connect to load the cell");
  CameraPane();
  ControlsPane();
  StatusPane();
  RoutesPane();
  ImGui::Render();
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  for (const std::string& name : pending_shots_) {
    if (!Screenshot(name, fb_w, fb_h)) {
      std::fprintf(stderr, "mearm-panel: screenshot %s: %s\n", name.c_str(), error_.c_str());
      quit_ = true, exit_code_ = 1;
    }
  }
  pending_shots_.clear();
  glfwSwapBuffers(window);
  ++frame_count_;
  PlayScript();
}

int Panel::Run(GLFWwindow* window) {
  using Clock = std::chrono::steady_clock;
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / o_.fps_cap));
  auto next = Clock::now();
  while (!quit_ && !glfwWindowShouldClose(window)) {
    Frame(window);
    const double now = std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
    frame_times_.push_back(now);
    while (!frame_times_.empty() && frame_times_.front() < now - 1.0) frame_times_.erase(frame_times_.begin());
    fps_ = static_cast<double>(frame_times_.size());
    const bool trial_running = s_.started && started_ && !s_.end && !s_.paused && trial_.running();
    if (trial_running && last_frame_s_ >= 0) running_s_ += now - last_frame_s_, ++running_frames_;
    last_frame_s_ = now;
    next += period;
    const auto t = Clock::now();
    if (next > t) {
      std::this_thread::sleep_until(next);
    } else {
      next = t;  // behind: no catching up
    }
  }
  trial_.Close();  // ESTOP on any backend still running, the exit awaited
  WriteStats();
  return exit_code_;
}

// OUT/panel.json: the UI's frame rate while the trial ran, and how it ended.
void Panel::WriteStats() {
  const panel::PanelState s = model_.State();
  nlohmann::ordered_json j;
  j["ui_frames"] = frame_count_;
  j["running_frames"] = running_frames_;
  j["running_wall_s"] = running_s_;
  j["running_fps"] = running_s_ > 0 ? running_frames_ / running_s_ : 0.0;
  j["fps_cap"] = o_.fps_cap;
  j["trial_end"] = s.end ? s.end->end : "";
  j["trial_wall_s"] = s.end ? s.end->wall_s : 0.0;
  j["routes"] = s.routes.size();
  const std::optional<int> code = trial_.exit_status();
  j["trial_exit"] = code ? nlohmann::json(*code) : nlohmann::json(nullptr);
  try {
    io::WriteFileAtomically(o_.out + "/panel.json", j.dump(2) + "\n");
  } catch (const io::WriteError& e) {
    if (exit_code_ == 0) std::fprintf(stderr, "mearm-panel: %s\n", e.what());  // one line: the first failure's
    exit_code_ = exit_code_ ? exit_code_ : 1;
  }
}

int Main(int argc, char** argv) {
  CLI::App app{"mearm-panel: the control panel (camera, detections, twin, end effector, routes; Connect, Start, "
               "Pause, Stop, ESTOP). Needs a display, or xvfb-run for --script.",
               "mearm-panel"};
  Options o;
  app.add_option("--scene", o.scene, "Shipped scene or MJCF file (default paper12)");
  app.add_option("--layout", o.layout, "A layout JSON instead of a scene");
  app.add_option("--backend", o.backend, "sim (default), hil or serial")->check(CLI::IsMember({"sim", "hil", "serial"}));
  app.add_option("--port", o.port, "--backend serial: the board's port");
  app.add_option("--camera", o.camera, "--backend serial: the camera (V4L2 index or device, a video, a folder)");
  app.add_option("--calibration", o.calibration, "Camera calibration YAML");
  app.add_option("--errors", o.errors, "Error-model profile of the twin (default nominal)");
  app.add_option("--seed", o.seed, "The trial's seed (default 1)");
  app.add_option("--pace", o.pace, "1 (real time), 10, or 0/fast (default: as fast as possible)")
      ->check(CLI::IsMember({"1", "10", "0", "fast"}));
  app.add_option("--out", o.out, "Folder for the trial's files (OUT/trial: what mearm sort writes) and screenshots");
  app.add_option("--script", o.script, "Play this script of clicks and keys (panel/script.h), then exit");
  app.add_option("--max-frames", o.max_frames, "With --script: fail after this many UI frames (default 200000)")
      ->check(CLI::Range(1, 100000000));
  app.add_option("--fps-cap", o.fps_cap, "The UI's frame-rate cap, 1 to 1000 (default 60)")
      ->check([](const std::string& v) -> std::string {
        char* end = nullptr;
        const double x = std::strtod(v.c_str(), &end);
        return end && *end == '\0' && std::isfinite(x) && x >= 1.0 && x <= 1000.0 ? "" : "'" + v + "': frames a second, 1 to 1000";
      });
  app.add_option("--mearm", o.mearm, "The mearm program that runs the trial (default: the one beside mearm-panel)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "mearm-panel: %s (see mearm-panel --help)\n", e.what());
    return 2;
  }
  if (o.pace == "fast") o.pace = "0";
  std::optional<panel::Script> script;
  try {
    if (!o.script.empty()) script = panel::LoadScript(o.script);
    io::CheckOutputDir(o.out, {.option = "mearm-panel: --out", .own_names = {"trial", "*.png", "*.json"}});
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "mearm-panel: %s\n", e.what());
    return 2;
  }
  std::error_code ec;
  std::filesystem::create_directories(o.out, ec);
  if (ec) {
    std::fprintf(stderr, "mearm-panel: --out %s: %s\n", o.out.c_str(), ec.message().c_str());
    return 2;
  }
  // Mesa's software GL (llvmpipe) rasterizes on every core by default; the
  // panel's rasterizes in its drawing thread, so the trial beside it keeps
  // the other cores (README, Benchmarks: the control panel).
  const bool own_raster_threads = std::getenv("LP_NUM_THREADS") == nullptr;
  if (own_raster_threads) ::setenv("LP_NUM_THREADS", "0", 0);
  if (!glfwInit()) {
    std::fprintf(stderr, "mearm-panel: no display: GLFW cannot start (set DISPLAY, or run under xvfb-run -a -s "
                         "\"-screen 0 1600x1000x24\")\n");
    return 2;
  }
  GLFWwindow* window = glfwCreateWindow(kWindowW, kWindowH, "mearm-twin control panel", nullptr, nullptr);
  if (!window) {
    glfwTerminate();
    std::fprintf(stderr, "mearm-panel: no display: GLFW cannot open an OpenGL window (check the X server's GLX)\n");
    return 2;
  }
  glfwMakeContextCurrent(window);
  glfwSwapInterval(0);  // the frame cap paces the loop
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;  // the layout is fixed; nothing written beside the user's files
  ImGui::StyleColorsDark();
  ImGui_ImplGlfw_InitForOpenGL(window, true);
  ImGui_ImplOpenGL3_Init("#version 130");
  int code = 0;
  {
    Panel panel(o, std::move(script), own_raster_threads);
    code = panel.Run(window);
  }
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(window);
  glfwTerminate();
  return code;
}

}  // namespace

int main(int argc, char** argv) { return Main(argc, argv); }
