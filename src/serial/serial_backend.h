#pragma once
/// @file
/// The `serial` backend: the controller's servo commands as SET_JOINTS
/// frames to the Uno firmware (src/protocol/protocol.h), through any port a
/// SerialPort opens — the board's /dev/ttyACM0, or the pty of the simavr
/// harness (`hil`), unchanged.

#include <array>
#include <deque>
#include <functional>
#include <memory>
#include <string>

#include "backend/arm_backend.h"
#include "core/name_value.h"
#include "protocol/protocol.h"
#include "serial/serial_port.h"

namespace mearm::serial {

/// One servo: pulse_us = center_us + direction · us_per_deg · (deg − center_deg).
struct JointCalibration {
  double center_deg = 90.0;
  double center_us = 1500.0;
  double us_per_deg = 10.0;
  int direction = 1;  ///< +1 or −1 (a servo mounted the other way round)
  double ToUs(double deg) const { return center_us + direction * us_per_deg * (deg - center_deg); }
  double ToDeg(double us) const { return center_deg + (us - center_us) / (direction * us_per_deg); }
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(MEARM_NVP(center_deg));
    a->Visit(MEARM_NVP(center_us));
    a->Visit(MEARM_NVP(us_per_deg));
    a->Visit(MEARM_NVP(direction));
  }
  /// Throws std::invalid_argument naming the field: a pulse of 500..2500 µs,
  /// 1..30 µs a degree, direction ±1.
  void Validate() const;
};

/// Every servo's calibration (models/mearm/servo_calibration.yaml: `joints`).
struct ServoCalibration {
  std::array<JointCalibration, backend::kServoCount> joints{};
  template <typename Archive>
  void Serialize(Archive* a) {
    for (int i = 0; i < backend::kServoCount; ++i) a->Visit(Nvp(backend::kServoNames[i], &joints[i]));
  }
};

/// The MeArm's servos, 10 µs a degree (1 µs = 0.1°), centred mid-travel:
/// θ1 90°, θ2 90°, θ3 −90°, gripper pitch 0°, gripper 30° at 1500 µs.
std::array<JointCalibration, backend::kServoCount> DefaultCalibration();

/// Where the backend's time comes from: the wall clock on hardware; the
/// simulated clock of the firmware and the twin under `hil`.
class LinkClock {
 public:
  virtual ~LinkClock() = default;
  virtual double Now() = 0;
  /// Lets dt_s pass (the wall clock sleeps; the hil clock runs the simulation).
  virtual void Sleep(double dt_s) = 0;
};
std::unique_ptr<LinkClock> MakeWallClock();

struct SerialOptions {
  int baud = 115200;
  double hello_timeout_s = 3.0;  ///< the Uno resets when the port opens, then says HELLO
  /// Still silent this long after opening (a board that did not reset: a
  /// clone without auto-reset, or the virtual board of `mearm board`), the
  /// host asks for HELLO. After the bootloader's ~1 s, so that it goes to the firmware.
  double hello_request_s = 1.5;
  double ack_timeout_s = 0.1;
  int retries = 3;
  double poll_s = 0.001;         ///< how often the link is read while waiting
  /// While armed, the last targets are sent again whenever this long has
  /// passed without a frame (the servo frame): waits longer than the
  /// firmware's 250 ms hold timeout are not mistaken for a lost link.
  double stream_period_s = 0.02;
};

/// What the link has seen (for the report and the benchmarks).
struct LinkStats {
  int frames_sent = 0, acks = 0, nacks = 0, retries = 0, timeouts = 0, bad_frames = 0, states = 0;
  double last_round_trip_s = 0.0, max_round_trip_s = 0.0, sum_round_trip_s = 0.0;
  int round_trips = 0;
  double MeanRoundTripS() const { return round_trips ? sum_round_trip_s / round_trips : 0.0; }
};

class SerialBackend : public backend::ArmBackend {
 public:
  /// `clock` is not owned (nullptr: the wall clock).
  SerialBackend(std::string port, std::array<JointCalibration, backend::kServoCount> calibration,
                SerialOptions options = {}, LinkClock* clock = nullptr);
  ~SerialBackend() override;

  std::string name() const override { return "serial"; }
  void Connect() override;
  void Arm(const backend::ServoDegrees& hold_deg) override;
  void Disarm() override;
  bool armed() const override { return armed_; }
  backend::ServoDegrees Send(const backend::ServoDegrees& target_deg) override;
  void Wait(double dt_s) override;
  backend::ServoReadback Read() const override;

  /// HELLO's content, once connected.
  const mearm_hello& hello() const { return hello_; }
  /// The last STATE (flags, error counters), if any came.
  const mearm_state& last_state() const { return state_; }
  const LinkStats& stats() const { return stats_; }
  /// Sends ESTOP (pulses off until the board resets) and waits up to 150 ms
  /// for the STATE that shows it.
  void EmergencyStop() override;
  bool needs_keepalive() const override { return true; }
  /// Called with every STATE as it arrives and the backend time it came
  /// (the twin mirroring the real arm hangs here).
  using StateHook = std::function<void(const mearm_state&, double time_s)>;
  void SetStateHook(StateHook hook) { state_hook_ = std::move(hook); }
  /// Degrees of each servo in a STATE's applied pulses (this backend's calibration).
  backend::ServoDegrees AppliedDegrees(const mearm_state& state) const;

 private:
  void Pump(double wait_s);
  bool NextPacket(mearm_packet* p);
  mearm_ack Exchange(uint8_t type, const uint8_t* payload, uint8_t length, const char* what);
  void SendFrame(uint8_t type, const uint8_t* payload, uint8_t length);
  /// SET_JOINTS with `pulses`, acknowledged; remembered for the stream.
  void SendJoints(const mearm_set_joints& pulses);

  std::string port_path_;
  std::array<JointCalibration, backend::kServoCount> cal_;
  SerialOptions options_;
  std::unique_ptr<LinkClock> own_clock_;
  LinkClock* clock_;
  std::unique_ptr<SerialPort> port_;
  std::vector<uint8_t> rx_;
  std::deque<mearm_packet> packets_;
  mearm_hello hello_{};
  mearm_state state_{};
  bool have_state_ = false;
  bool armed_ = false;
  uint8_t seq_ = 0;
  double t0_ = 0.0;
  backend::ServoDegrees commanded_deg_{};
  mearm_set_joints last_joints_{};
  double last_joints_s_ = 0.0;
  LinkStats stats_;
  StateHook state_hook_;
};

/// "ok", "clamped", "not armed", … for a status byte.
std::string StatusName(uint8_t status);

}  // namespace mearm::serial
