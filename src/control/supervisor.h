#pragma once
/// @file
/// What other threads ask of a running sorting controller: pause and resume,
/// a graceful stop, an emergency stop, the object to pick next, and jogs of
/// a joint or of `s` while paused. Thread-safe; the controller polls it
/// between its control steps, and the emergency stop reaches the backend's
/// waits through its abort flag (a lock-free atomic, so a signal handler may
/// raise it too).

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <optional>

#include <Eigen/Core>

#include "backend/arm_backend.h"

namespace mearm::control {

/// A move asked for while paused: one servo by degrees, or `s` by a step in
/// the base frame.
struct Jog {
  enum class Kind { kServo, kEndEffector };
  Kind kind = Kind::kServo;
  backend::Servo servo = backend::Servo::kBase;          ///< kServo
  double delta_deg = 0.0;                              ///< kServo
  Eigen::Vector3d delta_B_cm = Eigen::Vector3d::Zero();  ///< kEndEffector: Δs in B
};

class Supervisor {
 public:
  /// Holds at the next control step: the twin's time stands still; a board
  /// keeps getting the last targets (it neither holds nor detaches).
  void Pause();
  void Resume();
  bool paused() const;
  /// Finish the object in hand (its pick and place), go home, disarm.
  void Stop();
  bool stop_requested() const { return stop_.load(); }
  /// Servos stop where they are, now; the trial ends.
  void EmergencyStop();
  bool emergency_stop_requested() const { return estop_.load(); }
  /// The same from a signal handler: only the lock-free flag is raised.
  void RaiseEmergencyStopFromSignal() noexcept { estop_.store(true); }
  /// The flag a backend's waits check (ArmBackend::SetAbortFlag).
  const std::atomic<bool>* abort_flag() const { return &estop_; }
  /// The object nearest this table point is picked next (within 2 cm).
  void PickNext(const Eigen::Vector2d& xy_B_cm);
  /// Queued for the next pause (refused by the controller unless paused).
  void RequestJog(const Jog& jog);

  // The controller's side.
  std::optional<Eigen::Vector2d> TakePickNext();
  std::optional<Jog> TakeJog();
  /// While paused with nothing to do: blocks up to `timeout` or until a
  /// resume, a jog, a stop or an emergency stop comes.
  void WaitWhilePaused(std::chrono::milliseconds timeout);

 private:
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  bool paused_ = false;
  std::atomic<bool> stop_{false}, estop_{false};
  std::optional<Eigen::Vector2d> pick_next_;
  std::deque<Jog> jogs_;
};

}  // namespace mearm::control
