// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// ORB features as ORB-SLAM extracts them: a scale pyramid, FAST corners per grid cell with a
/// fallback threshold, a quadtree that spreads each level's budget over the image, orientation by
/// intensity centroid, and 256-bit steered BRIEF descriptors computed on the smoothed level image.
/// Keypoint coordinates are in level-0 pixels; `octave` is the pyramid level, `angle` degrees.

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

namespace motionslam {

class Settings;

struct OrbOptions {
  int n_features = 1000;      ///< total features over all levels (ORBextractor.nFeatures)
  double scale_factor = 1.2;  ///< pyramid scale between levels (ORBextractor.scaleFactor)
  int n_levels = 8;           ///< pyramid levels (ORBextractor.nLevels)
  int ini_th_fast = 20;       ///< FAST threshold tried first in a cell (ORBextractor.iniThFAST)
  int min_th_fast = 7;  ///< FAST threshold when the first finds nothing (ORBextractor.minThFAST)
  int cell_size = 30;   ///< FAST grid cell side, level pixels
  uint64_t pattern_seed = 0;  ///< seed of the BRIEF test pattern (fixed; part of the descriptor)

  static OrbOptions from_settings(const Settings& s);
  /// Throws Error for a value out of range (e.g. min_th_fast > ini_th_fast).
  void validate() const;
};

/// The extracted features of one image.
struct OrbFeatures {
  std::vector<cv::KeyPoint> keypoints;  ///< level-0 pixel coordinates (distorted, as detected)
  cv::Mat descriptors;                  ///< one row of 32 bytes (CV_8U) per keypoint
};

/// What one extraction computed, kept so that a second one on the same image with another
/// allowed area (OrbExtractor::extract_again) detects nothing again: the pyramid, each level's
/// FAST candidates (before any allowed-area mask) and the smoothed levels described so far.
struct OrbScratch {
  std::vector<cv::Mat> pyramid;
  std::vector<std::vector<cv::KeyPoint>> candidates;  ///< level pixels
  std::vector<cv::Mat> smooth;                        ///< empty until a level is described
};

class OrbExtractor {
 public:
  explicit OrbExtractor(const OrbOptions& opt = {});

  /// Extracts features from an 8-bit grey or BGR image. Deterministic.
  OrbFeatures extract(const cv::Mat& image) const { return extract(image, cv::Mat()); }
  /// The same, with FAST corners kept only where `allowed` (CV_8UC1, the image's size, level-0
  /// pixels) is non-zero; each level's budget is spread over the allowed part. An empty
  /// `allowed` allows everything (the result is then identical to extract(image)).
  /// `scratch` (optional) keeps what the extraction computed for extract_again().
  OrbFeatures extract(const cv::Mat& image, const cv::Mat& allowed,
                      OrbScratch* scratch = nullptr) const;
  /// The features of the image that `scratch` was filled from, with another allowed area: the
  /// result equals extract(image, allowed), without building the pyramid or running FAST again.
  OrbFeatures extract_again(OrbScratch& scratch, const cv::Mat& allowed) const;

  const OrbOptions& options() const { return opt_; }
  /// Scale of level i relative to level 0 (scale_factor^i).
  const std::vector<double>& scales() const { return scales_; }
  /// Feature budget of each level (proportional to the level's area; sums to n_features).
  const std::vector<int>& features_per_level() const { return per_level_; }
  /// The pyramid of the last extract() call is not kept; this builds one (level 0 = image).
  std::vector<cv::Mat> build_pyramid(const cv::Mat& gray) const;

  /// Hamming distance of two 32-byte descriptors.
  static int distance(const uint8_t* a, const uint8_t* b);
  static int distance(const cv::Mat& a, int row_a, const cv::Mat& b, int row_b) {
    return distance(a.ptr<uint8_t>(row_a), b.ptr<uint8_t>(row_b));
  }

 private:
  OrbFeatures describe_candidates(OrbScratch& scratch, const cv::Mat& allowed) const;

  OrbOptions opt_;
  std::vector<double> scales_;
  std::vector<int> per_level_;
  // Intensity-centroid weights over the 31 x 32 patch around a keypoint (u = -15..16, v =
  // -15..15; zero outside the radius-15 circle): u at [0, 992), v at [992, 1984).
  std::vector<int16_t> centroid_weights_;
  // 256 BRIEF test pairs (512 points, x and y apart) inside the radius-15 circle.
  std::vector<float> pattern_x_, pattern_y_;
};

/// Undistorted pixel coordinates of keypoints (identity when the camera has no distortion).
std::vector<cv::Point2f> undistort_keypoints(const std::vector<cv::KeyPoint>& kps, const cv::Mat& K,
                                             const cv::Mat& dist_coeffs);

}  // namespace motionslam
