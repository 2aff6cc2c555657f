#pragma once
/// @file
/// A trial served to a front end (mearm-panel) over two pipes: every
/// observer event out as a stream::Message, commands in as lines.
///
/// Out (header "type"): start (the twin's compiled model as MJB bytes),
/// frame (BGR bytes, the detections with their table points), iteration,
/// state (the twin's qpos, at most `state_hz` a wall second), route, judged,
/// skip, link, paused, notice, held (a breakpoint), end.
/// In: pause | resume | stop | estop | pick X_CM Y_CM | jog servo N DEG |
/// jog s DX DY DZ | pace P | break route N | break sim T. A line it cannot
/// read is answered with a notice naming it; the end of the input (the
/// front end gone) is an emergency stop.

#include <atomic>
#include <chrono>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>

#include "control/sorting_controller.h"
#include "stream/wire.h"
#include "trial/observer.h"
#include "trial/run_trial.h"

namespace mearm::trial {

class EventStream : public TrialObserver {
 public:
  /// Writes to `out_fd`; reads commands from `in_fd` (−1: none) on its own
  /// thread into `controls`.
  EventStream(int out_fd, int in_fd, TrialControls* controls, Backend backend, double state_hz = 60.0);
  ~EventStream() override;
  EventStream(const EventStream&) = delete;
  EventStream& operator=(const EventStream&) = delete;

  /// One command line, as the reader thread applies it; false (and a notice)
  /// when it is not a command.
  bool Apply(const std::string& line);

  void OnStart(const std::string& scene, sim::Twin& twin) override;
  void OnController(const ControllerView& view) override;
  void OnFrame(const cv::Mat& bgr, const std::vector<vision::Detection>& found) override;
  void OnIteration(const IterationEvent& e) override;
  void OnStep(const sim::Twin& twin) override;
  void OnRoute(const RouteRecord& r) override;
  void OnJudged(const RouteRecord& r) override;
  void OnSkip(const control::Skip& s) override;
  void OnLink(const LinkState& l) override;
  void OnPaused(bool paused) override;
  void OnNotice(const std::string& n) override;
  void OnEnd(const TrialResult& r) override;

 private:
  void Send(nlohmann::json header, const void* bytes = nullptr, std::size_t size = 0);
  void SendState(const sim::Twin& twin, bool force);
  void Hold(const std::string& at);
  void ReadCommands(int in_fd);

  std::mutex write_mutex_;  // the trial's thread and the reader's notices
  stream::Writer writer_;
  bool broken_ = false;     // the front end has gone: nothing more is written
  TrialControls* controls_;
  Backend backend_;
  std::chrono::steady_clock::duration state_period_;
  std::chrono::steady_clock::time_point last_state_{};
  const sim::Twin* twin_ = nullptr;
  control::SortingController::Projector projector_;
  int routes_ = 0;
  std::mutex break_mutex_;
  std::set<int> break_routes_;
  std::set<double> break_sims_;
  std::atomic<bool> stop_reading_{false};
  std::thread reader_;
};

}  // namespace mearm::trial
