#pragma once
/// @file
/// nlohmann::json with its preconditions checked in every build. The library
/// checks them with assert(), which NDEBUG removes: a const json's
/// operator[] on a missing key then reads past the end of the object (a
/// report's optional interval once divided by such a garbage number). Every
/// project file includes the library through this header (tools/check_includes.sh).

#include <cstdio>
#include <cstdlib>

namespace mearm::core {

/// A broken precondition of nlohmann::json: a bug in the caller, named with its place.
[[noreturn]] inline void JsonPreconditionFailed(const char* check, const char* file, int line) {
  std::fprintf(stderr, "mearm: internal error: nlohmann::json's precondition '%s' failed (%s:%d)\n", check, file, line);
  std::abort();
}

}  // namespace mearm::core

#ifndef JSON_ASSERT
#define JSON_ASSERT(x) ((x) ? static_cast<void>(0) : ::mearm::core::JsonPreconditionFailed(#x, __FILE__, __LINE__))
#endif
#include <nlohmann/json.hpp>  // IWYU pragma: export
