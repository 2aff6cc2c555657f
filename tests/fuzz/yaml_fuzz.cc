// libFuzzer: every YAML file a user gives (the arm, a detection profile, a
// camera calibration, the error and servo models, the servo calibration, a
// trial). Each input is refused with one of the loaders' errors or read.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "config/arm_config.h"
#include "config/config_error.h"
#include "config/vision_config.h"
#include "trial/model_files.h"
#include "trial/run_trial.h"
#include "trial/trial_config.h"

namespace {

template <class Load>
void Try(Load load) {
  try {
    load();
  } catch (const mearm::config::ConfigError&) {
  } catch (const mearm::trial::TrialError&) {
  } catch (const std::invalid_argument&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  namespace c = mearm::config;
  namespace t = mearm::trial;
  static const std::string path = "/tmp/mearm_yaml_fuzz_" + std::to_string(getpid()) + ".yaml";
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return 0;
  std::fwrite(data, 1, size, f);
  std::fclose(f);
  const std::string text(reinterpret_cast<const char*>(data), size);
  Try([&] { c::ParseArmConfig(text, "fuzz.yaml"); });
  Try([&] { c::LoadDetectionProfile(path); });
  Try([&] { c::LoadCameraCalibration(path); });
  Try([&] { t::LoadErrorProfile(path, "paper"); });
  Try([&] { t::LoadServoProfile(path, "nominal"); });
  Try([&] { t::LoadServoCalibration(path); });
  Try([&] { t::LoadTrialConfig(path); });
  return 0;
}
