#include "config/archive.h"

#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <utility>
#include <vector>

namespace mearm::config {

namespace {

// yaml-cpp keeps the first of two equal keys and says nothing: a value the
// user edited lower down would be ignored. Walks the whole document (a stack,
// not recursion: the nesting is the user's) and names the second one.
void RefuseDuplicateKeys(const YamlSource& src, const YAML::Node& root) {
  // Aliases may repeat a node, or hold themselves (&p [1, *p]): the walk is
  // bounded in values and in depth.
  constexpr std::size_t kMaxValues = 1'000'000, kMaxDepth = 64;
  struct Todo {
    YAML::Node node;
    std::string path;
    std::size_t depth;
  };
  std::vector<Todo> todo{{root, "", 0}};
  for (std::size_t seen = 0; !todo.empty(); ++seen) {
    const auto [node, path, depth] = todo.back();
    todo.pop_back();
    if (seen == kMaxValues) src.Fail(node, path, "more than a million values (aliases repeating a node?): not a config file");
    if (depth > kMaxDepth) src.Fail(node, path, "nested deeper than 64 levels (an alias that holds itself?): not a config file");
    if (node.IsSequence()) {
      for (std::size_t i = 0; i < node.size(); ++i) todo.push_back({node[i], path + "[" + std::to_string(i) + "]", depth + 1});
    } else if (node.IsMap()) {
      std::map<std::string, int> first_line;
      for (const auto& kv : node) {
        if (!kv.first.IsScalar()) continue;  // a complex key is refused later, as an unknown key
        const std::string key = kv.first.Scalar();
        const std::string here = path.empty() ? key : path + "." + key;
        const auto [it, inserted] = first_line.emplace(key, kv.first.Mark().line + 1);
        if (!inserted) {
          src.Fail(kv.first, here, "given twice (first on line " + std::to_string(it->second) + "): keep one");
        }
        todo.push_back({kv.second, here, depth + 1});
      }
    }
  }
}

}  // namespace

YAML::Node YamlSource::Parse(const std::string& text) const {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(name_ + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg);
  }
  RefuseDuplicateKeys(*this, root);
  return root;
}

YAML::Node YamlSource::LoadFile() const {
  std::error_code ec;
  if (std::filesystem::is_directory(name_, ec)) throw ConfigError(name_ + ": is a folder, not a YAML file");
  if (std::filesystem::exists(name_, ec) && !std::filesystem::is_regular_file(name_, ec)) {
    throw ConfigError(name_ + ": not a plain file (a pipe or a device): give a YAML file");
  }
  std::ifstream in(name_);
  if (!in) throw ConfigError(name_ + ": cannot open the file (check the path)");
  std::stringstream text;
  text << in.rdbuf();
  return Parse(text.str());
}

void YamlSource::Fail(const YAML::Node& node, const std::string& field, const std::string& what) const {
  std::ostringstream s;
  s << name_;
  if (node.IsDefined() && node.Mark().line >= 0) s << ":" << node.Mark().line + 1;
  s << ": " << (field.empty() ? "(top level)" : field) << ": " << what;
  throw ConfigError(s.str());
}

YAML::Node YamlSource::At(const YAML::Node& root, std::string_view path) const {
  YAML::Node node;
  node.reset(root);  // YAML::Node assignment would overwrite what it refers to: reset rebinds
  std::string done;
  while (!path.empty()) {
    const std::size_t dot = path.find('.');
    const std::string key(path.substr(0, dot));
    path = dot == std::string_view::npos ? std::string_view() : path.substr(dot + 1);
    const std::string here = done.empty() ? key : done + "." + key;
    if (!node.IsMap()) Fail(node, done, "must be a mapping");
    const YAML::Node& parent = node;
    const YAML::Node child = parent[key];
    if (!child) {
      std::string keys;
      for (const auto& kv : parent) keys += (keys.empty() ? "" : ", ") + kv.first.as<std::string>();
      Fail(parent, here, "no such entry (have: " + keys + ")");
    }
    done = here;
    node.reset(child);
  }
  return node;
}

void YamlReadArchive::Read(const YAML::Node& n, const std::string& path, double* v) const {
  double d = 0.0;
  try {
    d = n.as<double>();
  } catch (const YAML::Exception&) {
    source_.Fail(n, path, "must be a finite number, got '" + Scalar(n) + "'");
  }
  if (!std::isfinite(d)) source_.Fail(n, path, "must be a finite number, got '" + Scalar(n) + "'");
  *v = d;
}

void YamlReadArchive::Read(const YAML::Node& n, const std::string& path, int* v) const {
  try {
    *v = n.as<int>();
  } catch (const YAML::Exception&) {
    source_.Fail(n, path, "must be a whole number, got '" + Scalar(n) + "'");
  }
}

void YamlReadArchive::Read(const YAML::Node& n, const std::string& path, bool* v) const {
  try {
    *v = n.as<bool>();
  } catch (const YAML::Exception&) {
    source_.Fail(n, path, "must be true or false, got '" + Scalar(n) + "'");
  }
}

void YamlReadArchive::Read(const YAML::Node& n, const std::string& path, std::uint64_t* v) const {
  const std::string text = Scalar(n);
  if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos) {
    source_.Fail(n, path, "must be a whole number from 0 to 2^64-1, got '" + text + "'");
  }
  try {
    *v = std::stoull(text);
  } catch (const std::exception&) {
    source_.Fail(n, path, "must be a whole number from 0 to 2^64-1, got '" + text + "'");
  }
}

void YamlReadArchive::Read(const YAML::Node& n, const std::string& path, std::string* v) const {
  if (!n.IsScalar()) source_.Fail(n, path, "must be a text value");
  *v = n.Scalar();
}

void YamlReadArchive::Read(const YAML::Node& n, const std::string& path, NumberOrInfinity* v) const {
  double d = 0.0;
  try {
    d = n.as<double>();
  } catch (const YAML::Exception&) {
    source_.Fail(n, path, "must be a number or .inf, got '" + Scalar(n) + "'");
  }
  if (std::isnan(d) || d == -std::numeric_limits<double>::infinity()) {
    source_.Fail(n, path, "must be a number or .inf, got '" + Scalar(n) + "'");
  }
  v->value = d;
}

void YamlReadArchive::RequireOnlyKeys(const YAML::Node& n, const std::string& path,
                                      const std::set<std::string>& known) const {
  for (const auto& kv : n) {
    const std::string key = kv.first.as<std::string>();
    if (known.count(key)) continue;
    std::string list;
    for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
    source_.Fail(kv.first, path.empty() ? key : path + "." + key, "unknown key (expected one of: " + list + ")");
  }
}

}  // namespace mearm::config
