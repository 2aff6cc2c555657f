// Firmware files of every wrong kind are refused before simavr reads them;
// a damaged one that passes is run without a crash or a hang.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "hil/avr_sim.h"
#include "hil/elf_check.h"

namespace mearm::hil {
namespace {

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string WriteBytes(const std::string& name, const std::string& bytes) {
  const std::string path = ::testing::TempDir() + "/elf_" + name;
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

const std::string kFirmware = ReadBytes(MEARM_FIRMWARE_ELF);

TEST(ElfCheck, TheBuildsFirmwarePasses) { EXPECT_EQ(AvrElfProblem(kFirmware), ""); }

TEST(ElfCheck, FilesOfEveryWrongKindAreRefusedWithTheReason) {
  const std::pair<std::string, std::string> cases[] = {
      {"", "not an ELF"},
      {"hello world\n", "not an ELF"},
      {ReadBytes("/bin/true"), "not a 32-bit"},
      {kFirmware.substr(0, 40), "cut short"},
      {kFirmware.substr(0, kFirmware.size() / 2), "cut short"},
      {kFirmware.substr(0, kFirmware.size() - 1), "cut short"},
  };
  for (const auto& [bytes, reason] : cases) {
    const std::string problem = AvrElfProblem(bytes);
    EXPECT_NE(problem.find(reason), std::string::npos) << "got '" << problem << "' for " << bytes.size() << " bytes";
  }
  std::string other_machine = kFirmware;
  other_machine[18] = 40;  // e_machine: ARM
  EXPECT_NE(AvrElfProblem(other_machine).find("not the AVR"), std::string::npos);
  EXPECT_THROW(CheckAvrElf(WriteBytes("half.elf", kFirmware.substr(0, 1000))), HilError);
  EXPECT_THROW(CheckAvrElf(::testing::TempDir()), HilError);  // a folder
}

// 300 seeded single-byte corruptions of the firmware: each is refused, or
// loads and runs 20 ms of simulated time, or stops with an error naming the
// file — never a crash (ASan watches) and never a hang.
TEST(ElfCheck, CorruptedFirmwareIsRefusedOrRunsOrStopsWithAnError) {
  std::mt19937 rng(2026);  // the corruptions' seed
  int refused = 0, ran = 0, stopped = 0;
  for (int k = 0; k < 300; ++k) {
    std::string bytes = kFirmware;
    const std::size_t at = std::uniform_int_distribution<std::size_t>(0, bytes.size() - 1)(rng);
    bytes[at] = static_cast<char>(bytes[at] ^ (1 << std::uniform_int_distribution<int>(0, 7)(rng)));
    if (!AvrElfProblem(bytes).empty()) {
      ++refused;
      continue;
    }
    const std::string path = WriteBytes("flip.elf", bytes);
    try {
      AvrSim avr(path);
      avr.RunFor(0.02);
      ++ran;
    } catch (const HilError& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
      ++stopped;
    }
  }
  EXPECT_EQ(refused + ran + stopped, 300);
  EXPECT_GT(ran, 0);
  std::printf("corrupted firmware: %d refused, %d ran, %d stopped with an error\n", refused, ran, stopped);
}

}  // namespace
}  // namespace mearm::hil
