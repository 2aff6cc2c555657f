#include "hil/hil_backend.h"

#include <cstdlib>

namespace mearm::hil {

HilRig::HilRig(const std::string& firmware_elf, sim::Twin* twin,
               const std::array<sim::ServoParams, backend::kServoCount>& servos,
               const std::array<serial::JointCalibration, backend::kServoCount>& calibration)
    : avr_(firmware_elf), cal_(calibration) {
  if (twin) {
    step_s_ = twin->model()->opt.timestep;
    twin_ = std::make_unique<sim::SimBackend>(twin, servos);
    twin_->Connect();
    // Until the firmware's first pulses the servos hold where the arm is
    // (MuJoCo's actuators would otherwise pull every joint toward 0).
    twin_->Arm(twin_->Read().measured_deg);
  }
}

void HilRig::Step(double dt_s) {
  const std::vector<uint8_t> to_mcu = pty_.Read();
  if (!to_mcu.empty()) avr_.Send(to_mcu);
  avr_.RunFor(dt_s);
  const std::vector<uint8_t> from_mcu = avr_.TakeOutput();
  if (!from_mcu.empty()) dropped_ += from_mcu.size() - pty_.Offer(from_mcu);
  bool fresh = false;
  for (int j = 0; j < backend::kServoCount; ++j) {
    const auto& p = avr_.pulses(j);
    if (!p.empty()) {
      last_us_[static_cast<std::size_t>(j)] = p.back().width_us;
      fresh = true;
    }
  }
  avr_.ClearPulses();
  if (!twin_) return;
  if (fresh && last_us_[0] > 0) {
    backend::ServoDegrees deg{};
    for (int j = 0; j < backend::kServoCount; ++j) deg[j] = cal_[j].ToDeg(last_us_[static_cast<std::size_t>(j)]);
    twin_->Send(deg);
  }
  twin_->Wait(step_s_);
}

void HilRig::Sleep(double dt_s) {
  if (!twin_) {  // the MCU alone: exactly dt_s
    Step(dt_s);
    return;
  }
  const double until = Now() + dt_s;
  do {
    Step(step_s_);  // the physics' own step
  } while (Now() + 1e-9 < until);
}

HilBackend::HilBackend(const std::string& firmware_elf, sim::Twin* twin,
                       const std::array<sim::ServoParams, backend::kServoCount>& servos,
                       const std::array<serial::JointCalibration, backend::kServoCount>& calibration,
                       serial::SerialOptions options)
    : rig_(firmware_elf, twin, servos, calibration), serial_(rig_.port(), calibration, options, &rig_) {}

std::string DefaultFirmwareElf() {
  if (const char* e = std::getenv("MEARM_FIRMWARE_ELF")) return e;
  return MEARM_FIRMWARE_ELF_DEFAULT;
}

}  // namespace mearm::hil
