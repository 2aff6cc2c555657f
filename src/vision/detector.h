#pragma once
/// @file
/// The paper's colour detection: HSV classification, a 3×3 median per colour
/// mask, connected regions of at least min_area_px, their area and centroid.
/// Pixel coordinates: u right, v down, pixel (0, 0)'s centre at (0, 0).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "vision/color.h"
#include "vision/color_profile.h"

namespace mearm::vision {

struct Detection {
  std::string color;                ///< the class's name
  std::optional<Color> color_id;    ///< the colour it names (none: a class no bin takes)
  int class_index = 0;  ///< index into DetectionProfile::classes
  double u_px = 0.0;    ///< centroid
  double v_px = 0.0;
  int area_px = 0;
  cv::Rect bbox_px;
};

/// Detects coloured regions in BGR frames (CV_8UC3).
///
/// Coarse to fine: every 4th pixel of every 4th row is classified; hits are
/// grouped by 16×16 tile, and the box around each group's hits, grown by a
/// sampling step, is processed in full (HSV, median, 8-connected labelling).
/// A region that survives the median and is at least 4 px thick everywhere
/// has hits and lies within a step of them, so the result equals the
/// whole-frame pipeline (tested against DetectPlainOpenCV) at a fraction of
/// the work.
class Detector {
 public:
  /// Throws std::invalid_argument when the profile is invalid.
  explicit Detector(DetectionProfile profile);

  /// Detections sorted by class, then v, then u. Throws std::invalid_argument
  /// for an empty frame or one that is not 8-bit, 3-channel.
  std::vector<Detection> Detect(const cv::Mat& bgr) const;

  const DetectionProfile& profile() const { return profile_; }

  /// Class index + 1 of one BGR pixel, 0 for none (exposed for tests).
  std::uint8_t Classify(std::uint8_t b, std::uint8_t g, std::uint8_t r) const;

 private:
  struct ClassLimits {
    float s_min, s_max, v_min, v_max;
    float hue_lo[4], hue_hi[4];
    int n_hue;
  };
  DetectionProfile profile_;
  std::vector<ClassLimits> limits_;
  float any_s_min_, any_v_min_;
};

/// The straightforward pipeline, whole frame: cvtColor to 8-bit HSV, inRange
/// per class, medianBlur, connectedComponentsWithStats. The benchmark peer and
/// the detector's test oracle. Same sorting as Detector::Detect.
std::vector<Detection> DetectPlainOpenCV(const cv::Mat& bgr, const DetectionProfile& profile);

/// Draws detections (circle, colour name) on a copy of the frame.
cv::Mat DrawOverlay(const cv::Mat& bgr, const std::vector<Detection>& detections,
                    const DetectionProfile& profile);

}  // namespace mearm::vision
