#include "serial/serial_backend.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <thread>

namespace mearm::serial {

namespace {

class WallClock : public LinkClock {
 public:
  double Now() override {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  }
  void Sleep(double dt_s) override { std::this_thread::sleep_for(std::chrono::duration<double>(dt_s)); }
};

}  // namespace

std::unique_ptr<LinkClock> MakeWallClock() { return std::make_unique<WallClock>(); }

void JointCalibration::Validate() const {
  if (!(center_us >= 500 && center_us <= 2500)) throw std::invalid_argument("center_us must be a pulse in 500..2500 us");
  if (!(us_per_deg > 1 && us_per_deg < 30)) throw std::invalid_argument("us_per_deg must be in (1, 30) us a degree");
  if (direction != 1 && direction != -1) throw std::invalid_argument("direction must be 1 or -1");
  if (!std::isfinite(center_deg)) throw std::invalid_argument("center_deg must be a finite number");
}

std::array<JointCalibration, backend::kServoCount> DefaultCalibration() {
  std::array<JointCalibration, backend::kServoCount> c;
  c[backend::Index(backend::Servo::kBase)].center_deg = 90;
  c[backend::Index(backend::Servo::kShoulder)].center_deg = 90;
  c[backend::Index(backend::Servo::kElbow)].center_deg = -90;
  c[backend::Index(backend::Servo::kGripperPitch)].center_deg = 0;
  c[backend::Index(backend::Servo::kGripper)].center_deg = 30;
  return c;
}

std::string StatusName(uint8_t status) {
  switch (status) {
    case MEARM_STATUS_OK: return "ok";
    case MEARM_STATUS_CLAMPED: return "clamped";
    case MEARM_STATUS_NOT_ARMED: return "not armed";
    case MEARM_STATUS_ESTOPPED: return "emergency-stopped (reset the board)";
    case MEARM_STATUS_BAD_PAYLOAD: return "bad payload";
    case MEARM_STATUS_UNKNOWN_TYPE: return "unknown message type";
    case MEARM_STATUS_NO_TARGET: return "no target yet (SET_JOINTS before ARM)";
    default: return "status " + std::to_string(status);
  }
}

SerialBackend::SerialBackend(std::string port, std::array<JointCalibration, backend::kServoCount> calibration,
                             SerialOptions options, LinkClock* clock)
    : port_path_(std::move(port)), cal_(calibration), options_(options) {
  if (!clock) own_clock_ = MakeWallClock();
  clock_ = clock ? clock : own_clock_.get();
}

SerialBackend::~SerialBackend() {
  if (armed_ && port_) {
    try {
      SendFrame(MEARM_MSG_DISARM, nullptr, 0);
    } catch (...) {
    }
  }
}

void SerialBackend::SendFrame(uint8_t type, const uint8_t* payload, uint8_t length) {
  uint8_t frame[MEARM_MAX_FRAME];
  const size_t n = mearm_frame_encode(type, seq_++, payload, length, frame, sizeof frame);
  port_->Write(std::vector<uint8_t>(frame, frame + n));
  ++stats_.frames_sent;
}

void SerialBackend::Pump(double wait_s) {
  const double until = clock_->Now() + wait_s;
  for (;;) {
    for (uint8_t b : port_->Read(0)) {
      if (b != 0) {
        if (rx_.size() < 4 * MEARM_MAX_FRAME) rx_.push_back(b);
        continue;
      }
      mearm_packet p;
      if (mearm_frame_decode(rx_.data(), rx_.size(), &p) == MEARM_DECODE_OK) {
        if (p.type == MEARM_MSG_STATE && mearm_state_unpack(&p, &state_)) {
          have_state_ = true;
          ++stats_.states;
          if (state_hook_) state_hook_(state_, clock_->Now() - t0_);
        } else {
          packets_.push_back(p);
        }
      } else if (!rx_.empty()) {
        ++stats_.bad_frames;
      }
      rx_.clear();
    }
    if (!packets_.empty() || clock_->Now() >= until) return;
    clock_->Sleep(std::min(options_.poll_s, std::max(0.0, until - clock_->Now())));
  }
}

bool SerialBackend::NextPacket(mearm_packet* p) {
  if (packets_.empty()) return false;
  *p = packets_.front();
  packets_.pop_front();
  return true;
}

void SerialBackend::Connect() {
  port_ = std::make_unique<SerialPort>(port_path_, options_.baud);  // opening resets an Uno
  t0_ = clock_->Now();
  const double deadline = t0_ + options_.hello_timeout_s;
  const double request_at = t0_ + options_.hello_request_s;
  bool requested = false;
  mearm_packet p;
  for (;;) {
    const double until = requested ? deadline : std::min(deadline, request_at);
    Pump(std::max(0.0, until - clock_->Now()));
    bool got = false;
    while (NextPacket(&p)) {
      if (mearm_hello_unpack(&p, &hello_)) got = true;
    }
    if (got) break;
    if (!requested && clock_->Now() >= request_at) {
      SendFrame(MEARM_MSG_HELLO, nullptr, 0);
      requested = true;
    }
    if (clock_->Now() >= deadline) {
      port_.reset();
      throw SerialError(port_path_ + ": the board said nothing within " + std::to_string(options_.hello_timeout_s).substr(0, 3) +
                        " s: is the mearm firmware flashed (README: avrdude), and is this the right --port?");
    }
  }
  if (hello_.protocol_version != MEARM_PROTOCOL_VERSION) {
    const int theirs = hello_.protocol_version;
    port_.reset();
    throw SerialError(port_path_ + ": the firmware speaks protocol " + std::to_string(theirs) + ", this host " +
                      std::to_string(MEARM_PROTOCOL_VERSION) + ": flash the firmware of this build (README: avrdude)");
  }
  if (hello_.joint_count != backend::kServoCount) {
    port_.reset();
    throw SerialError(port_path_ + ": the firmware drives " + std::to_string(hello_.joint_count) + " servos, the arm has 5");
  }
}

mearm_ack SerialBackend::Exchange(uint8_t type, const uint8_t* payload, uint8_t length, const char* what) {
  if (!port_) throw SerialError(std::string("serial backend: ") + what + " before Connect()");
  for (int attempt = 0; attempt <= options_.retries; ++attempt) {
    if (attempt > 0) ++stats_.retries;
    const uint8_t seq = seq_;
    const double sent = clock_->Now();
    SendFrame(type, payload, length);
    const double deadline = sent + options_.ack_timeout_s;
    while (clock_->Now() < deadline) {
      Pump(deadline - clock_->Now());
      mearm_packet p;
      while (NextPacket(&p)) {
        mearm_ack a;
        if (!mearm_ack_unpack(&p, &a) || a.seq != seq) continue;  // a stale answer
        const double rt = clock_->Now() - sent;
        stats_.last_round_trip_s = rt;
        stats_.max_round_trip_s = std::max(stats_.max_round_trip_s, rt);
        stats_.sum_round_trip_s += rt;
        ++stats_.round_trips;
        if (p.type == MEARM_MSG_NACK) {
          ++stats_.nacks;
          throw SerialError(port_path_ + ": the firmware refused " + what + ": " + StatusName(a.status));
        }
        ++stats_.acks;
        return a;
      }
    }
    ++stats_.timeouts;
  }
  throw SerialError(port_path_ + ": no answer to " + what + " after " + std::to_string(options_.retries + 1) +
                    " tries: is the board still connected?");
}

backend::ServoDegrees SerialBackend::Send(const backend::ServoDegrees& target_deg) {
  if (!armed_) throw backend::BackendError("serial backend: Send() while disarmed: call Arm() first");
  mearm_set_joints s;
  backend::ServoDegrees applied{};
  for (int i = 0; i < backend::kServoCount; ++i) {
    const double us = std::clamp(std::round(cal_[i].ToUs(target_deg[i])), static_cast<double>(hello_.pulse_min_us[i]),
                                 static_cast<double>(hello_.pulse_max_us[i]));
    s.pulse_us[i] = static_cast<uint16_t>(us);
    applied[i] = cal_[i].ToDeg(us);
  }
  SendJoints(s);
  commanded_deg_ = applied;
  return applied;
}

void SerialBackend::SendJoints(const mearm_set_joints& pulses) {
  uint8_t payload[MEARM_SET_JOINTS_BYTES];
  Exchange(MEARM_MSG_SET_JOINTS, payload, mearm_set_joints_pack(&pulses, payload), "SET_JOINTS");
  last_joints_ = pulses;
  last_joints_s_ = clock_->Now();
}

void SerialBackend::Arm(const backend::ServoDegrees& hold_deg) {
  if (!port_) throw backend::BackendError("serial backend: Arm() before Connect()");
  armed_ = true;  // Send's precondition; undone if the firmware refuses
  try {
    Send(hold_deg);
    Exchange(MEARM_MSG_ARM, nullptr, 0, "ARM");
  } catch (...) {
    armed_ = false;
    throw;
  }
}

void SerialBackend::Disarm() {
  if (!port_) return;
  Exchange(MEARM_MSG_DISARM, nullptr, 0, "DISARM");
  armed_ = false;
}

void SerialBackend::EmergencyStop() {
  if (!port_) return;
  Exchange(MEARM_MSG_ESTOP, nullptr, 0, "ESTOP");
  armed_ = false;
  // The next STATE shows the stop (for the record and a mirroring twin).
  const int states = stats_.states;
  const double until = clock_->Now() + 0.15;
  while (stats_.states == states && clock_->Now() < until) Pump(0.01);
}

void SerialBackend::Wait(double dt_s) {
  const double until = clock_->Now() + dt_s;
  while (clock_->Now() < until) {
    CheckAbort();  // at least once a servo frame (20 ms)
    // Armed, the targets go out again every servo frame (a keep-alive).
    if (armed_ && clock_->Now() - last_joints_s_ >= options_.stream_period_s) SendJoints(last_joints_);
    const double next = armed_ ? std::min(until, last_joints_s_ + options_.stream_period_s) : until;
    Pump(std::max(0.0, next - clock_->Now()));
    mearm_packet p;
    while (NextPacket(&p)) {
    }  // late answers: nothing waits for them now
  }
}

backend::ServoDegrees SerialBackend::AppliedDegrees(const mearm_state& state) const {
  backend::ServoDegrees deg{};
  for (int i = 0; i < backend::kServoCount; ++i) deg[i] = cal_[i].ToDeg(state.applied_us[i]);
  return deg;
}

backend::ServoReadback SerialBackend::Read() const {
  backend::ServoReadback r;
  r.commanded_deg = commanded_deg_;
  r.measured_deg = have_state_ ? AppliedDegrees(state_) : commanded_deg_;
  r.time_s = clock_->Now() - t0_;
  return r;
}

}  // namespace mearm::serial
