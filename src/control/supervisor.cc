#include "control/supervisor.h"

namespace mearm::control {

void Supervisor::Pause() {
  const std::lock_guard<std::mutex> lock(mutex_);
  paused_ = true;
  changed_.notify_all();
}

void Supervisor::Resume() {
  const std::lock_guard<std::mutex> lock(mutex_);
  paused_ = false;
  changed_.notify_all();
}

bool Supervisor::paused() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return paused_;
}

void Supervisor::Stop() {
  const std::lock_guard<std::mutex> lock(mutex_);
  stop_ = true;
  changed_.notify_all();
}

void Supervisor::EmergencyStop() {
  const std::lock_guard<std::mutex> lock(mutex_);
  estop_ = true;
  changed_.notify_all();
}

void Supervisor::PickNext(const Eigen::Vector2d& xy_B_cm) {
  const std::lock_guard<std::mutex> lock(mutex_);
  pick_next_ = xy_B_cm;
}

void Supervisor::RequestJog(const Jog& jog) {
  const std::lock_guard<std::mutex> lock(mutex_);
  jogs_.push_back(jog);
  changed_.notify_all();
}

std::optional<Eigen::Vector2d> Supervisor::TakePickNext() {
  const std::lock_guard<std::mutex> lock(mutex_);
  std::optional<Eigen::Vector2d> out;
  out.swap(pick_next_);
  return out;
}

std::optional<Jog> Supervisor::TakeJog() {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (jogs_.empty()) return std::nullopt;
  const Jog jog = jogs_.front();
  jogs_.pop_front();
  return jog;
}

void Supervisor::WaitWhilePaused(std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait_for(lock, timeout, [this] { return !paused_ || !jogs_.empty() || stop_ || estop_; });
}

}  // namespace mearm::control
