#include "trial/trial_config.h"

#include <stdexcept>

#include "core/name_value.h"

namespace mearm::trial {

const std::array<std::pair<Backend, const char*>, 3>& EnumNames(Backend) {
  static const std::array<std::pair<Backend, const char*>, 3> names = {
      {{Backend::kSim, "sim"}, {Backend::kHil, "hil"}, {Backend::kSerial, "serial"}}};
  return names;
}

std::string_view ToString(Backend backend) { return EnumName(backend); }

namespace {

void Refuse(const std::string& what) { throw std::invalid_argument(what); }

void ValidateTwinOptions(const TrialConfig& c) {
  const std::string b(ToString(c.backend));
  if (!c.port.empty()) Refuse("port: is for backend serial (backend " + b + " drives the twin)");
  if (!c.camera.empty()) Refuse("camera: is for backend serial (the twin renders its own camera)");
  if (c.backend == Backend::kSim && !c.firmware.empty()) Refuse("firmware: is for backend hil");
  if (c.backend == Backend::kSim && !c.servo_calibration.empty()) {
    Refuse("servo_calibration: is for backends hil and serial (the sim backend takes degrees)");
  }
}

void ValidateSerialOptions(const TrialConfig& c) {
  if (c.port.empty()) Refuse("port: backend serial needs the board's port (/dev/ttyACM0, or a `mearm board` pty)");
  if (c.camera.empty()) {
    Refuse("camera: backend serial needs a camera (an index like 0, a video, an image, or a folder of frames)");
  }
  if (c.errors != "nominal" || !c.errors_file.empty()) {
    Refuse("errors: draws the twin's errors: the real arm brings its own (not with backend serial)");
  }
  if (c.arm_seed != 0) Refuse("arm_seed: draws the twin's arm: the real arm is its own (not with backend serial)");
  if (!c.firmware.empty()) Refuse("firmware: is for backend hil (the real board runs what was flashed)");
  if (!c.servo_file.empty() || !c.servo_profile.empty()) {
    Refuse("servos: the servo model is the twin's: the real arm has real servos (not with backend serial)");
  }
  if (!c.sleep) Refuse("sleep: is the twin's physics (not with backend serial)");
  if (!c.camera_mount.empty()) Refuse("camera_mount: hangs the twin's camera (not with backend serial: the real camera's pose is its calibration file)");
}

}  // namespace

void TrialConfig::Validate() const {
  if (!scene.empty() && !layout.empty()) Refuse("scene and layout: give one, not both");
  if (trial < 0) Refuse("trial: must be 0 or more");
  if (area != "admitted" && area != "paper") Refuse("area: '" + area + "' must be admitted or paper");
  if (per_color < 1 || per_color > kMaxPerColor) {
    Refuse("per_color: " + std::to_string(per_color) + " must be 1.." + std::to_string(kMaxPerColor) + " objects of each colour");
  }
  if (backend == Backend::kSerial) {
    ValidateSerialOptions(*this);
  } else {
    ValidateTwinOptions(*this);
  }
}

TrialConfig LoadTrialConfig(const std::string& path) { return config::LoadYamlFile<TrialConfig>(path); }

std::string TrialConfigYaml(const TrialConfig& config) { return config::ToYaml(config); }

}  // namespace mearm::trial
