#include "trial/pacer.h"

#include <thread>

namespace mearm::trial {

void Pacer::OnStep(double sim_s) {
  const double pace = pace_ ? pace_->load(std::memory_order_relaxed) : 0.0;
  if (!(pace > 0.0)) {
    anchor_pace_ = 0.0;
    return;
  }
  const Clock::time_point now = Clock::now();
  const auto due = [&] {
    return anchor_wall_ + std::chrono::duration_cast<Clock::duration>(
                              std::chrono::duration<double>((sim_s - anchor_sim_s_) / pace));
  };
  // A new pace, or far behind (a pause, a slow frame): count from here.
  if (pace != anchor_pace_ || now - due() > std::chrono::milliseconds(100)) {
    anchor_pace_ = pace;
    anchor_sim_s_ = sim_s;
    anchor_wall_ = now;
    return;
  }
  const Clock::time_point when = due();
  if (when - now > std::chrono::microseconds(500)) std::this_thread::sleep_until(when);
}

}  // namespace mearm::trial
