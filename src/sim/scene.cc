#include "sim/scene.h"

#include "core/json_text.h"
#include "core/units.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "core/json.h"

#include "kinematics/target_check.h"

namespace mearm::sim {

namespace {

using Json = nlohmann::json;

[[noreturn]] void Fail(const std::string& source, const std::string& what) {
  throw SimError(source + ": " + what);
}

std::array<double, 3> ReadRgb(const Json& j, const std::string& source, const std::string& field) {
  if (!j.is_array() || j.size() != 3) Fail(source, field + " must be [r, g, b] with values in 0..1");
  std::array<double, 3> out{};
  for (int i = 0; i < 3; ++i) {
    if (!j[i].is_number() || j[i].get<double>() < 0 || j[i].get<double>() > 1) {
      Fail(source, field + "[" + std::to_string(i) + "] must be a number in 0..1");
    }
    out[i] = j[i].get<double>();
  }
  return out;
}

// Objects are solid: two whose centres are closer than one object's width
// would start inside each other, which the contact solver resolves by
// throwing them apart.
void CheckApart(const std::vector<LayoutObject>& placed, const LayoutObject& o, const std::string& field,
                const std::string& source) {
  for (std::size_t k = 0; k < placed.size(); ++k) {
    const double d = std::hypot(placed[k].x_cm - o.x_cm, placed[k].y_cm - o.y_cm);
    if (d < kObjectWidthCm) {
      char at[160];
      std::snprintf(at, sizeof at, " overlaps objects[%zu]: centres %.2f cm apart, at least %.1f cm (an object's width)",
                    k, d, kObjectWidthCm);
      Fail(source, field + at + ": move one");
    }
  }
}

}  // namespace

bool OnTable(double x_cm, double y_cm) { return std::abs(x_cm) <= 60 && y_cm >= -20 && y_cm <= 80; }

const std::vector<std::string>& LayoutColors() {
  static const std::vector<std::string> k = {"red", "green", "blue"};
  return k;
}

Layout ParseLayoutJson(const std::string& text, const std::string& source) {
  Json j;
  try {
    j = core::ParseJsonText(text, source);
  } catch (const std::invalid_argument& e) {  // a syntax error (its line), or a number past a double's range (its key)
    throw SimError(e.what());
  }
  if (!j.is_object()) Fail(source, "the layout must be a JSON object with \"objects\"");
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string& k = it.key();
    if (k != "objects" && k != "table_rgb" && k != "light_rgb" && k != "ambient") {
      Fail(source, "unknown key \"" + k + "\" (expected objects, table_rgb, light_rgb, ambient)");
    }
  }
  if (!j.contains("objects") || !j["objects"].is_array()) Fail(source, "\"objects\" must be a list");
  if (j["objects"].size() > kMaxLayoutObjects) {
    Fail(source, "objects: " + std::to_string(j["objects"].size()) + " objects; a layout holds at most " +
                     std::to_string(kMaxLayoutObjects) + " (the paper sorts 12): split it into several layouts");
  }
  Layout layout;
  const auto& colors = LayoutColors();
  for (std::size_t i = 0; i < j["objects"].size(); ++i) {
    const Json& o = j["objects"][i];
    const std::string f = "objects[" + std::to_string(i) + "]";
    if (!o.is_object()) Fail(source, f + " must be {\"color\", \"x_cm\", \"y_cm\"}");
    for (auto it = o.begin(); it != o.end(); ++it) {
      if (it.key() != "color" && it.key() != "x_cm" && it.key() != "y_cm") {
        Fail(source, f + ": unknown key \"" + it.key() + "\" (expected color, x_cm, y_cm)");
      }
    }
    LayoutObject obj;
    if (!o.contains("color") || !o["color"].is_string()) Fail(source, f + ".color must be a string");
    obj.color = o["color"].get<std::string>();
    if (std::find(colors.begin(), colors.end(), obj.color) == colors.end()) {
      Fail(source, f + ".color \"" + obj.color + "\" is not one of red, green, blue");
    }
    for (const char* key : {"x_cm", "y_cm"}) {
      if (!o.contains(key) || !o[key].is_number() || !std::isfinite(o[key].get<double>())) {
        Fail(source, f + "." + key + " must be a number (cm)");
      }
    }
    obj.x_cm = o["x_cm"].get<double>();
    obj.y_cm = o["y_cm"].get<double>();
    if (!OnTable(obj.x_cm, obj.y_cm)) {
      Fail(source, f + " at (" + std::to_string(obj.x_cm) + ", " + std::to_string(obj.y_cm) + ") cm is off the table (" +
                       kTableBounds + ")");
    }
    CheckApart(layout.objects, obj, f, source);
    layout.objects.push_back(obj);
  }
  if (j.contains("table_rgb")) layout.appearance.table_rgb = ReadRgb(j["table_rgb"], source, "table_rgb");
  if (j.contains("light_rgb")) layout.appearance.light_rgb = ReadRgb(j["light_rgb"], source, "light_rgb");
  if (j.contains("ambient")) {
    if (!j["ambient"].is_number() || j["ambient"].get<double>() < 0 || j["ambient"].get<double>() > 1) {
      Fail(source, "ambient must be a number in 0..1");
    }
    layout.appearance.ambient = j["ambient"].get<double>();
  }
  return layout;
}

Layout LoadLayout(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw SimError(path + ": is a folder: give the layout's JSON file");
  if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec)) {
    throw SimError(path + ": not a plain file (a pipe or a device): give the layout's JSON file");
  }
  std::ifstream in(path);
  if (!in) throw SimError(path + ": cannot open the layout file");
  std::stringstream s;
  s << in.rdbuf();
  return ParseLayoutJson(s.str(), path);
}

std::string LayoutToJson(const Layout& layout) {
  Json objects = Json::array();
  for (const LayoutObject& o : layout.objects) objects.push_back({{"color", o.color}, {"x_cm", o.x_cm}, {"y_cm", o.y_cm}});
  Json j = {{"objects", objects}};
  if (layout.appearance.table_rgb) j["table_rgb"] = *layout.appearance.table_rgb;
  if (layout.appearance.light_rgb) j["light_rgb"] = *layout.appearance.light_rgb;
  if (layout.appearance.ambient) j["ambient"] = *layout.appearance.ambient;
  return j.dump(2);
}

std::string DataDir() {
  const char* env = std::getenv("MEARM_DATA_DIR");
  return env && *env ? env : MEARM_DATA_DIR;
}

std::string ResolveScenePath(const std::string& name_or_file) {
  if (name_or_file.find('/') != std::string::npos || name_or_file.find(".xml") != std::string::npos) {
    return name_or_file;
  }
  return DataDir() + "/scenes/" + name_or_file + ".xml";
}

std::string SceneXml(const Layout& layout) {
  std::ostringstream x;
  x.setf(std::ios::fixed);
  x.precision(5);
  // Room for every object's contacts with the table, a neighbour and the
  // jaws: 12 contacts an object (96 objects packed touching make 4.5 each),
  // and 40 constraint rows an object (a contact of an object, condim 6 with
  // elliptic cones, is 6 rows). MuJoCo 2.2.2 holds an njmax x njmax matrix
  // (efc_AR) in every mjData: 80 rows an object made 535 MB at 96 objects,
  // 40 make 150 MB (Layout.TooManyOverlappingOrOverflowingObjects... runs 96
  // packed and awake without a full buffer).
  const std::size_t n = layout.objects.size();
  x << "<mujoco model=\"layout\">\n"
    << "  <size nconmax=\"" << 100 + 12 * n << "\" njmax=\"" << 500 + 40 * n << "\"/>\n"
    << "  <include file=\"" << DataDir() << "/models/mearm/mearm.xml\"/>\n"
    << "  <include file=\"" << DataDir() << "/scenes/table.xml\"/>\n"
    << "  <worldbody>\n";
  for (std::size_t i = 0; i < layout.objects.size(); ++i) {
    const LayoutObject& o = layout.objects[i];
    char name[32];
    std::snprintf(name, sizeof name, "obj%02zu_%s", i, o.color.c_str());
    x << "    <body name=\"" << name << "\" pos=\"" << CmToM(o.x_cm) << " " << CmToM(o.y_cm)
      << " 0.005\" childclass=\"cell\">\n"
      << "      <joint type=\"free\"/>\n"
      << "      <geom class=\"object\" material=\"" << o.color << "\"/>\n"
      << "    </body>\n";
  }
  x << "  </worldbody>\n</mujoco>\n";
  return x.str();
}

void ApplyAppearance(const Appearance& a, Twin* twin) {
  mjModel* m = twin->mutable_model();
  if (a.table_rgb) {
    const int mat = mj_name2id(m, mjOBJ_MATERIAL, "table");
    if (mat >= 0) {
      for (int i = 0; i < 3; ++i) m->mat_rgba[4 * mat + i] = static_cast<float>((*a.table_rgb)[i]);
    }
  }
  if (a.light_rgb) {
    const int light = mj_name2id(m, mjOBJ_LIGHT, "key");
    if (light >= 0) {
      for (int i = 0; i < 3; ++i) m->light_diffuse[3 * light + i] = static_cast<float>((*a.light_rgb)[i]);
    }
  }
  if (a.ambient) {
    for (int i = 0; i < 3; ++i) m->vis.headlight.ambient[i] = static_cast<float>(*a.ambient);
  }
}

std::unique_ptr<Twin> LoadLayoutScene(const Layout& layout, const std::string& source) {
  std::unique_ptr<Twin> twin = Twin::LoadText(SceneXml(layout), source);
  ApplyAppearance(layout.appearance, twin.get());
  return twin;
}

}  // namespace mearm::sim
