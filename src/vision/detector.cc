#include "vision/detector.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace mearm::vision {

namespace {

constexpr int kTile = 16;    // tile edge, px
constexpr int kStride = 4;   // coarse sampling step, px

void RequireFrame(const cv::Mat& bgr) {
  if (bgr.empty()) throw std::invalid_argument("detect: the frame is empty");
  if (bgr.type() != CV_8UC3) {
    throw std::invalid_argument("detect: the frame must be 8-bit BGR (CV_8UC3), got type " +
                                std::to_string(bgr.type()));
  }
}

cv::Rect EffectiveRoi(const cv::Mat& img, const DetectionProfile& p) {
  const cv::Rect full(0, 0, img.cols, img.rows);
  return p.roi_px ? (*p.roi_px & full) : full;
}

// The ROI selects blobs by their centroid; it never crops one. Pixel k's
// centre is at k, so the ROI's pixels cover [x - 0.5, x + width - 0.5).
bool CentroidInside(const cv::Rect& roi, double u_px, double v_px) {
  return u_px >= roi.x - 0.5 && u_px < roi.x + roi.width - 0.5 && v_px >= roi.y - 0.5 &&
         v_px < roi.y + roi.height - 0.5;
}

void SortDetections(std::vector<Detection>* d) {
  std::sort(d->begin(), d->end(), [](const Detection& a, const Detection& b) {
    if (a.class_index != b.class_index) return a.class_index < b.class_index;
    if (a.v_px != b.v_px) return a.v_px < b.v_px;
    return a.u_px < b.u_px;
  });
}

// Union–find over provisional labels.
int Find(std::vector<int>& parent, int x) {
  while (parent[x] != x) {
    parent[x] = parent[parent[x]];
    x = parent[x];
  }
  return x;
}

struct RegionStats {
  long long area = 0;
  double sum_u = 0, sum_v = 0;
  int min_u = 1 << 30, min_v = 1 << 30, max_u = -1, max_v = -1;
  int cls = 0;
};

}  // namespace

Detector::Detector(DetectionProfile profile) : profile_(std::move(profile)) {
  profile_.Validate();
  any_s_min_ = 1.0f;
  any_v_min_ = 1.0f;
  for (const ColorClass& c : profile_.classes) {
    ClassLimits l{};
    l.s_min = static_cast<float>(c.s_min);
    l.s_max = static_cast<float>(c.s_max);
    l.v_min = static_cast<float>(c.v_min);
    l.v_max = static_cast<float>(c.v_max);
    l.n_hue = static_cast<int>(std::min<std::size_t>(c.hue_deg.size(), 4));
    if (c.hue_deg.size() > 4) throw std::invalid_argument("profile '" + profile_.name + "': at most 4 hue ranges per class");
    for (int i = 0; i < l.n_hue; ++i) {
      l.hue_lo[i] = static_cast<float>(c.hue_deg[i].lo_deg);
      l.hue_hi[i] = static_cast<float>(c.hue_deg[i].hi_deg);
    }
    limits_.push_back(l);
    any_s_min_ = std::min(any_s_min_, l.s_min);
    any_v_min_ = std::min(any_v_min_, l.v_min);
  }
}

std::uint8_t Detector::Classify(std::uint8_t b, std::uint8_t g, std::uint8_t r) const {
  const int mx = std::max({r, g, b}), mn = std::min({r, g, b});
  const int delta = mx - mn;
  // Cheap rejections first: grey and dark pixels, most of any frame.
  if (static_cast<float>(mx) < any_v_min_ * 255.0f || mx == 0) return 0;
  if (static_cast<float>(delta) < any_s_min_ * static_cast<float>(mx)) return 0;
  const float v = static_cast<float>(mx) * (1.0f / 255.0f);
  const float s = static_cast<float>(delta) / static_cast<float>(mx);
  float h = 0.0f;
  if (delta > 0) {
    const float inv = 60.0f / static_cast<float>(delta);
    if (mx == r) {
      h = static_cast<float>(g - b) * inv;
      if (h < 0.0f) h += 360.0f;
    } else if (mx == g) {
      h = 120.0f + static_cast<float>(b - r) * inv;
    } else {
      h = 240.0f + static_cast<float>(r - g) * inv;
    }
  }
  for (std::size_t k = 0; k < limits_.size(); ++k) {
    const ClassLimits& l = limits_[k];
    if (s < l.s_min || s > l.s_max || v < l.v_min || v > l.v_max) continue;
    for (int i = 0; i < l.n_hue; ++i) {
      if (h >= l.hue_lo[i] && h <= l.hue_hi[i]) return static_cast<std::uint8_t>(k + 1);
    }
  }
  return 0;
}

namespace {

// 1. Sample: coarse hits on a 4-px lattice, marked per 16-px tile, with the
// bounding box of the hits in each tile.
struct TileHits {
  int tiles_x = 0, tiles_y = 0;
  std::vector<std::uint8_t> marks;  // 0 none, 1 hit, 2 taken into a block
  std::vector<cv::Rect> boxes;
};

template <typename ClassifyFn>
TileHits Sample(const cv::Mat& bgr, const cv::Rect& roi, const ClassifyFn& classify) {
  TileHits t;
  t.tiles_x = (roi.width + kTile - 1) / kTile;
  t.tiles_y = (roi.height + kTile - 1) / kTile;
  t.marks.assign(static_cast<std::size_t>(t.tiles_x) * t.tiles_y, 0);
  t.boxes.resize(t.marks.size());
  for (int y = roi.y + kStride / 2; y < roi.y + roi.height; y += kStride) {
    const std::uint8_t* row = bgr.ptr<std::uint8_t>(y);
    const std::size_t tile_row = static_cast<std::size_t>((y - roi.y) / kTile) * t.tiles_x;
    for (int x = roi.x + kStride / 2; x < roi.x + roi.width; x += kStride) {
      const std::uint8_t* px = row + 3 * x;
      if (!classify(px[0], px[1], px[2])) continue;
      const std::size_t i = tile_row + (x - roi.x) / kTile;
      const cv::Rect point(x, y, 1, 1);
      t.boxes[i] = t.marks[i] ? (t.boxes[i] | point) : point;
      t.marks[i] = 1;
    }
  }
  return t;
}

// The box of the hits of the 8-connected group of tiles from `start`.
cv::Rect GrowGroup(TileHits* t, int start, std::vector<int>* stack) {
  cv::Rect box = t->boxes[start];
  stack->assign(1, start);
  t->marks[start] = 2;
  while (!stack->empty()) {
    const int i = stack->back();
    stack->pop_back();
    const int tx = i % t->tiles_x, ty = i / t->tiles_x;
    box |= t->boxes[i];
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int nx = tx + dx, ny = ty + dy;
        if (nx < 0 || ny < 0 || nx >= t->tiles_x || ny >= t->tiles_y) continue;
        const int n = ny * t->tiles_x + nx;
        if (t->marks[n] == 1) {
          t->marks[n] = 2;
          stack->push_back(n);
        }
      }
    }
  }
  return box;
}

// 2. Grow: each group of hit tiles becomes a block, the box of its hits
// grown by one sampling step (a region's pixels lie within a step of its
// hits) and one pixel for the median.
std::vector<cv::Rect> Grow(TileHits* t, const cv::Rect& roi) {
  constexpr int kMargin = kStride + 1;
  std::vector<cv::Rect> blocks;
  std::vector<int> stack;
  for (int start = 0; start < static_cast<int>(t->marks.size()); ++start) {
    if (t->marks[start] != 1) continue;
    const cv::Rect box = GrowGroup(t, start, &stack);
    blocks.push_back(cv::Rect(box.x - kMargin, box.y - kMargin, box.width + 2 * kMargin, box.height + 2 * kMargin) &
                     roi);
  }
  return blocks;
}

// 3. Merge: bounding rectangles of separate groups can still overlap (an
// L-shaped group): merged, so no pixel is processed twice.
void Merge(std::vector<cv::Rect>* blocks) {
  for (bool merged = true; merged;) {
    merged = false;
    for (std::size_t i = 0; i < blocks->size() && !merged; ++i) {
      for (std::size_t j = i + 1; j < blocks->size() && !merged; ++j) {
        if (((*blocks)[i] & (*blocks)[j]).area() > 0) {
          (*blocks)[i] |= (*blocks)[j];
          blocks->erase(blocks->begin() + static_cast<long>(j));
          merged = true;
        }
      }
    }
  }
}

// A block's class of every pixel, with a one-pixel border: the border inside
// the ROI classified too (so the 3×3 median sees the same neighbours as on
// the whole frame), outside it none.
template <typename ClassifyFn>
void ClassifyBlock(const cv::Mat& bgr, const cv::Rect& roi, const cv::Rect& b, const ClassifyFn& classify,
                   std::vector<std::uint8_t>* raw) {
  const int w = b.width, h = b.height, stride = w + 2;
  raw->assign(static_cast<std::size_t>(stride) * (h + 2), 0);
  for (int y = -1; y <= h; ++y) {
    const int fy = b.y + y;
    for (int x = -1; x <= w; ++x) {
      const int fx = b.x + x;
      const bool inside = y >= 0 && y < h && x >= 0 && x < w;
      if (!inside && (fx < roi.x || fy < roi.y || fx >= roi.x + roi.width || fy >= roi.y + roi.height)) continue;
      const std::uint8_t* px = bgr.ptr<std::uint8_t>(fy) + 3 * fx;
      (*raw)[static_cast<std::size_t>(y + 1) * stride + (x + 1)] = classify(px[0], px[1], px[2]);
    }
  }
}

// The class holding at least 5 of the 9 values, else none: the median of each
// binary class mask over 3×3.
std::uint8_t Majority(const std::uint8_t n[9]) {
  int nonzero = 0;
  for (int i = 0; i < 9; ++i) nonzero += n[i] != 0;
  if (nonzero < 5) return 0;
  for (int i = 0; i < 9; ++i) {
    if (!n[i]) continue;
    int count = 0;
    for (int k = 0; k < 9; ++k) count += n[k] == n[i];
    if (count >= 5) return n[i];
  }
  return 0;
}

// 4. Filter: the profile's median (3×3, or none) of a classified block.
void Filter(const std::vector<std::uint8_t>& raw, int w, int h, int kernel, std::vector<std::uint8_t>* out) {
  const int stride = w + 2;
  out->assign(static_cast<std::size_t>(w) * h, 0);
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* r0 = &raw[static_cast<std::size_t>(y) * stride];
    const std::uint8_t* r1 = r0 + stride;
    const std::uint8_t* r2 = r1 + stride;
    for (int x = 0; x < w; ++x) {
      if (kernel == 1) {
        (*out)[static_cast<std::size_t>(y) * w + x] = r1[x + 1];
        continue;
      }
      const std::uint8_t n[9] = {r0[x], r0[x + 1], r0[x + 2], r1[x], r1[x + 1], r1[x + 2], r2[x], r2[x + 1], r2[x + 2]};
      (*out)[static_cast<std::size_t>(y) * w + x] = Majority(n);
    }
  }
}

// 5. Label: two-pass 8-connected labelling of equal classes; `parent` is the
// union-find forest of the provisional labels.
void Label(const std::vector<std::uint8_t>& cls, int w, int h, std::vector<int>* label, std::vector<int>* parent) {
  label->assign(static_cast<std::size_t>(w) * h, -1);
  parent->clear();
  const int nbr[4][2] = {{-1, 0}, {-1, -1}, {0, -1}, {1, -1}};
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::uint8_t c = cls[static_cast<std::size_t>(y) * w + x];
      if (!c) continue;
      int l = -1;
      for (const auto& d : nbr) {
        const int nx = x + d[0], ny = y + d[1];
        if (nx < 0 || ny < 0 || nx >= w) continue;
        const std::size_t ni = static_cast<std::size_t>(ny) * w + nx;
        if (cls[ni] != c) continue;
        const int nl = Find(*parent, (*label)[ni]);
        if (l < 0) {
          l = nl;
        } else if (nl != l) {
          (*parent)[std::max(l, nl)] = std::min(l, nl);
          l = std::min(l, nl);
        }
      }
      if (l < 0) {
        l = static_cast<int>(parent->size());
        parent->push_back(l);
      }
      (*label)[static_cast<std::size_t>(y) * w + x] = l;
    }
  }
}

// 6. Measure: area, centroid and box of each region of a block (frame pixels).
std::vector<RegionStats> Measure(const cv::Rect& b, const std::vector<std::uint8_t>& cls, std::vector<int>& label,
                                 std::vector<int>& parent) {
  std::vector<RegionStats> stats(parent.size());
  for (int y = 0; y < b.height; ++y) {
    for (int x = 0; x < b.width; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * b.width + x;
      if (label[i] < 0) continue;
      RegionStats& s = stats[Find(parent, label[i])];
      const int u = b.x + x, v = b.y + y;
      ++s.area;
      s.sum_u += u;
      s.sum_v += v;
      s.min_u = std::min(s.min_u, u), s.max_u = std::max(s.max_u, u);
      s.min_v = std::min(s.min_v, v), s.max_v = std::max(s.max_v, v);
      s.cls = cls[i];
    }
  }
  return stats;
}

}  // namespace

std::vector<Detection> Detector::Detect(const cv::Mat& bgr) const {
  RequireFrame(bgr);
  const cv::Rect roi = EffectiveRoi(bgr, profile_), frame(0, 0, bgr.cols, bgr.rows);
  std::vector<Detection> out;
  if (roi.area() == 0) return out;
  const auto classify = [this](std::uint8_t b, std::uint8_t g, std::uint8_t r) { return Classify(b, g, r); };
  // Blobs are found on the whole frame, so one across the ROI's edge is
  // measured whole; the ROI then keeps those whose centroid it holds.
  TileHits hits = Sample(bgr, frame, classify);
  std::vector<cv::Rect> blocks = Grow(&hits, frame);
  Merge(&blocks);
  std::vector<std::uint8_t> raw, filtered;
  std::vector<int> label, parent;
  for (const cv::Rect& b : blocks) {
    if ((b & roi).area() == 0) continue;  // no blob of it can have its centroid inside
    ClassifyBlock(bgr, frame, b, classify, &raw);
    Filter(raw, b.width, b.height, profile_.median_kernel_px, &filtered);
    Label(filtered, b.width, b.height, &label, &parent);
    for (const RegionStats& s : Measure(b, filtered, label, parent)) {
      if (s.area < profile_.min_area_px) continue;
      if (!CentroidInside(roi, s.sum_u / static_cast<double>(s.area), s.sum_v / static_cast<double>(s.area))) continue;
      Detection d;
      d.class_index = s.cls - 1;
      d.color = profile_.classes[d.class_index].name;
      d.color_id = ParseColor(d.color);
      d.area_px = static_cast<int>(s.area);
      d.u_px = s.sum_u / static_cast<double>(s.area);
      d.v_px = s.sum_v / static_cast<double>(s.area);
      d.bbox_px = cv::Rect(s.min_u, s.min_v, s.max_u - s.min_u + 1, s.max_v - s.min_v + 1);
      out.push_back(d);
    }
  }
  SortDetections(&out);
  return out;
}

std::vector<Detection> DetectPlainOpenCV(const cv::Mat& bgr, const DetectionProfile& profile) {
  RequireFrame(bgr);
  profile.Validate();
  const cv::Rect roi = EffectiveRoi(bgr, profile);
  std::vector<Detection> out;
  if (roi.area() == 0) return out;
  cv::Mat hsv;  // the whole frame: blobs whole, then kept by their centroid
  cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV_FULL);  // H 0..255 for 0..360 deg
  cv::Mat taken = cv::Mat::zeros(hsv.size(), CV_8U);    // earlier classes win overlaps
  for (std::size_t k = 0; k < profile.classes.size(); ++k) {
    const ColorClass& c = profile.classes[k];
    cv::Mat mask = cv::Mat::zeros(hsv.size(), CV_8U), part;
    for (const HueRange& hr : c.hue_deg) {
      const cv::Scalar lo(std::ceil(hr.lo_deg * 256.0 / 360.0), std::ceil(c.s_min * 255.0), std::ceil(c.v_min * 255.0));
      const cv::Scalar hi(std::min(255.0, std::floor(hr.hi_deg * 256.0 / 360.0)), std::floor(c.s_max * 255.0),
                          std::floor(c.v_max * 255.0));
      cv::inRange(hsv, lo, hi, part);
      mask |= part;
    }
    mask &= ~taken;
    taken |= mask;
    if (profile.median_kernel_px == 3) cv::medianBlur(mask, mask, 3);
    cv::Mat labels, st, centroids;
    const int n = cv::connectedComponentsWithStats(mask, labels, st, centroids, 8, CV_32S);
    for (int i = 1; i < n; ++i) {
      const int area = st.at<int>(i, cv::CC_STAT_AREA);
      if (area < profile.min_area_px) continue;
      if (!CentroidInside(roi, centroids.at<double>(i, 0), centroids.at<double>(i, 1))) continue;
      Detection d;
      d.class_index = static_cast<int>(k);
      d.color = c.name;
      d.color_id = ParseColor(c.name);
      d.area_px = area;
      d.u_px = centroids.at<double>(i, 0);
      d.v_px = centroids.at<double>(i, 1);
      d.bbox_px = cv::Rect(st.at<int>(i, cv::CC_STAT_LEFT), st.at<int>(i, cv::CC_STAT_TOP),
                           st.at<int>(i, cv::CC_STAT_WIDTH), st.at<int>(i, cv::CC_STAT_HEIGHT));
      out.push_back(d);
    }
  }
  SortDetections(&out);
  return out;
}

cv::Mat DrawOverlay(const cv::Mat& bgr, const std::vector<Detection>& detections,
                    const DetectionProfile& profile) {
  cv::Mat out = bgr.clone();
  if (profile.roi_px) cv::rectangle(out, *profile.roi_px, cv::Scalar(255, 255, 0), 1);
  for (const Detection& d : detections) {
    const cv::Point c(static_cast<int>(std::lround(d.u_px)), static_cast<int>(std::lround(d.v_px)));
    cv::rectangle(out, d.bbox_px, cv::Scalar(255, 255, 255), 1);
    cv::drawMarker(out, c, cv::Scalar(255, 255, 255), cv::MARKER_CROSS, 8, 1);
    cv::putText(out, d.color, c + cv::Point(8, -8), cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(255, 255, 255), 1);
  }
  return out;
}

}  // namespace mearm::vision
