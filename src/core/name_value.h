#pragma once
/// @file
/// Name-value pairs, for structs that name their own fields once (Drake's
/// DRAKE_NVP): `template <typename A> void Serialize(A* a) { a->Visit(MEARM_NVP(kp)); }`.
/// Any archive (config/archive.h reads and writes YAML) visits them; this
/// header needs nothing but the language.

#include <limits>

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

}  // namespace mearm
