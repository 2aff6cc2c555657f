#pragma once
/// @file
/// Hardware-in-the-loop without hardware: the built firmware ELF runs in
/// simavr, its UART bridged to a pty that the unchanged serial backend opens;
/// every servo's pulse, measured from its pin's edges, drives the twin's
/// servo of that joint. One simulated clock runs all three: the serial
/// backend's waits advance the MCU and the physics together.

#include <memory>
#include <string>

#include "hil/avr_sim.h"
#include "serial/serial_backend.h"
#include "serial/serial_port.h"
#include "sim/sim_backend.h"

namespace mearm::hil {

/// The simulated cell's clock: the MCU, the pty bridge and the twin.
class HilRig : public serial::LinkClock {
 public:
  /// `twin` may be null (the firmware alone). Throws HilError.
  HilRig(const std::string& firmware_elf, sim::Twin* twin,
         const std::array<sim::ServoParams, backend::kServoCount>& servos,
         const std::array<serial::JointCalibration, backend::kServoCount>& calibration);
  double Now() override { return avr_.time_s(); }
  /// With a twin: at least one physics step (its timestep); without: dt_s.
  void Sleep(double dt_s) override;
  const std::string& port() const { return pty_.slave_path(); }
  AvrSim& avr() { return avr_; }
  /// The twin's servos, driven by the measured pulses (null without a twin).
  sim::SimBackend* twin_backend() { return twin_.get(); }
  /// The last pulse measured on each pin, µs (0 before the first).
  const std::array<double, backend::kServoCount>& last_pulse_us() const { return last_us_; }
  /// Bytes from the MCU lost because nobody read the pty (no host attached).
  std::size_t dropped_bytes() const { return dropped_; }

 private:
  void Step(double dt_s);
  AvrSim avr_;
  serial::Pty pty_;
  std::unique_ptr<sim::SimBackend> twin_;
  std::array<serial::JointCalibration, backend::kServoCount> cal_;
  std::array<double, backend::kServoCount> last_us_{};
  double step_s_ = 0.002;
  std::size_t dropped_ = 0;
};

/// `mearm sort --backend hil`: the serial backend over the rig's pty.
class HilBackend : public backend::ArmBackend {
 public:
  HilBackend(const std::string& firmware_elf, sim::Twin* twin,
             const std::array<sim::ServoParams, backend::kServoCount>& servos,
             const std::array<serial::JointCalibration, backend::kServoCount>& calibration =
                 serial::DefaultCalibration(),
             serial::SerialOptions options = {});
  std::string name() const override { return "hil"; }
  void Connect() override { serial_.Connect(); }
  void Arm(const backend::ServoDegrees& hold_deg) override { serial_.Arm(hold_deg); }
  void Disarm() override { serial_.Disarm(); }
  bool armed() const override { return serial_.armed(); }
  backend::ServoDegrees Send(const backend::ServoDegrees& target_deg) override { return serial_.Send(target_deg); }
  void Wait(double dt_s) override { serial_.Wait(dt_s); }
  backend::ServoReadback Read() const override { return serial_.Read(); }
  void EmergencyStop() override { serial_.EmergencyStop(); }
  bool needs_keepalive() const override { return true; }
  void SetAbortFlag(const std::atomic<bool>* flag) override { serial_.SetAbortFlag(flag); }

  HilRig& rig() { return rig_; }
  serial::SerialBackend& link() { return serial_; }

 private:
  HilRig rig_;
  serial::SerialBackend serial_;
};

/// The firmware the build made: $MEARM_FIRMWARE_ELF, else the build tree's.
std::string DefaultFirmwareElf();

}  // namespace mearm::hil
