#pragma once
/// @file
/// Keeps the twin's simulated time in step with the wall clock at a chosen
/// pace (real time, N× real time), sleeping between physics steps; pace 0
/// runs as fast as the machine goes. Changing the pace, or a pause in which
/// no time passed, starts the count again from now.

#include <atomic>
#include <chrono>

namespace mearm::trial {

class Pacer {
 public:
  /// `pace`: simulated seconds per wall second, read at every step (null or 0: as fast as possible).
  explicit Pacer(const std::atomic<double>* pace) : pace_(pace) {}
  /// After a physics step that reached simulated time `sim_s`.
  void OnStep(double sim_s);

 private:
  using Clock = std::chrono::steady_clock;
  const std::atomic<double>* pace_;
  double anchor_pace_ = 0.0, anchor_sim_s_ = 0.0;
  Clock::time_point anchor_wall_{};
};

}  // namespace mearm::trial
