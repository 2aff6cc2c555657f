#pragma once
/// @file
/// The one error a configuration file gives: its message names the file, the
/// line, the field and what is wrong ("arm.yaml:12: ik.kp: must be a number").

#include <stdexcept>

namespace mearm::config {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace mearm::config
