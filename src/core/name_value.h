#pragma once
/// @file
/// Name-value pairs, for structs that name their own fields once (Drake's
/// DRAKE_NVP): `template <typename A> void Serialize(A* a) { a->Visit(MEARM_NVP(kp)); }`.
/// Any archive (config/archive.h reads and writes YAML) visits them; this
/// header needs nothing but the language.

#include <limits>
#include <optional>
#include <string_view>

namespace mearm {

template <typename T>
struct NameValue {
  const char* name;
  T* value;
};

template <typename T>
NameValue<T> Nvp(const char* name, T* value) {
  return {name, value};
}

/// A member as a name-value pair named after itself.
#define MEARM_NVP(member) ::mearm::Nvp(#member, &(member))

/// A number that may also be +infinity (a limit turned off, `.inf` in YAML):
/// archives accept it where they refuse infinities elsewhere.
struct NumberOrInfinity {
  double value = std::numeric_limits<double>::infinity();
};

/// An enum's name, for an enum whose namespace defines `EnumNames(E)` (its
/// values with their names, as files and options spell them).
template <typename E>
std::string_view EnumName(E value) {
  for (const auto& [v, name] : EnumNames(value)) {
    if (v == value) return name;
  }
  return "?";
}

/// The value an enum's name names; none for any other text.
template <typename E>
std::optional<E> ParseEnum(std::string_view name) {
  for (const auto& [v, text] : EnumNames(E{})) {
    if (name == text) return v;
  }
  return std::nullopt;
}

}  // namespace mearm
