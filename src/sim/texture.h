// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
// Procedural textures (internal to sim): random rectangles, blobs and rings of varied size and
// contrast over a softly varying base, so that ORB finds many stable, non-periodic corners at
// 1-5 m. Each texture keeps a few mip levels (2x, 4x, 8x smaller) against aliasing at distance.

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

namespace motionslam::sim::detail {

enum class Material {
  Wall,
  Floor,
  Ceiling,
  Furniture,
  Books,
  Screen,
  Cardboard,
  Cloth,
  Trousers,
  Skin,
  Face  ///< skin with hair, eyes and mouth
};

struct Texture {
  std::vector<cv::Mat> levels;  ///< CV_8UC4 BGRA; level k has 2^-k the resolution of level 0
  double texels_per_m = 200;    ///< of level 0
};

/// A texture of width_m x height_m metres. `tint` (BGR, 0-255) sets the base colour of cloth;
/// other materials pick their colours from the seed.
Texture make_texture(Material m, double width_m, double height_m, double texels_per_m,
                     uint64_t seed, const cv::Vec3d& tint = cv::Vec3d(-1, -1, -1));

/// Mixes values into one seed (splitmix64-style), for per-surface texture seeds.
uint64_t mix_seed(uint64_t a, uint64_t b);

}  // namespace motionslam::sim::detail
