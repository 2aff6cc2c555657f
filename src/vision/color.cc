#include "vision/color.h"

#include "core/name_value.h"

namespace mearm::vision {

const std::array<std::pair<Color, const char*>, 3>& EnumNames(Color) {
  static const std::array<std::pair<Color, const char*>, 3> names = {
      {{Color::kRed, "red"}, {Color::kGreen, "green"}, {Color::kBlue, "blue"}}};
  return names;
}

std::string_view ToString(Color color) { return EnumName(color); }

std::optional<Color> ParseColor(std::string_view name) { return ParseEnum<Color>(name); }

}  // namespace mearm::vision
