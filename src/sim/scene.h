#pragma once
/// @file
/// Scenes and layouts: which objects lie where, as JSON
/// `{"objects": [{"color": "red", "x_cm": -10.99, "y_cm": 49.70}, ...]}`,
/// turned into an MJCF scene on the shipped sorting cell, and seeded random
/// layouts.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "kinematics/arm_model.h"
#include "sim/twin.h"

namespace mearm::sim {

struct LayoutObject {
  std::string color;  ///< "red", "green" or "blue"
  double x_cm = 0.0;  ///< centre on the table, base frame
  double y_cm = 0.0;
};

/// How the cell looks (for photos made in tests and for users' own tables).
struct Appearance {
  std::optional<std::array<double, 3>> table_rgb;  ///< 0..1
  std::optional<std::array<double, 3>> light_rgb;  ///< key light diffuse, 0..1 (warm/cool, dim/bright)
  std::optional<double> ambient;                   ///< headlight ambient, 0..1
};

/// The most objects a layout may hold (the paper sorts 12; the camera's view
/// holds about 90 at the paper's 3.4 cm spacing), and an object's width (a
/// cylinder 2 cm across): centres closer than that are refused. The scene
/// sizes MuJoCo's contact and constraint buffers for its objects
/// (SceneXml), so every layout admitted here runs, packed as tight as this
/// allows.
inline constexpr std::size_t kMaxLayoutObjects = 96;
inline constexpr double kObjectWidthCm = 2.0;

struct Layout {
  std::vector<LayoutObject> objects;
  Appearance appearance;
};

/// Whether a point (cm, base frame) lies on the table of scenes/table.xml,
/// whose bounds kTableBounds gives in words.
bool OnTable(double x_cm, double y_cm);
inline constexpr const char* kTableBounds = "|x| <= 60, -20 <= y <= 80";

/// The colours a layout may use (materials of scenes/table.xml).
const std::vector<std::string>& LayoutColors();

/// Parses layout JSON; throws SimError naming `source` and the field.
Layout ParseLayoutJson(const std::string& text, const std::string& source);
/// Reads a layout file; throws SimError.
Layout LoadLayout(const std::string& path);
std::string LayoutToJson(const Layout& layout);

/// Where models/ and scenes/ are: $MEARM_DATA_DIR, else the source tree.
std::string DataDir();
/// "paper12" → <data>/scenes/paper12.xml; a path is returned as it is.
std::string ResolveScenePath(const std::string& name_or_file);

/// The MJCF text of the sorting cell with the layout's objects.
std::string SceneXml(const Layout& layout);
/// Loads the scene of a layout and applies its appearance.
std::unique_ptr<Twin> LoadLayoutScene(const Layout& layout, const std::string& source);
/// Applies an appearance to a loaded twin's model.
void ApplyAppearance(const Appearance& appearance, Twin* twin);


}  // namespace mearm::sim
