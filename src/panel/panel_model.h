#pragma once
/// @file
/// What the panel shows, built from a trial's event stream (trial/event_stream.h)
/// on the reader's thread and read by the UI's: one lock, short copies.
/// Nothing here is computed anew: every number is the trial's own.

#include <array>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "stream/wire.h"

namespace mearm::panel {

using Vec3 = std::array<double, 3>;

struct DetectionView {
  std::string color;
  double u_px = 0, v_px = 0;
  int area_px = 0;
  std::array<int, 4> bbox_px{};             ///< x, y, width, height
  std::optional<std::array<double, 2>> xy_cm;  ///< where the controller puts it on the table
};

struct BinView {
  std::string color;
  Vec3 drop_cm{};
  std::vector<std::optional<std::array<double, 2>>> corners_px;  ///< the walls' square, as the camera sees it
};

/// The route under way, at its latest iteration.
struct LiveRoute {
  int route = 0, object = 0, k = 0;
  std::string color, step;
  Vec3 target_cm{}, s_cm{};
  std::optional<Vec3> true_s_cm;
  std::array<double, 5> commanded_deg{}, measured_deg{};
  double error_cm = 0, t_s = 0;
};

struct RouteRow {
  int route = 0, object = 0, iterations = 0;
  std::string color, step, status, object_name, csv;
  Vec3 target_cm{}, err_cm{};
  double start_s = 0, end_s = 0, err_xyz_cm = 0;
  std::optional<bool> success;  ///< sim, hil: lifted / in its bin; serial: cleared (picks)
};

struct LinkView {
  double t_s = 0;
  std::array<double, 5> applied_deg{};
  bool armed = false, holding = false, detached = false, estop = false;
  int reset_cause = 0, round_trips = 0;
  double last_round_trip_ms = 0, max_round_trip_ms = 0;
};

struct EndView {
  std::string end, error;
  int routes = 0, picked = 0, placed = 0, objects = 0, skipped = 0;
  double sim_s = 0, wall_s = 0;
  bool sorted = false;
};

/// Counts of one colour: picks that lifted their object, places that left it in its bin.
struct Totals {
  int picked = 0, placed = 0;
};

struct PanelState {
  bool started = false;
  std::string scene, backend;
  int model_version = 0;  ///< the twin's compiled model: PanelModel::Model()
  std::vector<double> qpos;
  double sim_s = 0;
  Vec3 s_cm{};
  int state_version = 0;
  int frame_w = 0, frame_h = 0, frame_version = 0, frames = 0;
  std::vector<DetectionView> detections;
  std::optional<std::array<int, 4>> roi_px;
  std::vector<BinView> bins;
  std::optional<LiveRoute> live;
  /// The error against the target at each iteration, one series a route (index route − 1).
  std::vector<std::vector<float>> error_series;
  std::vector<Vec3> path_s_cm;  ///< `s` at each iteration of the live route (the physics' where known)
  std::vector<RouteRow> routes;
  std::vector<std::string> skips, notices;  ///< the latest last (the last 50)
  int notice_count = 0;                     ///< every notice so far
  std::optional<LinkView> link;
  bool paused = false;
  std::vector<std::string> held;  ///< breakpoints reached, in order
  std::optional<EndView> end;
  std::string stream_error;       ///< the stream broke: why
  /// Totals by colour name.
  std::vector<std::pair<std::string, Totals>> totals;
  Totals& TotalsOf(const std::string& color);
};

class PanelModel {
 public:
  /// One message of the stream; a malformed one sets stream_error.
  void Apply(const stream::Message& m);
  /// Forgets everything (a new trial).
  void Reset();
  /// The stream broke or ended early.
  void SetStreamError(const std::string& why);
  /// A copy of the state (without the frame's and the model's bytes).
  PanelState State() const;
  /// The latest camera frame's BGR bytes (frame_w × frame_h × 3).
  std::vector<unsigned char> Frame() const;
  /// The twin's compiled model (MuJoCo's MJB), empty before the start.
  std::vector<unsigned char> Model() const;
  /// Runs f(const PanelState&) under the lock.
  template <typename F>
  auto Read(F f) const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return f(state_);
  }

 private:
  void ApplyLocked(const stream::Message& m);
  mutable std::mutex mutex_;
  PanelState state_;
  std::vector<unsigned char> frame_bgr_, model_mjb_;
};

}  // namespace mearm::panel
