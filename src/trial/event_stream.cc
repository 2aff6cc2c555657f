#include "trial/event_stream.h"

#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "sim/twin.h"
#include "vision/color.h"
#include "trial/outputs.h"

namespace mearm::trial {

namespace {

using nlohmann::json;

json Vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

json Degrees(const backend::ServoDegrees& d) {
  json a = json::array();
  for (double x : d) a.push_back(x);
  return a;
}

json RouteJson(const control::Route& r) {
  return {{"object", r.object}, {"color", r.color}, {"step", control::ToString(r.step)}, {"target_cm", Vec(r.target_cm)}};
}

json RecordJson(const RouteRecord& r, int index, Backend backend) {
  json j = RouteJson(r.route);
  if (index > 0) j["route"] = index;
  j["iterations"] = r.route.iterations;
  j["start_s"] = r.route.start_s;
  j["end_s"] = r.route.end_s;
  j["status"] = kinematics::ToString(r.route.status);
  j["object_name"] = r.object_name;
  if (backend == Backend::kSerial) {
    j["commanded_cm"] = Vec(r.commanded_cm);
    j["applied_cm"] = Vec(r.applied_cm);
    j["err_cm"] = Vec(r.applied_cm - r.route.target_cm);
    j["cleared"] = r.cleared ? json(*r.cleared) : json(nullptr);
  } else {
    j["ee_cm"] = Vec(r.ee_cm);
    j["err_cm"] = Vec(r.err_cm);
    j["cmd_err_xyz_cm"] = r.cmd_err_xyz_cm;
  }
  j["success"] = r.success ? json(*r.success) : json(nullptr);
  j["csv"] = RoutesCsvLine(r, backend);
  return j;
}

// A finite number filling the whole word.
std::optional<double> Number(const std::string& word) {
  double v = 0.0;
  const auto [end, ec] = std::from_chars(word.data(), word.data() + word.size(), v);
  if (ec != std::errc() || end != word.data() + word.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::optional<int> ServoNamed(const std::string& word) {
  for (int i = 0; i < backend::kServoCount; ++i) {
    if (word == backend::kServoNames[i] || word == std::to_string(i + 1)) return i;
  }
  return std::nullopt;
}

constexpr const char* kCommands =
    "pause, resume, stop, estop, pick X_CM Y_CM, jog servo NAME DEG, jog s DX DY DZ, pace P, break route N, "
    "break sim T";

}  // namespace

EventStream::EventStream(int out_fd, int in_fd, TrialControls* controls, Backend backend, double state_hz)
    : writer_(out_fd),
      controls_(controls),
      backend_(backend),
      state_period_(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
          std::chrono::duration<double>(1.0 / state_hz))) {
  if (in_fd >= 0) reader_ = std::thread([this, in_fd] { ReadCommands(in_fd); });
}

EventStream::~EventStream() {
  stop_reading_ = true;
  if (reader_.joinable()) reader_.join();
}

void EventStream::Send(json header, const void* bytes, std::size_t size) {
  const std::lock_guard<std::mutex> lock(write_mutex_);
  if (broken_) return;
  try {
    writer_.Write(std::move(header), bytes, size);
  } catch (const stream::StreamError&) {
    broken_ = true;  // the front end has gone: stop the arm where it is
    controls_->supervisor.EmergencyStop();
  }
}

void EventStream::OnStart(const std::string& scene, sim::Twin& twin) {
  twin_ = &twin;
  const int size = mj_sizeModel(twin.model());
  std::vector<unsigned char> mjb(static_cast<std::size_t>(size));
  mj_saveModel(twin.model(), nullptr, mjb.data(), size);
  Send({{"type", "start"}, {"scene", scene}, {"backend", ToString(backend_)}, {"nq", twin.model()->nq}}, mjb.data(),
       mjb.size());
  SendState(twin, /*force=*/true);
}

// The overlay the camera pane draws: the ROI, and each bin's walls and drop
// point as the believed camera sees them at the table.
void EventStream::OnController(const ControllerView& view) {
  projector_ = view.projector;
  json bins = json::array();
  auto pixel = [&](const Eigen::Vector3d& p) {
    Eigen::Vector2d uv;
    return view.camera.PointToPixel(p, &uv) ? json::array({uv.x(), uv.y()}) : json(nullptr);
  };
  const double h = view.options.bin_half_cm;
  for (const auto& [color, p] : view.options.bins_cm) {
    json corners = json::array();
    for (const auto& [dx, dy] : {std::pair{-h, -h}, {h, -h}, {h, h}, {-h, h}}) {
      corners.push_back(pixel({p.x() + dx, p.y() + dy, 0.0}));
    }
    bins.push_back({{"color", vision::ToString(color)}, {"drop_cm", Vec(p)}, {"corners_px", corners},
                    {"centre_px", pixel({p.x(), p.y(), 0.0})}});
  }
  json roi = view.roi_px ? json::array({view.roi_px->x, view.roi_px->y, view.roi_px->width, view.roi_px->height})
                         : json(nullptr);
  Send({{"type", "controller"},
        {"frame_px", {view.camera.width_px, view.camera.height_px}},
        {"roi_px", roi},
        {"bins", bins}});
}

void EventStream::OnFrame(const cv::Mat& bgr, const std::vector<vision::Detection>& found) {
  json detections = json::array();
  for (const vision::Detection& d : found) {
    json j = {{"color", d.color},
              {"u_px", d.u_px},
              {"v_px", d.v_px},
              {"area_px", d.area_px},
              {"bbox_px", {d.bbox_px.x, d.bbox_px.y, d.bbox_px.width, d.bbox_px.height}}};
    Eigen::Vector2d xy;
    if (projector_ && projector_(d.u_px, d.v_px, &xy)) j["xy_cm"] = {xy.x(), xy.y()};
    detections.push_back(std::move(j));
  }
  const cv::Mat frame = bgr.isContinuous() ? bgr : bgr.clone();
  Send({{"type", "frame"}, {"w", frame.cols}, {"h", frame.rows}, {"detections", std::move(detections)}}, frame.data,
       frame.total() * frame.elemSize());
}

void EventStream::OnIteration(const IterationEvent& e) {
  const control::Iteration& it = e.iteration;
  json j = {{"type", "iteration"},
            {"route", routes_ + 1},
            {"k", it.index},
            {"t_s", it.time_s},
            {"commanded_deg", Degrees(it.commanded_deg)},
            {"measured_deg", Degrees(it.measured_deg)},
            {"s_cm", Vec(it.s_B_cm)},
            {"error_cm", it.error_cm}};
  if (it.route) j.update(RouteJson(*it.route));
  if (e.true_s_cm) j["true_s_cm"] = Vec(*e.true_s_cm);
  Send(std::move(j));
}

void EventStream::SendState(const sim::Twin& twin, bool force) {
  const auto now = std::chrono::steady_clock::now();
  if (!force && now - last_state_ < state_period_) return;
  last_state_ = now;
  const mjModel* m = twin.model();
  const mjData* d = twin.data();
  json qpos = json::array();
  for (int i = 0; i < m->nq; ++i) qpos.push_back(d->qpos[i]);
  Send({{"type", "state"}, {"t_s", d->time}, {"qpos", std::move(qpos)}, {"s_cm", Vec(twin.SitePositionCm("s"))}});
}

void EventStream::OnStep(const sim::Twin& twin) {
  SendState(twin, false);
  std::optional<double> at;
  {
    const std::lock_guard<std::mutex> lock(break_mutex_);
    if (!break_sims_.empty() && twin.time_s() >= *break_sims_.begin()) {
      at = *break_sims_.begin();
      break_sims_.erase(break_sims_.begin());
    }
  }
  if (at) {
    char what[64];
    std::snprintf(what, sizeof what, "sim %.17g", *at);
    Hold(what);
  }
}

void EventStream::OnRoute(const RouteRecord& r) {
  ++routes_;
  Send({{"type", "route"}, {"record", RecordJson(r, routes_, backend_)}});
  bool hold = false;
  {
    const std::lock_guard<std::mutex> lock(break_mutex_);
    hold = break_routes_.erase(routes_) > 0;
  }
  if (hold) Hold("route " + std::to_string(routes_));
}

void EventStream::OnJudged(const RouteRecord& r) {
  Send({{"type", "judged"}, {"record", RecordJson(r, -1, backend_)}});
}

void EventStream::OnSkip(const control::Skip& s) {
  Send({{"type", "skip"}, {"color", s.color}, {"xy_cm", {s.xy_cm.x(), s.xy_cm.y()}}, {"reason", s.reason}});
}

void EventStream::OnLink(const LinkState& l) {
  Send({{"type", "link"},
        {"t_s", l.time_s},
        {"applied_deg", Degrees(l.applied_deg)},
        {"armed", l.armed},
        {"holding", l.holding},
        {"detached", l.detached},
        {"estop", l.estop},
        {"reset_cause", l.reset_cause},
        {"round_trips", l.round_trips},
        {"last_round_trip_ms", l.last_round_trip_ms},
        {"max_round_trip_ms", l.max_round_trip_ms}});
  if (twin_ && backend_ == Backend::kSerial) SendState(*twin_, false);  // the mirror, posed by now
}

void EventStream::OnPaused(bool paused) {
  if (twin_) SendState(*twin_, true);
  Send({{"type", "paused"}, {"paused", paused}});
}

void EventStream::OnNotice(const std::string& n) { Send({{"type", "notice"}, {"text", n}}); }

void EventStream::OnEnd(const TrialResult& r) {
  if (twin_) SendState(*twin_, true);
  Send({{"type", "end"},
        {"end", ToString(r.end)},
        {"error", r.error},
        {"routes", r.routes.size()},
        {"picked", r.twin.picked},
        {"placed", r.twin.placed},
        {"objects", r.twin.objects},
        {"skipped", r.sorting.skipped.size()},
        {"sim_s", r.sim_s},
        {"wall_s", r.wall_s},
        {"sorted", r.Sorted()}});
}

void EventStream::Hold(const std::string& at) {
  controls_->supervisor.Pause();
  Send({{"type", "held"}, {"at", at}});
}

bool EventStream::Apply(const std::string& line) {
  const std::vector<std::string> w = stream::SplitWords(line);
  control::Supervisor& s = controls_->supervisor;
  auto num = [&](std::size_t i) { return i < w.size() ? Number(w[i]) : std::nullopt; };
  const std::size_t n = w.size();
  if (n == 1 && w[0] == "pause") return s.Pause(), true;
  if (n == 1 && w[0] == "resume") return s.Resume(), true;
  if (n == 1 && w[0] == "stop") return s.Stop(), true;
  if (n == 1 && w[0] == "estop") return s.EmergencyStop(), true;
  if (n == 3 && w[0] == "pick" && num(1) && num(2)) return s.PickNext({*num(1), *num(2)}), true;
  if (n == 4 && w[0] == "jog" && w[1] == "servo" && ServoNamed(w[2]) && num(3)) {
    s.RequestJog({.kind = control::Jog::Kind::kServo, .servo = static_cast<backend::Servo>(*ServoNamed(w[2])),
                  .delta_deg = *num(3)});
    return true;
  }
  if (n == 5 && w[0] == "jog" && w[1] == "s" && num(2) && num(3) && num(4)) {
    s.RequestJog({.kind = control::Jog::Kind::kEndEffector, .delta_B_cm = {*num(2), *num(3), *num(4)}});
    return true;
  }
  if (n == 2 && w[0] == "pace" && num(1) && *num(1) >= 0.0) return controls_->pace = *num(1), true;
  if (n == 3 && w[0] == "break" && w[1] == "route" && num(2) && *num(2) >= 1 && *num(2) == std::floor(*num(2))) {
    const std::lock_guard<std::mutex> lock(break_mutex_);
    break_routes_.insert(static_cast<int>(*num(2)));
    return true;
  }
  if (n == 3 && w[0] == "break" && w[1] == "sim" && num(2) && *num(2) >= 0.0) {
    const std::lock_guard<std::mutex> lock(break_mutex_);
    break_sims_.insert(*num(2));
    return true;
  }
  OnNotice("command '" + line.substr(0, 80) + "' not understood: " + kCommands);
  return false;
}

void EventStream::ReadCommands(int in_fd) {
  std::string pending;
  char buf[4096];
  while (!stop_reading_) {
    pollfd p{in_fd, POLLIN, 0};
    const int ready = ::poll(&p, 1, 100);
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) {
      if (ready < 0) break;
      continue;
    }
    const ssize_t got = ::read(in_fd, buf, sizeof buf);
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) {  // the front end has gone: stop the arm where it is
      controls_->supervisor.EmergencyStop();
      break;
    }
    pending.append(buf, static_cast<std::size_t>(got));
    if (pending.size() > (1u << 16)) pending.erase(0, pending.size() - (1u << 16));  // no line is that long
    for (std::size_t nl; (nl = pending.find('\n')) != std::string::npos;) {
      const std::string line = pending.substr(0, nl);
      pending.erase(0, nl + 1);
      if (!stream::SplitWords(line).empty()) Apply(line);
    }
  }
}

}  // namespace mearm::trial
