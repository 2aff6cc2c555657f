#include "vision/color.h"

namespace mearm::vision {

const std::array<std::pair<Color, const char*>, 3>& EnumNames(Color) {
  static const std::array<std::pair<Color, const char*>, 3> names = {
      {{Color::kRed, "red"}, {Color::kGreen, "green"}, {Color::kBlue, "blue"}}};
  return names;
}

std::string_view ToString(Color color) {
  for (const auto& [value, name] : EnumNames(color)) {
    if (value == color) return name;
  }
  return "?";
}

std::optional<Color> ParseColor(std::string_view name) {
  for (const auto& [value, text] : EnumNames(Color{})) {
    if (name == text) return value;
  }
  return std::nullopt;
}

}  // namespace mearm::vision
