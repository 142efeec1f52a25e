// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "cutout.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "motionslam/core/error.h"
#include "motionslam/core/image_file.h"
#include "motionslam/core/stats.h"
#include "motionslam/core/text.h"
#include "motionslam/io/tum_sequence.h"

namespace motionslam::sim::detail {
namespace {

constexpr int kMinRegionPx = 100;
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

cv::Mat read_mask(const std::string& path, const std::string& key) {
  const cv::Mat m = read_image_file(path, cv::IMREAD_UNCHANGED, cat("key ", key, ".mask: mask"));
  if (m.type() != CV_8UC1)
    throw Error::at(path, 0, cat("key ", key, ".mask: expected an 8-bit single-channel mask"));
  return m;
}

// Labels of the regions of `sel`, largest first (ties: first in scan order), each >= kMinRegionPx.
std::vector<int> regions_by_area(const cv::Mat& sel, cv::Mat& labels) {
  cv::Mat stats, centroids;
  const int n = cv::connectedComponentsWithStats(sel, labels, stats, centroids, 8, CV_32S);
  std::vector<int> ids;
  for (int k = 1; k < n; ++k)
    if (stats.at<int>(k, cv::CC_STAT_AREA) >= kMinRegionPx) ids.push_back(k);
  std::stable_sort(ids.begin(), ids.end(), [&](int a, int b) {
    return stats.at<int>(a, cv::CC_STAT_AREA) > stats.at<int>(b, cv::CC_STAT_AREA);
  });
  return ids;
}

double median_depth(const cv::Mat& region, const cv::Mat& depth_m) {
  std::vector<float> z;
  for (int v = 0; v < region.rows; ++v)
    for (int u = 0; u < region.cols; ++u)
      if (region.at<uint8_t>(v, u) && depth_m.at<float>(v, u) > 0)
        z.push_back(depth_m.at<float>(v, u));
  if (z.size() < kMinRegionPx) return 0;
  return median_upper(z);
}

// Relief (m) of every region pixel; NaN where it is background. Pixels without depth take the
// value of the nearest pixel with depth.
cv::Mat relief_of(const cv::Mat& region, const cv::Mat& depth_m, double z_med, double max_relief) {
  cv::Mat relief(region.size(), CV_32FC1, cv::Scalar(kNaN));
  cv::Mat seeds(region.size(), CV_8UC1, cv::Scalar(255));  // 0 at region pixels with depth
  for (int v = 0; v < region.rows; ++v)
    for (int u = 0; u < region.cols; ++u) {
      const float z = depth_m.at<float>(v, u);
      if (!region.at<uint8_t>(v, u) || z <= 0) continue;
      seeds.at<uint8_t>(v, u) = 0;
      const double r = z - z_med;
      if (std::abs(r) <= max_relief) relief.at<float>(v, u) = static_cast<float>(r);
    }
  cv::Mat dist, labels;
  cv::distanceTransform(seeds, dist, labels, cv::DIST_L2, cv::DIST_MASK_5, cv::DIST_LABEL_PIXEL);
  std::vector<float> value_of(static_cast<size_t>(region.total()) + 1, kNaN);
  for (int v = 0; v < region.rows; ++v)
    for (int u = 0; u < region.cols; ++u)
      if (!seeds.at<uint8_t>(v, u))
        value_of[static_cast<size_t>(labels.at<int>(v, u))] = relief.at<float>(v, u);
  for (int v = 0; v < region.rows; ++v)
    for (int u = 0; u < region.cols; ++u)
      if (region.at<uint8_t>(v, u) && seeds.at<uint8_t>(v, u))
        relief.at<float>(v, u) = value_of[static_cast<size_t>(labels.at<int>(v, u))];
  return relief;
}

}  // namespace

Cutout load_cutout(const CutoutSpec& spec, const std::string& key) {
  const cv::Mat color = read_color_image(spec.image);
  const cv::Mat depth_m = read_depth_image(spec.depth, spec.depth_factor);
  const cv::Mat mask = read_mask(spec.mask, key);
  for (const auto& [path, m] :
       {std::pair<const std::string*, const cv::Mat*>{&spec.depth, &depth_m}, {&spec.mask, &mask}})
    if (m->size() != color.size())
      throw Error::at(*path, 0,
                      cat("key ", key, ": image is ", m->cols, "x", m->rows, " but ", spec.image,
                          " is ", color.cols, "x", color.rows));
  cv::Mat labels;
  const std::vector<int> ids = regions_by_area(mask == spec.mask_value, labels);
  if (spec.component >= static_cast<int>(ids.size()))
    throw Error::at(spec.mask, 0,
                    cat("key ", key, ".component: region ", spec.component, " does not exist; ",
                        "the mask has ", ids.size(), " regions of value ", spec.mask_value,
                        " with at least ", kMinRegionPx, " pixels"));
  const cv::Mat region = labels == ids[static_cast<size_t>(spec.component)];
  const double z_med = median_depth(region, depth_m);
  if (z_med <= 0)
    throw Error::at(spec.depth, 0,
                    cat("key ", key,
                        ": the region has (almost) no depth readings here; is it "
                        "blanked out?"));
  const cv::Mat relief = relief_of(region, depth_m, z_med, spec.max_relief_m);
  const cv::Mat kept = relief == relief;  // not NaN
  const cv::Rect box = cv::boundingRect(kept);
  Cutout c;
  c.pixels = cv::countNonZero(kept);
  int black = 0;
  double u_sum = 0;
  for (int v = box.y; v < box.y + box.height; ++v)
    for (int u = box.x; u < box.x + box.width; ++u) {
      if (!kept.at<uint8_t>(v, u)) continue;
      const cv::Vec3b p = color.at<cv::Vec3b>(v, u);
      black += p[0] == 0 && p[1] == 0 && p[2] == 0;
      u_sum += u - box.x + 0.5;
    }
  if (c.pixels < kMinRegionPx || black > c.pixels / 2)
    throw Error::at(
        spec.image, 0,
        cat("key ", key, ": the region is ", c.pixels < kMinRegionPx ? "empty" : "black",
            " in the colour image; is it blanked out?"));
  c.color = color(box).clone();
  c.relief_m = relief(box) * spec.scale;
  c.m_per_px_x = z_med / spec.fx * spec.scale;
  c.m_per_px_y = z_med / spec.fy * spec.scale;
  c.u_axis = u_sum / c.pixels;
  c.v_bottom = box.height;
  c.left_m = -c.u_axis * c.m_per_px_x;
  c.right_m = (box.width - c.u_axis) * c.m_per_px_x;
  c.height_m = box.height * c.m_per_px_y;
  double lo = 0, hi = 0;
  cv::minMaxIdx(c.relief_m, &lo, &hi, nullptr, nullptr, kept(box));
  c.max_relief_m = std::max(std::abs(lo), std::abs(hi));
  return c;
}

}  // namespace motionslam::sim::detail
