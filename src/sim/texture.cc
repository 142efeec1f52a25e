// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "texture.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "motionslam/core/random.h"

namespace motionslam::sim::detail {
namespace {

// One layer of shapes: how many per square metre, how big, how far their colour is from the base.
struct Layer {
  double density;                     // shapes per square metre
  double size_min_m, size_max_m;      // log-uniform
  double contrast_min, contrast_max;  // grey-level offset of a shape from the base
  double saturated_prob;              // chance that a shape has its own (random) colour
  bool pictures = false;              // framed rectangles filled with their own detail
};

struct Style {
  cv::Vec3d base_lo, base_hi;  // BGR range of the base colour
  double base_variation;       // grey levels of the soft low-frequency variation
  std::vector<Layer> layers;   // drawn in this order, large shapes first within a layer
};

Style style_of(Material m) {
  const Layer speckle{150, 0.008, 0.03, 20, 50, 0.0};
  switch (m) {
    case Material::Wall:
      return {{175, 185, 190},
              {225, 230, 235},
              14,
              {{0.45, 0.30, 0.90, 40, 110, 0.6, true}, {40, 0.02, 0.12, 30, 90, 0.3}, speckle}};
    case Material::Floor:
      return {{60, 80, 100},
              {110, 130, 150},
              18,
              {{0.12, 0.7, 1.5, 25, 60, 0.5, true}, {30, 0.03, 0.20, 25, 70, 0.25}, speckle}};
    case Material::Ceiling:
      return {{195, 198, 202},
              {228, 230, 232},
              10,
              {{0.25, 0.35, 0.8, 30, 60, 0.0},
               {10, 0.03, 0.15, 25, 60, 0.1},
               {40, 0.01, 0.035, 15, 35, 0}}};
    case Material::Furniture:
      return {{40, 60, 80},
              {150, 160, 170},
              16,
              {{90, 0.02, 0.15, 35, 100, 0.4}, {120, 0.006, 0.02, 20, 50, 0}}};
    case Material::Books:
      return {{30, 30, 30}, {90, 90, 90}, 10, {}};
    case Material::Screen:
      return {{15, 15, 15}, {40, 40, 40}, 6, {{200, 0.01, 0.10, 60, 180, 0.6}}};
    case Material::Cardboard:
      return {{60, 110, 150},
              {90, 140, 180},
              12,
              {{170, 0.015, 0.10, 40, 110, 0.45}, {150, 0.006, 0.02, 20, 50, 0}}};
    case Material::Cloth:
      return {{40, 40, 40},
              {200, 200, 200},
              14,
              {{240, 0.015, 0.08, 45, 120, 0.5}, {150, 0.008, 0.025, 25, 60, 0}}};
    case Material::Trousers:
      return {{30, 30, 40},
              {110, 100, 90},
              10,
              {{140, 0.015, 0.06, 40, 100, 0.3}, {150, 0.008, 0.025, 20, 50, 0}}};
    case Material::Skin:
    case Material::Face:
      return {{80, 110, 150}, {140, 170, 215}, 10, {{60, 0.008, 0.03, 20, 45, 0}}};
  }
  return {};
}

cv::Scalar clamp_colour(const cv::Vec3d& c) {
  return cv::Scalar(std::clamp(c[0], 0.0, 255.0), std::clamp(c[1], 0.0, 255.0),
                    std::clamp(c[2], 0.0, 255.0));
}

cv::Vec3d lerp(const cv::Vec3d& a, const cv::Vec3d& b, double t) {
  return a + (b - a) * t;
}

cv::Vec3d random_colour(Rng& rng) {
  // Hue on a colour wheel, moderate saturation, any brightness.
  const double h = rng.uniform(0, 6);
  const double v = rng.uniform(50, 240), s = rng.uniform(0.3, 0.9);
  const double c = v * s, x = c * (1 - std::abs(std::fmod(h, 2.0) - 1)), m = v - c;
  double r = 0, g = 0, b = 0;
  switch (static_cast<int>(h)) {
    case 0:
      r = c, g = x;
      break;
    case 1:
      r = x, g = c;
      break;
    case 2:
      g = c, b = x;
      break;
    case 3:
      g = x, b = c;
      break;
    case 4:
      r = x, b = c;
      break;
    default:
      r = c, b = x;
      break;
  }
  return {b + m, g + m, r + m};
}

// Offsets the colour by +-[lo, hi] grey levels, towards whichever side has room.
cv::Vec3d contrasted(Rng& rng, const cv::Vec3d& base, double lo, double hi) {
  const double mean = (base[0] + base[1] + base[2]) / 3;
  double d = rng.uniform(lo, hi);
  if (mean + d > 245 || (mean - d > 10 && rng.bernoulli(0.5))) d = -d;
  const double tint = rng.uniform(-12, 12);
  return {base[0] + d - tint, base[1] + d, base[2] + d + tint};
}

cv::Vec3d soft_base(cv::Mat& img, Rng& rng, const Style& st, double ppm) {
  const cv::Vec3d base = lerp(st.base_lo, st.base_hi, rng.uniform());
  img.setTo(clamp_colour(base));
  const double cell_m = 0.35;
  const int gw = std::max(2, static_cast<int>(img.cols / (cell_m * ppm)) + 2);
  const int gh = std::max(2, static_cast<int>(img.rows / (cell_m * ppm)) + 2);
  std::vector<double> grid(static_cast<size_t>(gw) * gh);
  for (auto& g : grid) g = rng.uniform(-1, 1);
  // Smooth interpolation of the grid (our own arithmetic, so that the bytes do not depend on
  // which SIMD path an OpenCV build takes).
  const double sx = static_cast<double>(gw - 1) / img.cols,
               sy = static_cast<double>(gh - 1) / img.rows;
  auto smooth = [](double a) { return a * a * (3 - 2 * a); };
  for (int y = 0; y < img.rows; ++y) {
    const double gy = (y + 0.5) * sy;
    const int y0 = std::min(gh - 2, static_cast<int>(gy));
    const double wy = smooth(gy - y0);
    auto* row = img.ptr<cv::Vec3b>(y);
    for (int x = 0; x < img.cols; ++x) {
      const double gx = (x + 0.5) * sx;
      const int x0 = std::min(gw - 2, static_cast<int>(gx));
      const double wx = smooth(gx - x0);
      const double* g0 = &grid[static_cast<size_t>(y0) * gw + x0];
      const double* g1 = g0 + gw;
      const double v =
          (1 - wy) * ((1 - wx) * g0[0] + wx * g0[1]) + wy * ((1 - wx) * g1[0] + wx * g1[1]);
      const double d = v * st.base_variation;
      for (int c = 0; c < 3; ++c) row[x][c] = cv::saturate_cast<uchar>(row[x][c] + d);
    }
  }
  return base;
}

void draw_layer(cv::Mat& img, Rng& rng, const Layer& L, const cv::Vec3d& base, double ppm);

// A framed picture (poster, rug): a rectangle of its own colour with dense detail inside.
void draw_picture(cv::Mat& img, Rng& rng, const cv::Rect& r, const cv::Vec3d& colour, double ppm) {
  const cv::Rect inside = r & cv::Rect(0, 0, img.cols, img.rows);
  if (inside.width < 4 || inside.height < 4) return;
  const int frame = std::max(2, cvRound(rng.uniform(0.01, 0.03) * ppm));
  cv::rectangle(img, r, clamp_colour(contrasted(rng, colour, 60, 120)), cv::FILLED);
  const cv::Rect in2 =
      cv::Rect(r.x + frame, r.y + frame, r.width - 2 * frame, r.height - 2 * frame) &
      cv::Rect(0, 0, img.cols, img.rows);
  if (in2.width < 4 || in2.height < 4) return;
  cv::Mat roi = img(in2);
  roi.setTo(clamp_colour(colour));
  const Layer detail{260, 0.015, 0.12, 40, 120, 0.6};
  draw_layer(roi, rng, detail, colour, ppm);
}

void draw_layer(cv::Mat& img, Rng& rng, const Layer& L, const cv::Vec3d& base, double ppm) {
  struct Shape {
    double size;
    int type;
    cv::Point2d c;
    double aspect, angle;
    cv::Vec3d colour;
    int thickness;
  };
  const double area_m2 = img.cols * img.rows / (ppm * ppm);
  const double expected = L.density * area_m2;
  const int n = static_cast<int>(std::floor(expected)) +
                (rng.bernoulli(expected - std::floor(expected)) ? 1 : 0);
  std::vector<Shape> shapes;
  shapes.reserve(n);
  const double lmin = std::log(L.size_min_m), lmax = std::log(L.size_max_m);
  for (int i = 0; i < n; ++i) {
    Shape s;
    s.size = std::exp(rng.uniform(lmin, lmax)) * ppm;
    const double u = rng.uniform();
    s.type = L.pictures ? 4 : u < 0.42 ? 0 : u < 0.62 ? 1 : u < 0.88 ? 2 : 3;
    s.c = {rng.uniform(-0.05, 1.05) * img.cols, rng.uniform(-0.05, 1.05) * img.rows};
    s.aspect =
        std::exp(rng.uniform(std::log(L.pictures ? 0.6 : 0.25), std::log(L.pictures ? 1.7 : 4.0)));
    s.angle = rng.uniform(0, 180);
    s.colour = rng.bernoulli(L.saturated_prob)
                   ? random_colour(rng)
                   : contrasted(rng, base, L.contrast_min, L.contrast_max);
    s.thickness = std::max(1, static_cast<int>(s.size * rng.uniform(0.06, 0.2)));
    shapes.push_back(s);
  }
  // Large shapes first, so that small detail stays on top.
  std::stable_sort(shapes.begin(), shapes.end(),
                   [](const Shape& a, const Shape& b) { return a.size > b.size; });
  for (const auto& s : shapes) {
    const double w = s.size * std::sqrt(s.aspect), h = s.size / std::sqrt(s.aspect);
    const cv::Scalar col = clamp_colour(s.colour);
    const cv::Point p0(cvRound(s.c.x - w / 2), cvRound(s.c.y - h / 2));
    const cv::Point p1(cvRound(s.c.x + w / 2), cvRound(s.c.y + h / 2));
    switch (s.type) {
      case 0:
        cv::rectangle(img, p0, p1, col, cv::FILLED);
        break;
      case 1: {
        cv::Point2f pts[4];
        cv::RotatedRect(cv::Point2f(s.c), cv::Size2f(w, h), static_cast<float>(s.angle))
            .points(pts);
        cv::Point ip[4];
        for (int k = 0; k < 4; ++k) ip[k] = cv::Point(cvRound(pts[k].x), cvRound(pts[k].y));
        cv::fillConvexPoly(img, ip, 4, col, cv::LINE_8);
        break;
      }
      case 2:
        cv::ellipse(img, cv::Point(cvRound(s.c.x), cvRound(s.c.y)),
                    cv::Size(std::max(1, cvRound(w / 2)), std::max(1, cvRound(h / 2))), s.angle, 0,
                    360, col, cv::FILLED, cv::LINE_8);
        break;
      case 3:
        cv::rectangle(img, p0, p1, col, s.thickness);
        break;
      default:
        draw_picture(img, rng, cv::Rect(p0, p1), s.colour, ppm);
        break;
    }
  }
}

// Shelves of book spines: vertical bars of random width, height and colour in rows.
void draw_books(cv::Mat& img, Rng& rng, double ppm) {
  const double shelf_m = 0.32;
  for (double y0 = 0; y0 < img.rows; y0 += shelf_m * ppm) {
    const int y1 = std::min(img.rows - 1, cvRound(y0 + shelf_m * ppm));
    cv::rectangle(img, cv::Point(0, cvRound(y0)), cv::Point(img.cols - 1, cvRound(y0 + 0.02 * ppm)),
                  cv::Scalar(30, 50, 70), cv::FILLED);
    double x = rng.uniform(0, 0.05) * ppm;
    while (x < img.cols) {
      const double w = rng.uniform(0.015, 0.06) * ppm;
      if (rng.bernoulli(0.12)) {  // a gap
        x += w * 1.5;
        continue;
      }
      const double h = rng.uniform(0.55, 0.92) * shelf_m * ppm;
      const cv::Vec3d c = random_colour(rng);
      cv::rectangle(img, cv::Point(cvRound(x), cvRound(y1 - h)), cv::Point(cvRound(x + w), y1),
                    clamp_colour(c), cv::FILLED);
      if (rng.bernoulli(0.6)) {  // a label band
        const double ly = y1 - h * rng.uniform(0.3, 0.8);
        cv::rectangle(img, cv::Point(cvRound(x + w * 0.15), cvRound(ly)),
                      cv::Point(cvRound(x + w * 0.85), cvRound(ly + 0.015 * ppm)),
                      clamp_colour(contrasted(rng, c, 60, 120)), cv::FILLED);
      }
      x += w + 1;
    }
  }
}

// A face: hair on top, eyes, mouth, on a skin base; the texture's top row is the part's top.
void draw_face_features(cv::Mat& img, Rng& rng, double ppm) {
  const cv::Vec3d hair(rng.uniform(10, 60), rng.uniform(20, 70), rng.uniform(30, 90));
  cv::rectangle(img, cv::Point(0, 0), cv::Point(img.cols - 1, cvRound(img.rows * 0.3)),
                clamp_colour(hair), cv::FILLED);
  const int ey = cvRound(img.rows * 0.45);
  for (double fx : {0.3, 0.7})
    cv::circle(img, cv::Point(cvRound(img.cols * fx), ey), std::max(1, cvRound(0.012 * ppm)),
               cv::Scalar(30, 30, 30), cv::FILLED);
  cv::rectangle(img, cv::Point(cvRound(img.cols * 0.35), cvRound(img.rows * 0.72)),
                cv::Point(cvRound(img.cols * 0.65), cvRound(img.rows * 0.76)),
                cv::Scalar(60, 60, 140), cv::FILLED);
}

// The next mip level: each texel the rounded mean of a 2 x 2 block (integer arithmetic).
cv::Mat half_size(const cv::Mat& src) {
  cv::Mat dst(src.rows / 2, src.cols / 2, CV_8UC3);
  for (int y = 0; y < dst.rows; ++y) {
    const auto* a = src.ptr<cv::Vec3b>(2 * y);
    const auto* b = src.ptr<cv::Vec3b>(2 * y + 1);
    auto* d = dst.ptr<cv::Vec3b>(y);
    for (int x = 0; x < dst.cols; ++x)
      for (int c = 0; c < 3; ++c)
        d[x][c] = static_cast<uchar>(
            (a[2 * x][c] + a[2 * x + 1][c] + b[2 * x][c] + b[2 * x + 1][c] + 2) / 4);
  }
  return dst;
}

}  // namespace

uint64_t mix_seed(uint64_t a, uint64_t b) {
  uint64_t z = a * 0x9E3779B97F4A7C15ULL + b + 0x632BE59BD9B4E019ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

Texture make_texture(Material m, double width_m, double height_m, double texels_per_m,
                     uint64_t seed, const cv::Vec3d& tint) {
  Rng rng(seed);
  Texture t;
  t.texels_per_m = texels_per_m;
  const int w = std::max(4, static_cast<int>(std::ceil(width_m * texels_per_m)));
  const int h = std::max(4, static_cast<int>(std::ceil(height_m * texels_per_m)));
  cv::Mat img(h, w, CV_8UC3);
  Style st = style_of(m);
  if (tint[0] >= 0) st.base_lo = st.base_hi = tint;
  const cv::Vec3d base = soft_base(img, rng, st, texels_per_m);
  if (m == Material::Books) draw_books(img, rng, texels_per_m);
  for (const auto& layer : st.layers) draw_layer(img, rng, layer, base, texels_per_m);
  if (m == Material::Face) draw_face_features(img, rng, texels_per_m);
  t.levels.push_back(img);
  while (t.levels.size() < 4 && t.levels.back().cols >= 8 && t.levels.back().rows >= 8) {
    t.levels.push_back(half_size(t.levels.back()));
  }
  // Four bytes per texel: the renderer reads a texel with one 32-bit load.
  for (auto& level : t.levels) cv::cvtColor(level, level, cv::COLOR_BGR2BGRA);
  return t;
}

}  // namespace motionslam::sim::detail
