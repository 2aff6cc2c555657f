#include "panel/panel_model.h"

#include <cmath>

namespace mearm::panel {

namespace {

using nlohmann::json;

Vec3 ToVec3(const json& j) { return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()}; }

std::array<double, 5> ToDegrees(const json& j) {
  std::array<double, 5> d{};
  for (std::size_t i = 0; i < d.size(); ++i) d[i] = j.at(i).get<double>();
  return d;
}

std::optional<std::array<double, 2>> ToPoint(const json& j) {
  if (j.is_null()) return std::nullopt;
  return std::array<double, 2>{j.at(0).get<double>(), j.at(1).get<double>()};
}

RouteRow ToRow(const json& r) {
  RouteRow row;
  row.route = r.value("route", 0);
  row.object = r.at("object").get<int>();
  row.iterations = r.at("iterations").get<int>();
  row.color = r.at("color").get<std::string>();
  row.step = r.at("step").get<std::string>();
  row.status = r.at("status").get<std::string>();
  row.object_name = r.at("object_name").get<std::string>();
  row.csv = r.at("csv").get<std::string>();
  row.target_cm = ToVec3(r.at("target_cm"));
  row.err_cm = ToVec3(r.at("err_cm"));
  row.start_s = r.at("start_s").get<double>();
  row.end_s = r.at("end_s").get<double>();
  row.err_xyz_cm = std::sqrt(row.err_cm[0] * row.err_cm[0] + row.err_cm[1] * row.err_cm[1] + row.err_cm[2] * row.err_cm[2]);
  const json& success = r.contains("cleared") && !r["cleared"].is_null() ? r["cleared"] : r.at("success");
  if (!success.is_null()) row.success = success.get<bool>();
  return row;
}

DetectionView ToDetection(const json& d) {
  DetectionView v;
  v.color = d.at("color").get<std::string>();
  v.u_px = d.at("u_px").get<double>();
  v.v_px = d.at("v_px").get<double>();
  v.area_px = d.at("area_px").get<int>();
  for (std::size_t i = 0; i < 4; ++i) v.bbox_px[i] = d.at("bbox_px").at(i).get<int>();
  if (d.contains("xy_cm")) v.xy_cm = ToPoint(d["xy_cm"]);
  return v;
}

template <typename T>
void KeepLast(std::vector<T>* v, std::size_t n) {
  if (v->size() > n) v->erase(v->begin(), v->end() - static_cast<std::ptrdiff_t>(n));
}

}  // namespace

Totals& PanelState::TotalsOf(const std::string& color) {
  for (auto& [name, t] : totals) {
    if (name == color) return t;
  }
  totals.emplace_back(color, Totals{});
  return totals.back().second;
}

void PanelModel::Apply(const stream::Message& m) {
  const std::lock_guard<std::mutex> lock(mutex_);
  try {
    ApplyLocked(m);
  } catch (const json::exception& e) {
    if (state_.stream_error.empty()) state_.stream_error = "event stream: a '" + m.type() + "' message the panel cannot read (" + e.what() + ")";
  }
}

void PanelModel::Reset() {
  const std::lock_guard<std::mutex> lock(mutex_);
  state_ = PanelState{};
  frame_bgr_.clear();
  model_mjb_.clear();
}

void PanelModel::SetStreamError(const std::string& why) {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (state_.stream_error.empty()) state_.stream_error = why;
}

PanelState PanelModel::State() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return state_;
}

std::vector<unsigned char> PanelModel::Frame() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return frame_bgr_;
}

std::vector<unsigned char> PanelModel::Model() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return model_mjb_;
}

void PanelModel::ApplyLocked(const stream::Message& m) {
  PanelState& s = state_;
  const json& h = m.header;
  const std::string type = m.type();
  if (type == "start") {
    s.started = true;
    s.scene = h.at("scene").get<std::string>();
    s.backend = h.at("backend").get<std::string>();
    model_mjb_ = m.bytes;
    ++s.model_version;
  } else if (type == "controller") {
    s.roi_px.reset();
    if (!h.at("roi_px").is_null()) {
      std::array<int, 4> r{};
      for (std::size_t i = 0; i < 4; ++i) r[i] = h["roi_px"].at(i).get<int>();
      s.roi_px = r;
    }
    s.bins.clear();
    for (const json& b : h.at("bins")) {
      BinView v;
      v.color = b.at("color").get<std::string>();
      v.drop_cm = ToVec3(b.at("drop_cm"));
      for (const json& c : b.at("corners_px")) v.corners_px.push_back(ToPoint(c));
      s.bins.push_back(std::move(v));
    }
  } else if (type == "state") {
    s.sim_s = h.at("t_s").get<double>();
    s.qpos = h.at("qpos").get<std::vector<double>>();
    s.s_cm = ToVec3(h.at("s_cm"));
    ++s.state_version;
  } else if (type == "frame") {
    const int w = h.at("w").get<int>(), hh = h.at("h").get<int>();
    if (w <= 0 || hh <= 0 || m.bytes.size() != static_cast<std::size_t>(w) * static_cast<std::size_t>(hh) * 3) {
      throw json::other_error::create(501, "a frame's bytes are not w x h x 3", &h);
    }
    s.frame_w = w;
    s.frame_h = hh;
    frame_bgr_ = m.bytes;
    s.detections.clear();
    for (const json& d : h.at("detections")) s.detections.push_back(ToDetection(d));
    ++s.frame_version;
    ++s.frames;
  } else if (type == "iteration") {
    LiveRoute r;
    r.route = h.at("route").get<int>();
    r.object = h.at("object").get<int>();
    r.k = h.at("k").get<int>();
    r.color = h.at("color").get<std::string>();
    r.step = h.at("step").get<std::string>();
    r.target_cm = ToVec3(h.at("target_cm"));
    r.s_cm = ToVec3(h.at("s_cm"));
    if (h.contains("true_s_cm")) r.true_s_cm = ToVec3(h["true_s_cm"]);
    r.commanded_deg = ToDegrees(h.at("commanded_deg"));
    r.measured_deg = ToDegrees(h.at("measured_deg"));
    r.error_cm = h.at("error_cm").get<double>();
    r.t_s = h.at("t_s").get<double>();
    if (!s.live || s.live->route != r.route) s.path_s_cm.clear();
    s.path_s_cm.push_back(r.true_s_cm.value_or(r.s_cm));
    if (r.route >= 1 && r.route <= 100000) {
      if (s.error_series.size() < static_cast<std::size_t>(r.route)) s.error_series.resize(static_cast<std::size_t>(r.route));
      s.error_series[static_cast<std::size_t>(r.route - 1)].push_back(static_cast<float>(r.error_cm));
    }
    s.live = r;
  } else if (type == "route") {
    s.routes.push_back(ToRow(h.at("record")));
  } else if (type == "judged") {
    RouteRow judged = ToRow(h.at("record"));
    for (auto it = s.routes.rbegin(); it != s.routes.rend(); ++it) {
      if (it->start_s == judged.start_s && it->step == judged.step && it->object == judged.object) {
        judged.route = it->route;
        *it = judged;
        if (judged.success.value_or(false)) {
          Totals& t = s.TotalsOf(judged.color);
          (judged.step == "pick" ? t.picked : t.placed) += 1;
        }
        break;
      }
    }
  } else if (type == "skip") {
    s.skips.push_back(h.at("color").get<std::string>() + ": " + h.at("reason").get<std::string>());
    KeepLast(&s.skips, 50);
  } else if (type == "notice") {
    s.notices.push_back(h.at("text").get<std::string>());
    ++s.notice_count;
    KeepLast(&s.notices, 50);
  } else if (type == "link") {
    LinkView l;
    l.t_s = h.at("t_s").get<double>();
    l.applied_deg = ToDegrees(h.at("applied_deg"));
    l.armed = h.at("armed").get<bool>();
    l.holding = h.at("holding").get<bool>();
    l.detached = h.at("detached").get<bool>();
    l.estop = h.at("estop").get<bool>();
    l.reset_cause = h.at("reset_cause").get<int>();
    l.round_trips = h.at("round_trips").get<int>();
    l.last_round_trip_ms = h.at("last_round_trip_ms").get<double>();
    l.max_round_trip_ms = h.at("max_round_trip_ms").get<double>();
    s.link = l;
  } else if (type == "paused") {
    s.paused = h.at("paused").get<bool>();
  } else if (type == "held") {
    s.held.push_back(h.at("at").get<std::string>());
  } else if (type == "end") {
    EndView e;
    e.end = h.at("end").get<std::string>();
    e.error = h.at("error").get<std::string>();
    e.routes = h.at("routes").get<int>();
    e.picked = h.at("picked").get<int>();
    e.placed = h.at("placed").get<int>();
    e.objects = h.at("objects").get<int>();
    e.skipped = h.at("skipped").get<int>();
    e.sim_s = h.at("sim_s").get<double>();
    e.wall_s = h.at("wall_s").get<double>();
    e.sorted = h.at("sorted").get<bool>();
    s.end = e;
    s.paused = false;
  }
  // Unknown types are a newer trial's: skipped.
}

}  // namespace mearm::panel
