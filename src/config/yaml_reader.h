#pragma once
// Internal to mearm::config: reading YAML with errors that name the file,
// the line and the field ("arm.yaml:12: ik.kp: must be a number, got 'x'").

#include <set>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "config/arm_config.h"
#include "kinematics/arm_model.h"

namespace mearm::config {

class YamlReader {
 public:
  explicit YamlReader(std::string source) : source_(std::move(source)) {}

  /// Parses text; a syntax error becomes a ConfigError with the line.
  YAML::Node Parse(const std::string& text) const;
  /// Reads and parses a file; a missing file is a ConfigError.
  YAML::Node LoadFile() const;

  [[noreturn]] void Fail(const YAML::Node& node, const std::string& field, const std::string& what) const;
  /// A mapping whose keys are all in `known` (typos never pass silently).
  void RequireMap(const YAML::Node& node, const std::string& field, const std::set<std::string>& known) const;
  double Number(const YAML::Node& node, const std::string& field) const;
  int Integer(const YAML::Node& node, const std::string& field) const;
  /// A list of exactly `count` numbers.
  std::vector<double> Numbers(const YAML::Node& node, const std::string& field, std::size_t count) const;
  /// `*out = parent[key] * scale` when the key is present.
  void MaybeNumber(const YAML::Node& parent, const char* key, const std::string& prefix, double* out,
                   double scale = 1.0) const;
  /// root["profiles"][profile] of a profiles file; a missing profile is an
  /// error that lists the ones there are.
  YAML::Node Profile(const YAML::Node& root, const std::string& profile, const std::string& what) const;
  /// [min, max] times scale.
  kinematics::Interval Range(const YAML::Node& node, const std::string& field, double scale) const;

 private:
  std::string source_;
};

}  // namespace mearm::config
