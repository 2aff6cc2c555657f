#pragma once
/// @file
/// What a trial reports as it happens, to whoever watches: the console, a
/// video, a recording, a panel. Every call comes from the trial's own thread,
/// in order; an observer must not block it for long (copy what it needs).

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "control/sorting_controller.h"
#include "trial/route_record.h"
#include "vision/detector.h"
#include "vision/projection.h"

namespace mearm::sim {
class Twin;
}

namespace mearm::trial {

struct TrialResult;

/// The link to a board (hil, serial), at every STATE it sends.
struct LinkState {
  double time_s = 0.0;                   ///< backend time
  backend::ServoDegrees applied_deg{};   ///< the pulses applied, in degrees
  bool armed = false, holding = false, detached = false, estop = false;
  int reset_cause = 0;                   ///< MCUSR at the board's last reset (HELLO)
  int round_trips = 0;
  double last_round_trip_ms = 0.0, max_round_trip_ms = 0.0;
};

/// One control period, with where the twin's `s` really is (sim, hil).
struct IterationEvent {
  control::Iteration iteration;
  std::optional<Eigen::Vector3d> true_s_cm;  ///< the physics' `s` (sim, hil)
};

/// How the controller sees the table: its pixel-to-table map, the camera it
/// believes in, the detector's region of interest, its options (the bins).
struct ControllerView {
  control::SortingController::Projector projector;
  vision::PinholeCamera camera;
  std::optional<cv::Rect> roi_px;  ///< detections outside are ignored
  control::SortingOptions options;
};

class TrialObserver {
 public:
  virtual ~TrialObserver() = default;
  /// The cell is loaded, nothing has moved: its name and the twin (the
  /// simulated cell, or the one mirroring the real arm). An observer may keep
  /// the twin to read it, and to pose it in OnEnd; never change it before.
  virtual void OnStart(const std::string& /*scene*/, sim::Twin& /*twin*/) {}
  /// Right after OnStart: how the controller sees the table, to place what a
  /// frame shows as it does.
  virtual void OnController(const ControllerView&) {}
  /// Every frame the controller reads, with its detections.
  virtual void OnFrame(const cv::Mat& /*bgr*/, const std::vector<vision::Detection>& /*found*/) {}
  /// Every control period of every route.
  virtual void OnIteration(const IterationEvent&) {}
  /// Every physics step of the twin (sim, hil): the cell's state right now.
  virtual void OnStep(const sim::Twin&) {}
  /// A route has ended: the record as far as known (its success may follow).
  virtual void OnRoute(const RouteRecord&) {}
  /// A route's success (or a pick's `cleared`) is known.
  virtual void OnJudged(const RouteRecord&) {}
  virtual void OnSkip(const control::Skip&) {}
  /// The board's every STATE (hil, serial); the mirroring twin is posed by then.
  virtual void OnLink(const LinkState&) {}
  virtual void OnPaused(bool /*paused*/) {}
  /// A request acted on or refused (a jog, a chosen object), in words.
  virtual void OnNotice(const std::string&) {}
  /// The trial is over (its outputs not yet written).
  virtual void OnEnd(const TrialResult&) {}
};

/// Passes every event to each of a list of observers, in order.
class ObserverList : public TrialObserver {
 public:
  void Add(TrialObserver* o) {
    if (o) observers_.push_back(o);
  }
  bool empty() const { return observers_.empty(); }
  void OnStart(const std::string& s, sim::Twin& t) override { Each([&](TrialObserver* o) { o->OnStart(s, t); }); }
  void OnController(const ControllerView& v) override { Each([&](TrialObserver* o) { o->OnController(v); }); }
  void OnFrame(const cv::Mat& f, const std::vector<vision::Detection>& d) override {
    Each([&](TrialObserver* o) { o->OnFrame(f, d); });
  }
  void OnIteration(const IterationEvent& e) override { Each([&](TrialObserver* o) { o->OnIteration(e); }); }
  void OnStep(const sim::Twin& t) override { Each([&](TrialObserver* o) { o->OnStep(t); }); }
  void OnRoute(const RouteRecord& r) override { Each([&](TrialObserver* o) { o->OnRoute(r); }); }
  void OnJudged(const RouteRecord& r) override { Each([&](TrialObserver* o) { o->OnJudged(r); }); }
  void OnSkip(const control::Skip& s) override { Each([&](TrialObserver* o) { o->OnSkip(s); }); }
  void OnLink(const LinkState& l) override { Each([&](TrialObserver* o) { o->OnLink(l); }); }
  void OnPaused(bool p) override { Each([&](TrialObserver* o) { o->OnPaused(p); }); }
  void OnNotice(const std::string& n) override { Each([&](TrialObserver* o) { o->OnNotice(n); }); }
  void OnEnd(const TrialResult& r) override { Each([&](TrialObserver* o) { o->OnEnd(r); }); }

 private:
  template <typename F>
  void Each(F f) {
    for (TrialObserver* o : observers_) f(o);
  }
  std::vector<TrialObserver*> observers_;
};

}  // namespace mearm::trial
