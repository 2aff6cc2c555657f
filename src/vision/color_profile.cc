#include "vision/color_profile.h"

#include <cmath>
#include <stdexcept>

namespace mearm::vision {

void DetectionProfile::Validate() const {
  auto fail = [&](const std::string& what) {
    throw std::invalid_argument("profile '" + name + "': " + what);
  };
  if (classes.empty()) fail("classes: at least one colour class is needed");
  if (classes.size() > 7) fail("classes: at most 7 colour classes");
  for (std::size_t i = 0; i < classes.size(); ++i) {
    const ColorClass& c = classes[i];
    const std::string f = "classes[" + std::to_string(i) + "] (" + c.name + ")";
    if (c.name.empty()) fail(f + ".name: must not be empty");
    if (c.hue_deg.empty()) fail(f + ".hue_deg: at least one [lo, hi] range");
    for (const HueRange& h : c.hue_deg) {
      if (!(h.lo_deg >= 0 && h.hi_deg <= 360 && h.lo_deg <= h.hi_deg)) {
        fail(f + ".hue_deg: [" + std::to_string(h.lo_deg) + ", " + std::to_string(h.hi_deg) +
             "] must satisfy 0 <= lo <= hi <= 360 (split a range across 0 into two)");
      }
    }
    if (!(c.s_min >= 0 && c.s_min <= c.s_max && c.s_max <= 1)) fail(f + ": need 0 <= s_min <= s_max <= 1");
    if (!(c.v_min >= 0 && c.v_min <= c.v_max && c.v_max <= 1)) fail(f + ": need 0 <= v_min <= v_max <= 1");
  }
  if (median_kernel_px != 1 && median_kernel_px != 3) fail("median_kernel_px must be 1 or 3");
  if (min_area_px < 1) fail("min_area_px must be >= 1");
  if (roi_px && (roi_px->width <= 0 || roi_px->height <= 0)) fail("roi_px: width and height must be > 0");
}

void DetectionProfile::CheckFitsFrame(int width_px, int height_px) const {
  if (!roi_px) return;
  const cv::Rect& r = *roi_px;
  if (r.x >= 0 && r.y >= 0 && 0LL + r.x + r.width <= width_px && 0LL + r.y + r.height <= height_px) return;
  throw std::invalid_argument("profile '" + name + "': roi_px [" + std::to_string(r.x) + ", " + std::to_string(r.y) + ", " +
                              std::to_string(r.width) + ", " + std::to_string(r.height) + "] reaches outside the " +
                              std::to_string(width_px) + "x" + std::to_string(height_px) +
                              " frame: give [x, y, width, height] within it");
}

DetectionProfile PaperProfile() {
  DetectionProfile p;
  p.name = "paper";
  p.classes = {
      {"red", {{0, 20}, {280, 360}}, 0.1, 1.0, 0.1, 1.0},
      {"green", {{130, 160}}, 0.1, 1.0, 0.1, 1.0},
      {"blue", {{90, 120}}, 0.1, 1.0, 0.1, 1.0},
  };
  return p;
}

DetectionProfile DefaultProfile() {
  DetectionProfile p;
  p.name = "default";
  p.classes = {
      {"red", {{0, 18}, {330, 360}}, 0.4, 1.0, 0.08, 1.0},
      {"green", {{75, 165}}, 0.4, 1.0, 0.08, 1.0},
      {"blue", {{190, 255}}, 0.4, 1.0, 0.08, 1.0},
  };
  p.roi_px = cv::Rect(88, 0, 552, 480);
  return p;
}

std::optional<DetectionProfile> BuiltInProfile(const std::string& name) {
  if (name == "default") return DefaultProfile();
  if (name == "paper") return PaperProfile();
  return std::nullopt;
}

}  // namespace mearm::vision
