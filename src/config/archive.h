#pragma once
/// @file
/// One generic YAML reader and writer for any struct that names its own
/// fields, in the manner of Drake's `Serialize` with name-value pairs:
///
///     struct CameraErrors {
///       double position_std_cm = 0;
///       template <typename Archive> void Serialize(Archive* a) { a->Visit(MEARM_NVP(position_std_cm)); }
///     };
///     const auto e = config::LoadYamlFile<CameraErrors>("errors.yaml", "profiles.paper.camera");
///
/// Each field is named once, in its struct's Serialize; this reader knows no
/// module. Errors name the file, the line and the field
/// ("errors.yaml:12: profiles.paper.lux[1]: must be a finite number, got 'x'").
/// Supported: double (finite), int, bool, std::uint64_t, std::string,
/// enums (with ADL `EnumNames(E)` → pairs of value and name), std::array,
/// std::vector, std::optional, and structs with Serialize (and an optional
/// `Validate()` that throws std::invalid_argument). Unknown keys are errors.

#include <array>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "config/config_error.h"
#include "core/name_value.h"

namespace mearm::config {

/// What a missing key means.
enum class Missing {
  kKeepDefault,  ///< the field keeps its in-class default
  kError,        ///< "is required"
};

/// The YAML file (or text) being read, for error messages.
class YamlSource {
 public:
  explicit YamlSource(std::string name) : name_(std::move(name)) {}
  const std::string& name() const { return name_; }
  /// Parses text; a syntax error names the line.
  YAML::Node Parse(const std::string& text) const;
  /// Reads and parses the file `name`; a missing file or a folder is an error.
  YAML::Node LoadFile() const;
  [[noreturn]] void Fail(const YAML::Node& node, const std::string& field, const std::string& what) const;
  /// The node at a dotted path ("profiles.paper"); a missing key is an error
  /// that lists the keys there are.
  YAML::Node At(const YAML::Node& root, std::string_view path) const;

 private:
  std::string name_;
};

class YamlReadArchive {
 public:
  YamlReadArchive(const YamlSource& source, YAML::Node node, std::string prefix, Missing missing)
      : source_(source), node_(std::move(node)), prefix_(std::move(prefix)), missing_(missing) {}

  template <typename T>
  void Visit(const NameValue<T>& nv) {
    const YAML::Node& node = node_;  // the const operator[] never inserts a key
    const YAML::Node child = node[nv.name];
    if (!child) {
      if (missing_ == Missing::kError) source_.Fail(node_, Path(nv.name), "is required" + Example(nv));
      return;
    }
    Read(child, Path(nv.name), nv.value);
  }

  /// Reads a whole value: the node must be what T is.
  template <typename T>
  void ReadRoot(T* value) {
    Read(node_, prefix_, value);
  }

 private:
  std::string Path(const char* name) const { return prefix_.empty() ? name : prefix_ + "." + name; }
  // What a missing number could be written as: its default, e.g. " (add `stop_std_deg: 0`)".
  template <typename T>
  static std::string Example(const NameValue<T>& nv) {
    if constexpr (std::is_same_v<T, double>) {
      char text[64];
      std::snprintf(text, sizeof text, "%g", *nv.value);
      return std::string(" (add `") + nv.name + ": " + text + "`)";
    } else {
      return "";
    }
  }
  static std::string Scalar(const YAML::Node& n) { return n.IsScalar() ? n.Scalar() : std::string("<not a value>"); }

  void Read(const YAML::Node& n, const std::string& path, double* v) const;
  void Read(const YAML::Node& n, const std::string& path, int* v) const;
  void Read(const YAML::Node& n, const std::string& path, bool* v) const;
  void Read(const YAML::Node& n, const std::string& path, std::uint64_t* v) const;
  void Read(const YAML::Node& n, const std::string& path, std::string* v) const;
  void Read(const YAML::Node& n, const std::string& path, NumberOrInfinity* v) const;

  template <typename E>
    requires std::is_enum_v<E>
  void Read(const YAML::Node& n, const std::string& path, E* v) const {
    const std::string name = Scalar(n);
    std::string names;
    for (const auto& [value, text] : EnumNames(E{})) {
      if (name == text) {
        *v = value;
        return;
      }
      names += (names.empty() ? "" : ", ") + std::string(text);
    }
    source_.Fail(n, path, "'" + name + "' is not one of: " + names);
  }

  template <typename T, std::size_t N>
  void Read(const YAML::Node& n, const std::string& path, std::array<T, N>* v) const {
    if (!n.IsSequence() || n.size() != N) source_.Fail(n, path, "must be a list of " + std::to_string(N));
    for (std::size_t i = 0; i < N; ++i) Read(n[i], path + "[" + std::to_string(i) + "]", &(*v)[i]);
  }

  template <typename T>
  void Read(const YAML::Node& n, const std::string& path, std::vector<T>* v) const {
    if (!n.IsSequence()) source_.Fail(n, path, "must be a list");
    v->assign(n.size(), T{});
    for (std::size_t i = 0; i < n.size(); ++i) Read(n[i], path + "[" + std::to_string(i) + "]", &(*v)[i]);
  }

  template <typename T>
  void Read(const YAML::Node& n, const std::string& path, std::optional<T>* v) const {
    if (n.IsNull()) {
      v->reset();
      return;
    }
    T value = v->value_or(T{});
    Read(n, path, &value);
    *v = value;
  }

  // The names a struct's Serialize visits.
  struct KeyCollector {
    std::set<std::string> names;
    template <typename T>
    void Visit(const NameValue<T>& nv) {
      names.insert(nv.name);
    }
  };

  template <typename T>
    requires std::is_class_v<T>
  void Read(const YAML::Node& n, const std::string& path, T* v) const {
    if (!n.IsMap()) source_.Fail(n, path.empty() ? "(top level)" : path, "must be a mapping");
    KeyCollector keys;  // a typo is named before what it leaves missing
    v->Serialize(&keys);
    RequireOnlyKeys(n, path, keys.names);
    YamlReadArchive child(source_, n, path, missing_);
    v->Serialize(&child);
    if constexpr (requires { v->Validate(); }) {
      try {
        v->Validate();
      } catch (const std::invalid_argument& e) {
        source_.Fail(n, path.empty() ? "(top level)" : path, e.what());
      }
    }
  }

  void RequireOnlyKeys(const YAML::Node& n, const std::string& path, const std::set<std::string>& known) const;

  const YamlSource& source_;
  YAML::Node node_;
  std::string prefix_;
  Missing missing_;
};

/// Writes a struct as YAML: every field, in its Serialize order.
class YamlWriteArchive {
 public:
  explicit YamlWriteArchive(YAML::Emitter* out) : out_(out) {}

  template <typename T>
  void Visit(const NameValue<T>& nv) {
    if constexpr (requires { nv.value->has_value(); }) {
      if (!nv.value->has_value()) return;  // an empty optional is left out
    }
    *out_ << YAML::Key << nv.name << YAML::Value;
    Write(*nv.value);
  }

  template <typename T>
  void Write(const T& v) {
    if constexpr (std::is_same_v<T, double>) {
      *out_ << v;
    } else if constexpr (std::is_same_v<T, NumberOrInfinity>) {
      *out_ << v.value;
    } else if constexpr (std::is_enum_v<T>) {
      for (const auto& [value, text] : EnumNames(T{})) {
        if (value == v) *out_ << std::string(text);
      }
    } else if constexpr (std::is_arithmetic_v<T> || std::is_same_v<T, std::string>) {
      *out_ << v;
    } else if constexpr (requires { v.has_value(); }) {
      Write(*v);
    } else if constexpr (requires { v.begin(); v.size(); }) {
      *out_ << YAML::Flow << YAML::BeginSeq;
      for (const auto& e : v) Write(e);
      *out_ << YAML::EndSeq;
    } else {
      *out_ << YAML::BeginMap;
      const_cast<T&>(v).Serialize(this);  // Serialize only reads through the archive here
      *out_ << YAML::EndMap;
    }
  }

 private:
  YAML::Emitter* out_;
};

/// Reads `T` from the node at `path` ("" = the top) of a parsed document.
template <typename T>
T ReadYaml(const YamlSource& source, const YAML::Node& root, std::string_view path,
           Missing missing = Missing::kKeepDefault, T value = T{}) {
  YamlReadArchive archive(source, source.At(root, path), std::string(path), missing);
  archive.ReadRoot(&value);
  return value;
}

/// Reads `T` from a file (at `path` inside it). Throws ConfigError.
template <typename T>
T LoadYamlFile(const std::string& file, std::string_view path = "", Missing missing = Missing::kKeepDefault,
               T value = T{}) {
  const YamlSource source(file);
  return ReadYaml<T>(source, source.LoadFile(), path, missing, std::move(value));
}

/// Reads `T` from YAML text; `what` names it in errors. Throws ConfigError.
template <typename T>
T ParseYaml(const std::string& text, const std::string& what, Missing missing = Missing::kKeepDefault,
            T value = T{}) {
  const YamlSource source(what);
  return ReadYaml<T>(source, source.Parse(text), "", missing, std::move(value));
}

/// `value` as a YAML document.
template <typename T>
std::string ToYaml(const T& value) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  YamlWriteArchive archive(&out);
  archive.Write(value);
  return std::string(out.c_str()) + "\n";
}

}  // namespace mearm::config
