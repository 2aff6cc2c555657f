#pragma once
/// @file
/// A virtual Uno: the firmware ELF in simavr paced to the wall clock, its
/// UART on a pty that the serial backend opens as it would /dev/ttyACM0 —
/// the whole hardware path without a board (`mearm board`, and tests that
/// run one beside a trial in the same process).

#include <stop_token>
#include <string>

#include "hil/hil_backend.h"

namespace mearm::hil {

class VirtualBoard {
 public:
  /// Loads the ELF; `link` (may be empty) becomes a symlink to the pty.
  /// Throws HilError (the ELF) or std::runtime_error (the link).
  VirtualBoard(const std::string& firmware_elf, const std::string& link = "");
  ~VirtualBoard();
  VirtualBoard(const VirtualBoard&) = delete;
  VirtualBoard& operator=(const VirtualBoard&) = delete;

  /// The pty's path (or the link's, when there is one).
  std::string port() const;
  /// Runs the MCU at the wall clock's pace, a millisecond at a time, until
  /// `stop` is requested or `seconds` of MCU time have passed (0: no limit).
  void Run(std::stop_token stop, double seconds = 0.0);
  /// MCU seconds run so far.
  double seconds() { return rig_.Now(); }
  /// Bytes the MCU sent while no host listened.
  std::size_t dropped_bytes() const { return rig_.dropped_bytes(); }

 private:
  HilRig rig_;
  std::string link_;
};

}  // namespace mearm::hil
