// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/feature/orb_extractor.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iterator>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "motionslam/core/error.h"
#include "motionslam/core/random.h"
#include "motionslam/core/settings.h"

namespace motionslam {
namespace {

constexpr int kPatchSize = 31;
constexpr int kHalfPatch = 15;
// Keypoints keep this far from the level border: the FAST circle (3 px) plus the radius-15
// orientation patch and descriptor pattern (pattern points lie inside the same circle, so a
// rotation keeps them inside).
constexpr int kEdge = 19;
constexpr int kFastMargin = 3;

// A quadtree node: a rectangle of the level image and its keypoints, a range [begin, end) of
// one shared index buffer (no allocation per node).
struct Node {
  float x0, y0, x1, y1;
  int begin, end;
  int size() const { return end - begin; }
};

// Appends the non-empty quadrants of `n` (top-left, top-right, bottom-left, bottom-right) to
// `out` and their keypoint indices, in their order in `src`, to `dst`.
void split(const Node& n, const std::vector<cv::KeyPoint>& kps, const std::vector<int>& src,
           std::vector<Node>& out, std::vector<int>& dst) {
  const float xm = 0.5f * (n.x0 + n.x1), ym = 0.5f * (n.y0 + n.y1);
  int count[4] = {0, 0, 0, 0};
  for (int k = n.begin; k < n.end; ++k) {
    const cv::Point2f& p = kps[src[k]].pt;
    ++count[(p.x >= xm ? 1 : 0) + (p.y >= ym ? 2 : 0)];
  }
  const Node c[4] = {{n.x0, n.y0, xm, ym, 0, 0},
                     {xm, n.y0, n.x1, ym, 0, 0},
                     {n.x0, ym, xm, n.y1, 0, 0},
                     {xm, ym, n.x1, n.y1, 0, 0}};
  int fill[4];
  int pos = static_cast<int>(dst.size());
  dst.resize(dst.size() + static_cast<size_t>(n.size()));
  for (int q = 0; q < 4; ++q) {
    fill[q] = pos;
    if (count[q] > 0) out.push_back({c[q].x0, c[q].y0, c[q].x1, c[q].y1, pos, pos + count[q]});
    pos += count[q];
  }
  for (int k = n.begin; k < n.end; ++k) {
    const cv::Point2f& p = kps[src[k]].pt;
    dst[static_cast<size_t>(fill[(p.x >= xm ? 1 : 0) + (p.y >= ym ? 2 : 0)]++)] = src[k];
  }
}

// Appends `n` unchanged, its indices copied from `src` to `dst`.
void keep(const Node& n, const std::vector<int>& src, std::vector<Node>& out,
          std::vector<int>& dst) {
  const int b = static_cast<int>(dst.size());
  dst.insert(dst.end(), src.begin() + n.begin, src.begin() + n.end);
  out.push_back({n.x0, n.y0, n.x1, n.y1, b, b + n.size()});
}

bool splittable(const Node& n) {
  return n.size() > 1 && (n.x1 - n.x0) > 1.0f && (n.y1 - n.y0) > 1.0f;
}

// Spreads `target` keypoints over the rectangle: split nodes until there are enough, then keep
// the strongest keypoint of each node.
std::vector<cv::KeyPoint> distribute(const std::vector<cv::KeyPoint>& kps, float x0, float y0,
                                     float x1, float y1, int target) {
  if (kps.empty() || target <= 0) return {};
  const int n_roots = std::max(1, static_cast<int>(std::lround((x1 - x0) / (y1 - y0))));
  const float w = (x1 - x0) / n_roots;
  std::vector<int> root_of(kps.size()), per_root(static_cast<size_t>(n_roots), 0);
  for (size_t i = 0; i < kps.size(); ++i) {
    root_of[i] = std::clamp(static_cast<int>((kps[i].pt.x - x0) / w), 0, n_roots - 1);
    ++per_root[static_cast<size_t>(root_of[i])];
  }
  std::vector<Node> nodes, next;
  std::vector<int> ids(kps.size()), next_ids;
  {
    std::vector<int> fill(static_cast<size_t>(n_roots));
    int pos = 0;
    for (int r = 0; r < n_roots; ++r) {
      fill[static_cast<size_t>(r)] = pos;
      if (per_root[static_cast<size_t>(r)] > 0)
        nodes.push_back(
            {x0 + r * w, y0, x0 + (r + 1) * w, y1, pos, pos + per_root[static_cast<size_t>(r)]});
      pos += per_root[static_cast<size_t>(r)];
    }
    for (size_t i = 0; i < kps.size(); ++i)
      ids[static_cast<size_t>(fill[static_cast<size_t>(root_of[i])]++)] = static_cast<int>(i);
  }

  std::vector<size_t> expandable;
  while (static_cast<int>(nodes.size()) < target) {
    expandable.clear();
    for (size_t i = 0; i < nodes.size(); ++i)
      if (splittable(nodes[i])) expandable.push_back(i);
    if (expandable.empty()) break;
    next.clear();
    next_ids.clear();
    if (static_cast<int>(nodes.size() + 3 * expandable.size()) > target) {
      // Near the target: split the most populated nodes first, one at a time; the unsplit
      // nodes keep their order and the new ones follow.
      std::stable_sort(expandable.begin(), expandable.end(),
                       [&](size_t a, size_t b) { return nodes[a].size() > nodes[b].size(); });
      std::vector<char> gone(nodes.size(), 0);
      std::vector<Node> added;
      std::vector<int> added_ids;
      size_t count = nodes.size();
      for (size_t idx : expandable) {
        if (static_cast<int>(count) >= target) break;
        const size_t before = added.size();
        split(nodes[idx], kps, ids, added, added_ids);
        gone[idx] = 1;
        count += (added.size() - before) - 1;
      }
      for (size_t i = 0; i < nodes.size(); ++i)
        if (!gone[i]) keep(nodes[i], ids, next, next_ids);
      const int shift = static_cast<int>(next_ids.size());
      next_ids.insert(next_ids.end(), added_ids.begin(), added_ids.end());
      for (Node a : added) {
        a.begin += shift;
        a.end += shift;
        next.push_back(a);
      }
      nodes.swap(next);
      ids.swap(next_ids);
      break;
    }
    for (const Node& n : nodes) {
      if (splittable(n)) {
        split(n, kps, ids, next, next_ids);
      } else {
        keep(n, ids, next, next_ids);
      }
    }
    nodes.swap(next);
    ids.swap(next_ids);
  }

  std::vector<cv::KeyPoint> out;
  out.reserve(nodes.size());
  for (const Node& n : nodes) {
    int best = ids[static_cast<size_t>(n.begin)];
    for (int k = n.begin; k < n.end; ++k) {
      const int i = ids[static_cast<size_t>(k)];
      if (kps[i].response > kps[best].response) best = i;
    }
    out.push_back(kps[best]);
  }
  // Strongest first, position as the tie-break: the order is deterministic.
  std::sort(out.begin(), out.end(), [](const cv::KeyPoint& a, const cv::KeyPoint& b) {
    if (a.response != b.response) return a.response > b.response;
    if (a.pt.y != b.pt.y) return a.pt.y < b.pt.y;
    return a.pt.x < b.pt.x;
  });
  if (static_cast<int>(out.size()) > target) out.resize(target);
  return out;
}

constexpr int kPatchRows = 2 * kHalfPatch + 1;  // v = -15..15
constexpr int kPatchCols = 32;                  // u = -15..16 (one spare column, weight 0)
constexpr int kPatchCells = kPatchRows * kPatchCols;

// Orientation by intensity centroid: m10 = sum u I, m01 = sum v I over the radius-15 circle.
// A dot product of the 31 x 32 patch with two fixed weight tables: integer sums, the same at
// any summation order, in a loop the compiler vectorises.
float intensity_centroid_angle(const cv::Mat& img, cv::Point2f pt, const int16_t* weights) {
  const int cx = cvRound(pt.x), cy = cvRound(pt.y);
  const size_t step = img.step1();
  const uint8_t* top_left = img.ptr<uint8_t>(cy - kHalfPatch) + (cx - kHalfPatch);
  const int16_t* wu = weights;
  const int16_t* wv = weights + kPatchCells;
  int m10 = 0, m01 = 0;
  for (int r = 0; r < kPatchRows; ++r) {
    const uint8_t* row = top_left + static_cast<size_t>(r) * step;
    const int16_t* ru = wu + r * kPatchCols;
    const int16_t* rv = wv + r * kPatchCols;
    int su = 0, sv = 0;
    for (int c = 0; c < kPatchCols; ++c) {
      su += ru[c] * row[c];
      sv += rv[c] * row[c];
    }
    m10 += su;
    m01 += sv;
  }
  float a = cv::fastAtan2(static_cast<float>(m01), static_cast<float>(m10));
  return a >= 360.f ? 0.f : a;
}

// rBRIEF: the pattern rotated by the keypoint angle, each test comparing two pixels of the
// smoothed level. Positions round to nearest (even on ties), as cvRound does; the SSE2 path
// does the same arithmetic four points at a time (float products and sums are exact for these
// small integers, and _mm_cvtps_epi32 rounds like cvRound).
void describe(const cv::Mat& smooth, const cv::KeyPoint& kp_level, const float* px, const float* py,
              uint8_t* desc) {
  const float a = kp_level.angle * static_cast<float>(CV_PI / 180.0);
  const float c = std::cos(a), s = std::sin(a);
  const int cx = cvRound(kp_level.pt.x), cy = cvRound(kp_level.pt.y);
  const uint8_t* center = smooth.ptr<uint8_t>(cy) + cx;
  const int step = static_cast<int>(smooth.step1());
  alignas(16) int offset[512];
#if defined(__SSE2__)
  const __m128 vs = _mm_set1_ps(s), vc = _mm_set1_ps(c);
  const __m128 vstep = _mm_set1_ps(static_cast<float>(step));
  for (int k = 0; k < 512; k += 4) {
    const __m128 x = _mm_loadu_ps(px + k), y = _mm_loadu_ps(py + k);
    const __m128i ry = _mm_cvtps_epi32(_mm_add_ps(_mm_mul_ps(x, vs), _mm_mul_ps(y, vc)));
    const __m128i rx = _mm_cvtps_epi32(_mm_sub_ps(_mm_mul_ps(x, vc), _mm_mul_ps(y, vs)));
    // |ry| <= 15 and step < 2^19: ry * step + rx is exact in float.
    const __m128 o = _mm_add_ps(_mm_mul_ps(_mm_cvtepi32_ps(ry), vstep), _mm_cvtepi32_ps(rx));
    _mm_store_si128(reinterpret_cast<__m128i*>(offset + k), _mm_cvttps_epi32(o));
  }
#else
  for (int k = 0; k < 512; ++k)
    offset[k] = cvRound(px[k] * s + py[k] * c) * step + cvRound(px[k] * c - py[k] * s);
#endif
  for (int byte = 0; byte < 32; ++byte) {
    const int* o = offset + 16 * byte;
    uint8_t v = 0;
    for (int bit = 0; bit < 8; ++bit)
      v |= static_cast<uint8_t>((center[o[2 * bit]] < center[o[2 * bit + 1]]) << bit);
    desc[byte] = v;
  }
}

}  // namespace

OrbOptions OrbOptions::from_settings(const Settings& s) {
  OrbOptions o;
  o.n_features = s.get_int("ORBextractor.nFeatures");
  o.scale_factor = s.get_real("ORBextractor.scaleFactor");
  o.n_levels = s.get_int("ORBextractor.nLevels");
  o.ini_th_fast = s.get_int("ORBextractor.iniThFAST");
  o.min_th_fast = s.get_int("ORBextractor.minThFAST");
  try {
    o.validate();
  } catch (const Error& e) {
    throw Error::at(s.source(), 0, e.what());
  }
  return o;
}

void OrbOptions::validate() const {
  if (n_features < 1) throw Error(cat("ORBextractor.nFeatures must be >= 1, got ", n_features));
  if (!(scale_factor > 1.0 && scale_factor <= 4.0))
    throw Error(cat("ORBextractor.scaleFactor must be in (1, 4], got ", scale_factor));
  if (n_levels < 1 || n_levels > 32)
    throw Error(cat("ORBextractor.nLevels must be in [1, 32], got ", n_levels));
  if (ini_th_fast < 1 || ini_th_fast > 255 || min_th_fast < 1 || min_th_fast > 255)
    throw Error("ORBextractor.iniThFAST/minThFAST must be in [1, 255]");
  if (min_th_fast > ini_th_fast)
    throw Error(cat("ORBextractor.minThFAST (", min_th_fast, ") must not exceed iniThFAST (",
                    ini_th_fast, ")"));
  if (cell_size < 8 || cell_size > 200)
    throw Error(cat("ORB cell size must be in [8, 200], got ", cell_size));
}

OrbExtractor::OrbExtractor(const OrbOptions& opt) : opt_(opt) {
  opt_.validate();
  scales_.resize(opt_.n_levels);
  scales_[0] = 1.0;
  for (int i = 1; i < opt_.n_levels; ++i) scales_[i] = scales_[i - 1] * opt_.scale_factor;

  // Budget proportional to level area: a geometric series with ratio 1 / scale^2.
  const double f = 1.0 / (opt_.scale_factor * opt_.scale_factor);
  const double first = opt_.n_features * (1.0 - f) / (1.0 - std::pow(f, opt_.n_levels));
  per_level_.resize(opt_.n_levels);
  int assigned = 0;
  for (int i = 0; i + 1 < opt_.n_levels; ++i) {
    per_level_[i] = static_cast<int>(std::lround(first * std::pow(f, i)));
    assigned += per_level_[i];
  }
  per_level_.back() = std::max(0, opt_.n_features - assigned);

  // The circle: row v spans |u| <= round(sqrt(15^2 - v^2)).
  centroid_weights_.assign(2 * kPatchCells, 0);
  for (int v = -kHalfPatch; v <= kHalfPatch; ++v) {
    const int half = static_cast<int>(std::floor(std::sqrt(kHalfPatch * kHalfPatch - v * v) + 0.5));
    for (int u = -half; u <= half; ++u) {
      const int cell = (v + kHalfPatch) * kPatchCols + (u + kHalfPatch);
      centroid_weights_[cell] = static_cast<int16_t>(u);
      centroid_weights_[kPatchCells + cell] = static_cast<int16_t>(v);
    }
  }

  // BRIEF test pairs: isotropic Gaussian around the centre (sigma = patch / 5, as in the BRIEF
  // paper's best layout), kept inside the radius-15 circle so that any rotation stays in the patch.
  Rng rng(opt_.pattern_seed ^ 0x6F7262ULL);
  const double sigma = kPatchSize / 5.0;
  auto sample = [&]() {
    for (;;) {
      const cv::Point p(static_cast<int>(std::lround(rng.normal(0, sigma))),
                        static_cast<int>(std::lround(rng.normal(0, sigma))));
      if (p.x * p.x + p.y * p.y <= kHalfPatch * kHalfPatch) return p;
    }
  };
  while (pattern_x_.size() < 512) {
    const cv::Point a = sample(), b = sample();
    if (a == b) continue;
    for (const cv::Point& p : {a, b}) {
      pattern_x_.push_back(static_cast<float>(p.x));
      pattern_y_.push_back(static_cast<float>(p.y));
    }
  }
}

std::vector<cv::Mat> OrbExtractor::build_pyramid(const cv::Mat& gray) const {
  std::vector<cv::Mat> pyr(opt_.n_levels);
  pyr[0] = gray;
  for (int i = 1; i < opt_.n_levels; ++i) {
    const cv::Size sz(static_cast<int>(std::lround(gray.cols / scales_[i])),
                      static_cast<int>(std::lround(gray.rows / scales_[i])));
    if (sz.width < 2 * kEdge + 2 || sz.height < 2 * kEdge + 2) {
      pyr.resize(i);
      break;
    }
    cv::resize(pyr[i - 1], pyr[i], sz, 0, 0, cv::INTER_LINEAR);
  }
  return pyr;
}

OrbFeatures OrbExtractor::extract(const cv::Mat& image, const cv::Mat& allowed,
                                  OrbScratch* scratch) const {
  if (image.empty() || image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3))
    throw Error("ORB extraction needs an 8-bit grey or BGR image");
  if (!allowed.empty() && (allowed.type() != CV_8UC1 || allowed.size() != image.size()))
    throw Error("ORB extraction: the allowed-area mask must be CV_8UC1 of the image's size");
  cv::Mat gray;
  if (image.channels() == 3) {
    cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  } else {
    gray = image;
  }
  OrbScratch local;
  OrbScratch& sc = scratch ? *scratch : local;
  sc.pyramid = build_pyramid(gray);
  const std::vector<cv::Mat>& pyr = sc.pyramid;
  sc.candidates.assign(pyr.size(), {});
  sc.smooth.assign(pyr.size(), cv::Mat());
  for (size_t level = 0; level < pyr.size(); ++level) {
    const cv::Mat& img = pyr[level];
    const int min_x = kEdge - kFastMargin, min_y = kEdge - kFastMargin;
    const int max_x = img.cols - kEdge + kFastMargin, max_y = img.rows - kEdge + kFastMargin;
    const int w = max_x - min_x, h = max_y - min_y;
    if (w <= 0 || h <= 0) continue;
    const int n_cols = std::max(1, w / opt_.cell_size), n_rows = std::max(1, h / opt_.cell_size);
    const int cw = static_cast<int>(std::ceil(double(w) / n_cols)),
              ch = static_cast<int>(std::ceil(double(h) / n_rows));

    std::vector<cv::KeyPoint> found;  // one buffer for every FAST call of the level
    // FAST over the level at iniThFAST; cells where it finds nothing are searched again, alone
    // (with the FAST circle's margin), at minThFAST: ORB-SLAM's per-cell fallback.
    auto detect = [&](const cv::Rect& r, int threshold, std::vector<cv::KeyPoint>& into) {
      found.clear();
      cv::FAST(img(r), found, threshold, true);
      for (cv::KeyPoint& k : found) {
        k.pt.x += static_cast<float>(r.x);
        k.pt.y += static_cast<float>(r.y);
        if (k.pt.x < kEdge || k.pt.y < kEdge || k.pt.x >= img.cols - kEdge ||
            k.pt.y >= img.rows - kEdge)
          continue;
        into.push_back(k);
      }
    };
    auto cell_index = [&](const cv::KeyPoint& k) {
      const int c = std::min(n_cols - 1, static_cast<int>((k.pt.x - min_x) / cw));
      const int r = std::min(n_rows - 1, static_cast<int>((k.pt.y - min_y) / ch));
      return r * n_cols + c;
    };
    std::vector<cv::KeyPoint>& candidates = sc.candidates[level];
    detect(cv::Rect(min_x, min_y, w, h), opt_.ini_th_fast, candidates);
    std::vector<uint8_t> has_strong(static_cast<size_t>(n_rows * n_cols), 0);
    for (const cv::KeyPoint& k : candidates) has_strong[cell_index(k)] = 1;
    // Consecutive empty cells of a row are searched as one region (one FAST call per run).
    if (opt_.min_th_fast != opt_.ini_th_fast)
      for (int r = 0; r < n_rows; ++r)
        for (int c0 = 0; c0 < n_cols;) {
          if (has_strong[r * n_cols + c0]) {
            ++c0;
            continue;
          }
          int c1 = c0;
          while (c1 + 1 < n_cols && !has_strong[r * n_cols + c1 + 1]) ++c1;
          const int x0 = min_x + c0 * cw, y0 = min_y + r * ch;
          const int x1 = std::min(max_x, min_x + (c1 + 1) * cw), y1 = std::min(max_y, y0 + ch);
          c0 = c1 + 1;
          const cv::Rect region(
              cv::Point(std::max(0, x0 - kFastMargin), std::max(0, y0 - kFastMargin)),
              cv::Point(std::min(img.cols, x1 + kFastMargin),
                        std::min(img.rows, y1 + kFastMargin)));
          if (region.width < 7 || region.height < 7) continue;
          std::vector<cv::KeyPoint> weak;
          detect(region, opt_.min_th_fast, weak);
          for (const cv::KeyPoint& k : weak)
            if (k.pt.x >= x0 && k.pt.x < x1 && k.pt.y >= y0 && k.pt.y < y1 &&
                !has_strong[cell_index(k)])
              candidates.push_back(k);
        }
  }
  return describe_candidates(sc, allowed);
}

OrbFeatures OrbExtractor::extract_again(OrbScratch& scratch, const cv::Mat& allowed) const {
  if (scratch.pyramid.empty() || scratch.pyramid[0].empty())
    throw Error("ORB extraction again: no earlier extraction in the scratch");
  if (!allowed.empty() &&
      (allowed.type() != CV_8UC1 || allowed.size() != scratch.pyramid[0].size()))
    throw Error("ORB extraction: the allowed-area mask must be CV_8UC1 of the image's size");
  return describe_candidates(scratch, allowed);
}

OrbFeatures OrbExtractor::describe_candidates(OrbScratch& sc, const cv::Mat& allowed) const {
  OrbFeatures out;
  std::vector<cv::Mat> level_desc;
  for (size_t level = 0; level < sc.pyramid.size(); ++level) {
    const cv::Mat& img = sc.pyramid[level];
    const int min_x = kEdge - kFastMargin, min_y = kEdge - kFastMargin;
    const int max_x = img.cols - kEdge + kFastMargin, max_y = img.rows - kEdge + kFastMargin;
    if (max_x - min_x <= 0 || max_y - min_y <= 0) continue;
    // Every candidate, or those the allowed area keeps (a copy: the scratch keeps them all).
    std::vector<cv::KeyPoint> allowed_only;
    const std::vector<cv::KeyPoint>* from = &sc.candidates[level];
    if (!allowed.empty()) {
      const float scale = static_cast<float>(scales_[level]);
      std::copy_if(from->begin(), from->end(), std::back_inserter(allowed_only),
                   [&](const cv::KeyPoint& k) {
                     const int x = std::min(allowed.cols - 1, cvRound(k.pt.x * scale));
                     const int y = std::min(allowed.rows - 1, cvRound(k.pt.y * scale));
                     return allowed.at<uint8_t>(y, x) != 0;
                   });
      from = &allowed_only;
    }
    std::vector<cv::KeyPoint> kept =
        distribute(*from, static_cast<float>(min_x), static_cast<float>(min_y),
                   static_cast<float>(max_x), static_cast<float>(max_y), per_level_[level]);
    if (kept.empty()) continue;

    cv::Mat& smooth = sc.smooth[level];
    // ORB-SLAM's 7x7 Gaussian (sigma 2). A separable float filter would take half the time but
    // rounds differently by up to one grey level, which was enough to change keyframe choices
    // and the drift of the long synthetic loop (ATE 0.004 -> 0.011 m): kept bit-exact.
    if (smooth.empty())
      cv::GaussianBlur(img, smooth, cv::Size(7, 7), 2.0, 2.0, cv::BORDER_REFLECT_101);
    cv::Mat desc(static_cast<int>(kept.size()), 32, CV_8U);
    const float scale = static_cast<float>(scales_[level]);
    for (size_t i = 0; i < kept.size(); ++i) {
      cv::KeyPoint& k = kept[i];
      k.angle = intensity_centroid_angle(img, k.pt, centroid_weights_.data());
      k.octave = static_cast<int>(level);
      describe(smooth, k, pattern_x_.data(), pattern_y_.data(),
               desc.ptr<uint8_t>(static_cast<int>(i)));
      k.pt *= scale;
      k.size = kPatchSize * scale;
    }
    out.keypoints.insert(out.keypoints.end(), kept.begin(), kept.end());
    level_desc.push_back(desc);
  }
  if (!level_desc.empty()) {
    cv::vconcat(level_desc, out.descriptors);
  } else {
    out.descriptors.create(0, 32, CV_8U);
  }
  return out;
}

int OrbExtractor::distance(const uint8_t* a, const uint8_t* b) {
  int d = 0;
  for (int i = 0; i < 32; i += 8) {
    uint64_t x, y;
    std::memcpy(&x, a + i, 8);
    std::memcpy(&y, b + i, 8);
    d += __builtin_popcountll(x ^ y);
  }
  return d;
}

std::vector<cv::Point2f> undistort_keypoints(const std::vector<cv::KeyPoint>& kps, const cv::Mat& K,
                                             const cv::Mat& dist_coeffs) {
  std::vector<cv::Point2f> pts(kps.size());
  for (size_t i = 0; i < kps.size(); ++i) pts[i] = kps[i].pt;
  if (pts.empty() || cv::countNonZero(dist_coeffs) == 0) return pts;
  std::vector<cv::Point2f> out;
  cv::undistortPoints(pts, out, K, dist_coeffs, cv::noArray(), K);
  return out;
}

}  // namespace motionslam
