#include "config/yaml_edit.h"

#include <cctype>
#include <stdexcept>

namespace mearm::config {

namespace {

void CollectLeaves(const YAML::Node& n, const std::string& path, std::vector<std::string>* out) {
  if (n.IsScalar()) {
    out->push_back(path);
  } else if (n.IsMap()) {
    for (const auto& kv : n) {
      const std::string key = kv.first.as<std::string>();
      CollectLeaves(kv.second, path.empty() ? key : path + "." + key, out);
    }
  } else if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i) CollectLeaves(n[i], path + "[" + std::to_string(i) + "]", out);
  }
}

// "a.b[2].c" → the steps "a", "b", 2, "c" (an index is held as "[2]").
std::vector<std::string> Steps(const std::string& path) {
  std::vector<std::string> steps;
  std::string word;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const char ch = path[i];
    if (ch == '.' || ch == '[') {
      if (!word.empty()) steps.push_back(word);
      word.clear();
      if (ch == '[') {
        const std::size_t close = path.find(']', i);
        if (close == std::string::npos) return {};
        steps.push_back(path.substr(i, close - i + 1));
        i = close;
      }
      continue;
    }
    word += ch;
  }
  if (!word.empty()) steps.push_back(word);
  return steps;
}

}  // namespace

std::vector<std::string> ScalarLeafPaths(const YAML::Node& root) {
  std::vector<std::string> out;
  CollectLeaves(root, "", &out);
  return out;
}

namespace {

// The node at `path`, a scalar leaf of `root` (else std::invalid_argument).
YAML::Node LeafAt(YAML::Node root, const std::string& path) {
  const std::vector<std::string> steps = Steps(path);
  const std::vector<std::string> leaves = ScalarLeafPaths(root);
  bool leaf = false;
  for (const std::string& l : leaves) leaf = leaf || l == path;
  if (steps.empty() || !leaf) throw std::invalid_argument("'" + path + "' is not a value of the file");
  YAML::Node n = root;
  for (const std::string& s : steps) {
    if (s.front() == '[') {
      n.reset(n[std::stoul(s.substr(1, s.size() - 2))]);
    } else {
      n.reset(n[s]);
    }
  }
  return n;
}

}  // namespace

void SetScalarAt(YAML::Node root, const std::string& path, const std::string& value) { LeafAt(root, path) = value; }

std::string ScalarAt(const YAML::Node& root, const std::string& path) { return LeafAt(YAML::Clone(root), path).Scalar(); }

std::string EmitYaml(const YAML::Node& root) {
  YAML::Emitter out;
  out << root;
  return std::string(out.c_str()) + "\n";
}

}  // namespace mearm::config
