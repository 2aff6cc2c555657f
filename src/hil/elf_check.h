#pragma once
/// @file
/// A firmware file checked for what it is before simavr's ELF reader sees it
/// (which trusts every offset in the file): a 32-bit little-endian ELF for
/// the AVR, every header, section, symbol and name inside the file, and a
/// program that fits the ATmega328P's 32 KiB of flash.

#include <string>

namespace mearm::hil {

/// "" when `bytes` is such a firmware, else what is wrong with it, in words.
std::string AvrElfProblem(const std::string& bytes);

/// Throws HilError naming `path` when it is not such a firmware.
void CheckAvrElf(const std::string& path);

}  // namespace mearm::hil
