#pragma once
// Shell runs beside a virtual board (`mearm board`: the firmware in simavr
// on the wall clock, its UART on a pty), for end-to-end tests of the serial
// path without an Uno.
#include <filesystem>
#include <fstream>
#include <string>

#include "run_command.h"

namespace mearm::testing {

// Runs `script` with bash (written to DIR/run.sh).
inline CommandResult RunBash(const std::string& dir, const std::string& script) {
  const std::string path = dir + "/run.sh";
  std::ofstream(path) << "set -u\n" << script;
  return RunCommand("bash " + path);
}

// Shell lines that start a virtual board linked at `link` (its pid in $B) and
// wait for its first line (printed once the link is there): a blocking read
// of a FIFO, no polling.
inline std::string StartBoard(const std::string& mearm, const std::string& dir, const std::string& link) {
  return "mkfifo " + dir + "/board.out; " + mearm + " board --link " + link + " --seconds 150 > " + dir +
         "/board.out 2>&1 & B=$!\nexec 3<" + dir + "/board.out; read -r _ <&3\n";
}

// Runs `command` with a virtual board linked at `link` (in link's folder).
inline CommandResult WithBoard(const std::string& mearm, const std::string& link, const std::string& command) {
  const std::string dir = std::filesystem::path(link).parent_path();
  return RunBash(dir, StartBoard(mearm, dir, link) + command + "\nrc=$?; kill $B; wait $B; exit $rc\n");
}

}  // namespace mearm::testing
