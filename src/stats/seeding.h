#pragma once
/// @file
/// Independent streams from one recorded seed: trial i of a campaign draws
/// from DeriveSeed(seed, i), whatever the number of jobs and the order the
/// trials run in.

#include <cstdint>

namespace mearm::stats {

/// SplitMix64 (Steele, Lea, Flood 2014) of the seed and the stream index.
constexpr std::uint64_t DeriveSeed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace mearm::stats
