// A trial's config: YAML both ways, and what cannot go together refused.
#include "trial/trial_config.h"

#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "trial/run_trial.h"

namespace mearm::trial {
namespace {

TEST(TrialConfig, WrittenAsYamlAndReadBackTheSame) {
  TrialConfig c;
  c.layout = "my_layout.json";
  c.seed = 12345678901234567890ULL;
  c.backend = Backend::kHil;
  c.errors = "paper";
  c.sleep = false;
  c.firmware = "fw.elf";
  const std::string yaml = TrialConfigYaml(c);
  const TrialConfig back = config::ParseYaml<TrialConfig>(yaml, "trial.yaml");
  EXPECT_EQ(TrialConfigYaml(back), yaml);
  EXPECT_EQ(back.seed, c.seed);
  EXPECT_EQ(back.backend, Backend::kHil);
  EXPECT_NE(yaml.find("backend: hil"), std::string::npos) << yaml;
}

void ExpectRefused(const TrialConfig& c, const std::string& needle) {
  try {
    LoadTrialInputs(c);
    ADD_FAILURE() << "accepted";
  } catch (const TrialError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(TrialConfig, OptionsABackendCannotUseAreRefused) {
  TrialConfig sim;
  sim.port = "/dev/ttyACM0";
  ExpectRefused(sim, "port: is for backend serial");
  sim.port.clear();
  sim.firmware = "x.elf";
  ExpectRefused(sim, "firmware: is for backend hil");
  TrialConfig both;
  both.scene = "paper12";
  both.layout = "x.json";
  ExpectRefused(both, "scene and layout: give one, not both");
  TrialConfig serial;
  serial.backend = Backend::kSerial;
  ExpectRefused(serial, "port: backend serial needs");
  serial.port.assign("/dev/ttyNOPE");
  serial.camera = std::string(1, '0');  // (a literal "0" trips GCC 12's -Wrestrict)
  serial.servo_profile = "paper";
  ExpectRefused(serial, "servos: the servo model is the twin's");
  serial.servo_profile.clear();
  serial.sleep = false;
  ExpectRefused(serial, "sleep: is the twin's physics");
  serial.sleep = true;
  ExpectRefused(serial, "camera 0 needs a calibration file");
  TrialConfig errors;
  errors.errors = "sloppy";
  ExpectRefused(errors, "profiles.sloppy");
}

TEST(TrialConfig, ATrialFileWithATypoIsNamedByItsLine) {
  try {
    config::ParseYaml<TrialConfig>("scene: paper12\nbackend: uno\n", "t.yaml");
    ADD_FAILURE();
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("t.yaml:2: backend: 'uno' is not one of: sim, hil, serial"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace mearm::trial

namespace mearm::trial {
namespace {

// The arm file's controller: section reaches the trial's controller (a sweep
// over arm.controller.* changes what the trial runs).
TEST(TrialConfig, TheArmFilesControllerSectionIsTheTrialsController) {
  const std::string path = ::testing::TempDir() + "/arm_controller.yaml";
  std::ifstream shipped(std::string(MEARM_SOURCE_DIR) + "/models/mearm/arm.yaml");
  std::stringstream text;
  text << shipped.rdbuf();
  std::string yaml = text.str();
  const std::string from = "control_period_s: 0.072", to = "control_period_s: 0.036";
  ASSERT_NE(yaml.find(from), std::string::npos);
  yaml.replace(yaml.find(from), from.size(), to);
  std::ofstream(path) << yaml;
  TrialConfig c;
  c.arm_config = path;
  const TrialInputs in = LoadTrialInputs(c);
  EXPECT_DOUBLE_EQ(in.sorting.control_period_s, 0.036);
  EXPECT_DOUBLE_EQ(LoadTrialInputs(TrialConfig{}).sorting.control_period_s, 0.072);
}

}  // namespace
}  // namespace mearm::trial
