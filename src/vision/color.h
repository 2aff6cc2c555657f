#pragma once
/// @file
/// The colours the cell sorts: the identity of a detected object, beside the
/// detection profile's class name it came from (a profile may name more
/// classes; only these have bins).

#include <array>
#include <optional>
#include <string_view>
#include <utility>

namespace mearm::vision {

enum class Color { kRed, kGreen, kBlue };

const std::array<std::pair<Color, const char*>, 3>& EnumNames(Color);
/// "red", "green", "blue".
std::string_view ToString(Color color);
/// The colour a class name names; none for any other name.
std::optional<Color> ParseColor(std::string_view name);

}  // namespace mearm::vision
