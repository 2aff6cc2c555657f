#include "config/yaml_reader.h"

#include <fstream>
#include <sstream>

namespace mearm::config {

namespace {

std::string Scalar(const YAML::Node& node) { return node.IsScalar() ? node.Scalar() : std::string("<not a scalar>"); }

}  // namespace

YAML::Node YamlReader::Parse(const std::string& text) const {
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(source_ + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg);
  }
}

YAML::Node YamlReader::LoadFile() const {
  std::ifstream in(source_);
  if (!in) throw ConfigError(source_ + ": cannot open the file (check the path)");
  std::stringstream text;
  text << in.rdbuf();
  return Parse(text.str());
}

void YamlReader::Fail(const YAML::Node& node, const std::string& field, const std::string& what) const {
  std::ostringstream s;
  s << source_;
  if (node.IsDefined() && node.Mark().line >= 0) s << ":" << node.Mark().line + 1;
  s << ": " << field << ": " << what;
  throw ConfigError(s.str());
}

void YamlReader::RequireMap(const YAML::Node& node, const std::string& field,
                            const std::set<std::string>& known) const {
  if (!node.IsMap()) Fail(node, field.empty() ? "(top level)" : field, "must be a mapping");
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    if (!known.count(key)) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      Fail(kv.first, field.empty() ? key : field + "." + key, "unknown key (expected one of: " + list + ")");
    }
  }
}

double YamlReader::Number(const YAML::Node& node, const std::string& field) const {
  try {
    return node.as<double>();
  } catch (const YAML::Exception&) {
    Fail(node, field, "must be a number, got '" + Scalar(node) + "'");
  }
}

int YamlReader::Integer(const YAML::Node& node, const std::string& field) const {
  try {
    return node.as<int>();
  } catch (const YAML::Exception&) {
    Fail(node, field, "must be an integer, got '" + Scalar(node) + "'");
  }
}

std::vector<double> YamlReader::Numbers(const YAML::Node& node, const std::string& field, std::size_t count) const {
  if (!node.IsSequence() || node.size() != count) {
    Fail(node, field, "must be a list of " + std::to_string(count) + " numbers");
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < count; ++i) out.push_back(Number(node[i], field + "[" + std::to_string(i) + "]"));
  return out;
}

void YamlReader::MaybeNumber(const YAML::Node& parent, const char* key, const std::string& prefix, double* out,
                             double scale) const {
  if (parent[key]) *out = Number(parent[key], prefix + key) * scale;
}

kinematics::Interval YamlReader::Range(const YAML::Node& node, const std::string& field, double scale) const {
  if (!node.IsSequence() || node.size() != 2) Fail(node, field, "must be [min, max]");
  return {Number(node[0], field + "[0]") * scale, Number(node[1], field + "[1]") * scale};
}

YAML::Node YamlReader::Profile(const YAML::Node& root, const std::string& profile, const std::string& what) const {
  RequireMap(root, "", {"profiles"});
  const YAML::Node profiles = root["profiles"];
  if (!profiles || !profiles.IsMap()) Fail(root, "profiles", "must map profile names to " + what);
  if (!profiles[profile]) {
    std::string names;
    for (const auto& kv : profiles) names += (names.empty() ? "" : ", ") + kv.first.as<std::string>();
    Fail(profiles, "profiles." + profile, "no such profile (have: " + names + ")");
  }
  return profiles[profile];
}

}  // namespace mearm::config
