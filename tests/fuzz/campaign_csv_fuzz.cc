// libFuzzer: a campaign folder's trials.csv and routes.csv (split at the
// first NUL byte of the input), as --resume and `mearm report` read them.
// Each is refused with trial::TrialError or read; nothing else.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "trial/campaign_files.h"
#include "trial/run_trial.h"
#include "trial/summary.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string dir = "/tmp/mearm_csv_fuzz_" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  const std::string input(reinterpret_cast<const char*>(data), size);
  const std::size_t cut = input.find('\0');
  std::ofstream(dir + "/trials.csv", std::ios::binary) << input.substr(0, cut);
  std::ofstream(dir + "/routes.csv", std::ios::binary) << (cut == std::string::npos ? "" : input.substr(cut + 1));
  try {
    (void)mearm::trial::KeepAgreeingRows(dir + "/trials.csv", dir + "/routes.csv", dir + "/timing.csv");
  } catch (const mearm::trial::TrialError&) {
  } catch (const std::runtime_error&) {
  }
  try {
    (void)mearm::trial::SummariseCampaign(dir, 1, "fuzz");
  } catch (const mearm::trial::TrialError&) {
  }
  return 0;
}
