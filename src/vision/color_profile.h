#pragma once
/// @file
/// Colour classes and detection settings: which HSV region is which colour,
/// the median filter, the smallest region kept and the region of interest.
/// H in degrees [0, 360), S and V in [0, 1] (the paper's convention).

#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace mearm::vision {

/// Inclusive hue interval in degrees, lo ≤ hi, within [0, 360].
struct HueRange {
  double lo_deg = 0.0;
  double hi_deg = 0.0;
};

/// One colour class: a pixel belongs to it when its hue lies in any range and
/// S, V lie within their bounds.
struct ColorClass {
  std::string name;
  std::vector<HueRange> hue_deg;
  double s_min = 0.1, s_max = 1.0;
  double v_min = 0.1, v_max = 1.0;
};

struct DetectionProfile {
  std::string name;
  std::vector<ColorClass> classes;  ///< at most 7; earlier classes win overlaps
  int median_kernel_px = 3;         ///< 1 (off) or 3, as the paper
  int min_area_px = 100;            ///< regions smaller than this are dropped (paper: 100)
  /// Blobs whose centroid lies outside are ignored (e.g. the bins at the
  /// frame's left edge); a blob across its edge is measured whole, never
  /// cropped. Must lie within the frame; empty = the whole frame.
  std::optional<cv::Rect> roi_px;
  /// Throws std::invalid_argument naming the field.
  void Validate() const;
  /// Throws std::invalid_argument unless roi_px lies within a frame of
  /// `width_px` x `height_px` (a region past the frame would silently
  /// ignore part of the table, or all of it).
  void CheckFitsFrame(int width_px, int height_px) const;
};

/// The paper's thresholds: S, V ≥ 0.1; red H ≤ 20 or ≥ 280; blue 90–120;
/// green 130–160 (as printed, not standard hues). No ROI.
DetectionProfile PaperProfile();

/// The default: standard hues (red ≤ 18 or ≥ 330, green 75–165, blue 190–255)
/// with S ≥ 0.4 and V ≥ 0.08, so grey, tinted and wooden tables and warm to
/// cool light from dim to bright pass; ROI u ≥ 88 px (x ≥ −15 cm) leaves the bins out of
/// the overhead camera's frame.
DetectionProfile DefaultProfile();

/// "default" or "paper"; nullopt otherwise.
std::optional<DetectionProfile> BuiltInProfile(const std::string& name);

}  // namespace mearm::vision
