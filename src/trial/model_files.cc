#include "trial/model_files.h"

#include "config/archive.h"

namespace mearm::trial {

sim::ErrorModel LoadErrorProfile(const std::string& path, const std::string& profile) {
  sim::ErrorModel m;
  m.name = profile;
  return config::LoadYamlFile<sim::ErrorModel>(path, "profiles." + profile, config::Missing::kError, m);
}

std::array<sim::ServoParams, backend::kServoCount> LoadServoProfile(const std::string& path, const std::string& profile) {
  return config::LoadYamlFile<sim::ServoProfile>(path, "profiles." + profile, config::Missing::kError).servos;
}

std::array<serial::JointCalibration, backend::kServoCount> LoadServoCalibration(const std::string& path) {
  return config::LoadYamlFile<serial::ServoCalibration>(path, "joints", config::Missing::kError).joints;
}

}  // namespace mearm::trial
