// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// The rasteriser. Per frame: every visible quad is moved to the camera frame, clipped against the
// near plane and projected; per face, 1/z and texel/z are affine in the pixel coordinates (u, v),
// so one pass fills a z-buffer of 1/z and the face id over row spans of the projected convex
// polygon, and a second pass shades each pixel once: texel = (texel/z) / (1/z), bilinear from the
// mip level that fits the pixel's footprint, times the face's flat shading. Cut-outs of real
// people are upright billboards that face the camera: each pixel's ray meets the billboard's
// plane, and the cut-out's pixel there gives the colour and a depth relief behind or before the
// plane. The sensor model then turns the exact depth into Kinect-like readings.
#include "motionslam/sim/renderer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "motionslam/core/error.h"
#include "motionslam/core/random.h"
#include "world_impl.h"

namespace motionslam::sim {
namespace {
using detail::PosedPart;
using detail::Texture;

constexpr double kNear = 0.02;  // m, near clipping plane
constexpr uint64_t kDepthStream = 0x6465707468ULL;
constexpr uint64_t kColorStream = 0x636F6C6F72ULL;

// 65536 standard normal values (mean 0, std 1 exactly), drawn once from a fixed seed; noise
// indexes it with 16 random bits, which is fast and the same everywhere.
const std::vector<float>& normal_table() {
  static const std::vector<float> table = [] {
    std::vector<double> v(65536);
    Rng rng(0x5EEDF00DULL);
    double mean = 0;
    for (auto& x : v) mean += (x = rng.normal());
    mean /= v.size();
    double var = 0;
    for (auto& x : v) var += (x - mean) * (x - mean);
    const double sd = std::sqrt(var / v.size());
    std::vector<float> out(v.size());
    for (size_t i = 0; i < v.size(); ++i) out[i] = static_cast<float>((v[i] - mean) / sd);
    return out;
  }();
  return table;
}

// 16-bit random indices from one Rng, four per draw.
class IndexStream {
 public:
  explicit IndexStream(Rng rng) : rng_(rng) {}
  uint16_t next() {
    if (left_ == 0) {
      bits_ = rng_.next_u64();
      left_ = 4;
    }
    const auto v = static_cast<uint16_t>(bits_ & 0xFFFF);
    bits_ >>= 16;
    --left_;
    return v;
  }
  double uniform() { return rng_.uniform(); }

 private:
  Rng rng_;
  uint64_t bits_ = 0;
  int left_ = 0;
};

struct Level {
  const uint8_t* data;
  size_t step;
  int cols, rows;
  float sx, sy;  // texel scale from level 0
};

struct Face {
  double iz[3];       // 1/z = iz0 u + iz1 v + iz2
  double sz[3];       // texel x / z at level 0
  double tz[3];       // texel y / z at level 0
  double plane_dist;  // distance of the face's plane from the camera centre (m)
  double footprint;   // texels (level 0) per metre, divided by the focal length
  Level lv[4];
  int max_level;
  int brightness;  // flat shading, 1/256 units (<= 256)
  uint8_t instance;
};

inline int fast_floor(float v) {
  const int i = static_cast<int>(v);
  return v < i ? i - 1 : i;
}

inline double kinect_sigma(double z) {
  return 0.0012 + 0.0019 * (z - 0.4) * (z - 0.4);
}

struct Poly {
  double x[8], y[8];
  int n = 0;
};

}  // namespace

double kinect_depth_sigma(double z_m) {
  return kinect_sigma(z_m);
}

RgbdImage RenderedFrame::to_rgbd(double timestamp) const {
  RgbdImage im;
  im.timestamp = timestamp;
  im.color = color;
  depth.convertTo(im.depth_m, CV_32F, 1.0 / depth_factor);
  return im;
}

struct Renderer::Impl {
  PinholeRgbd cam;
  SensorSpec sensor;
  uint64_t seed = 0;
  int W = 0, H = 0;
  std::vector<float> zbuf;
  std::vector<int32_t> fid;
  std::vector<float> rnorm;  // |(x', y', 1)| per pixel
  std::vector<float> inv_rnorm;
  std::vector<uint8_t> graze;
  std::vector<Face> faces;
  std::vector<PosedPart> parts;
  std::vector<uint16_t> accum;  // motion blur
  std::vector<detail::PosedCutout> cutouts;
  std::vector<cv::Vec3b> bb_color;   // colour of billboard pixels (fid <= -2)
  std::vector<uint8_t> bb_instance;  // instance of billboard slot k (fid = -2 - k)

  Impl(const PinholeRgbd& c, const SensorSpec& s, uint64_t sd) : cam(c), sensor(s), seed(sd) {
    cam.validate();
    W = cam.width;
    H = cam.height;
    zbuf.resize(static_cast<size_t>(W) * H);
    fid.resize(zbuf.size());
    bb_color.resize(zbuf.size());
    graze.resize(zbuf.size());
    rnorm.resize(zbuf.size());
    inv_rnorm.resize(zbuf.size());
    for (int v = 0; v < H; ++v)
      for (int u = 0; u < W; ++u) {
        const double x = (u - cam.cx) / cam.fx, y = (v - cam.cy) / cam.fy;
        const double r = std::sqrt(x * x + y * y + 1);
        rnorm[static_cast<size_t>(v) * W + u] = static_cast<float>(r);
        inv_rnorm[static_cast<size_t>(v) * W + u] = static_cast<float>(1 / r);
      }
  }

  // affine(M): r(u, v) . M as coefficients of u, v, 1, with r = ((u - cx)/fx, (v - cy)/fy, 1).
  void affine(const Vec3& M, double out[3]) const {
    out[0] = M.x() / cam.fx;
    out[1] = M.y() / cam.fy;
    out[2] = M.z() - M.x() * cam.cx / cam.fx - M.y() * cam.cy / cam.fy;
  }

  void raster(const Poly& p, int face_index) {
    const Face& F = faces[face_index];
    double area2 = 0, ymin = 1e300, ymax = -1e300;
    for (int i = 0; i < p.n; ++i) {
      const int j = (i + 1) % p.n;
      area2 += p.x[i] * p.y[j] - p.x[j] * p.y[i];
      ymin = std::min(ymin, p.y[i]);
      ymax = std::max(ymax, p.y[i]);
    }
    if (std::abs(area2) < 1e-9) return;
    const double sg = area2 > 0 ? 1.0 : -1.0;
    const int y0 = std::max(0, static_cast<int>(std::ceil(ymin)));
    const int y1 = std::min(H - 1, static_cast<int>(std::floor(ymax)));
    // Edge i: inside where a_i x + b_i + c_i y >= 0.
    double ea[8], eb[8], ec[8];
    for (int i = 0; i < p.n; ++i) {
      const int j = (i + 1) % p.n;
      const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i];
      ea[i] = -sg * dy;
      ec[i] = sg * dx;
      eb[i] = sg * (dy * p.x[i] - dx * p.y[i]);
    }
    for (int y = y0; y <= y1; ++y) {
      double lo = 0, hi = W - 1;
      bool empty = false;
      for (int i = 0; i < p.n; ++i) {
        const double b = eb[i] + ec[i] * y;
        if (ea[i] > 0) {
          lo = std::max(lo, -b / ea[i]);
        } else if (ea[i] < 0) {
          hi = std::min(hi, -b / ea[i]);
        } else if (b < 0) {
          empty = true;
        }
      }
      if (empty || lo > hi) continue;
      const int xs = static_cast<int>(std::ceil(lo)), xe = static_cast<int>(std::floor(hi));
      float* zb = zbuf.data() + static_cast<size_t>(y) * W;
      int32_t* fb = fid.data() + static_cast<size_t>(y) * W;
      double iz = F.iz[0] * xs + F.iz[1] * y + F.iz[2];
      for (int x = xs; x <= xe; ++x, iz += F.iz[0]) {
        const float izf = static_cast<float>(iz);
        if (izf > zb[x]) {
          zb[x] = izf;
          fb[x] = face_index;
        }
      }
    }
  }

  // Moves the scene to the camera at time t and fills the z-buffer and face ids.
  void rasterise(const World& world, double t, const SE3& T_wc) {
    const auto& w = world.impl();
    w.posed_parts(t, parts);
    faces.clear();
    std::fill(zbuf.begin(), zbuf.end(), 0.0f);
    std::fill(fid.begin(), fid.end(), -1);
    const SE3 T_cw = T_wc.inverse();
    const double xr = (W - 0.5 - cam.cx) / cam.fx, xl = (-0.5 - cam.cx) / cam.fx;
    const double yb = (H - 0.5 - cam.cy) / cam.fy, yt = (-0.5 - cam.cy) / cam.fy;
    const double fmean = 0.5 * (cam.fx + cam.fy);
    for (const auto& pp : parts) {
      const SE3 T_cp = T_cw * pp.T_wp;
      const Mat3 R_cp = T_cp.rotation_matrix();
      const Mat3 R_wp = pp.T_wp.rotation_matrix();
      for (const auto& q : pp.part->quads) {
        const Vec3 O = T_cp * q.origin;
        const Vec3 E1 = R_cp * q.e1, E2 = R_cp * q.e2;
        const Vec3 N = E1.cross(E2);
        const double d = N.dot(O);
        if (!(d < 0)) continue;  // back face or edge-on
        Vec3 v[4] = {O, O + E1, O + E1 + E2, O + E2};
        // Frustum rejection: all corners outside one side plane.
        bool out_l = true, out_r = true, out_t = true, out_b = true, out_n = true;
        for (const auto& c : v) {
          out_n &= c.z() < kNear;
          out_l &= c.x() < xl * c.z();
          out_r &= c.x() > xr * c.z();
          out_t &= c.y() < yt * c.z();
          out_b &= c.y() > yb * c.z();
        }
        if (out_n || out_l || out_r || out_t || out_b) continue;
        // Clip against z >= kNear (Sutherland-Hodgman), then project.
        Vec3 clipped[8];
        int n = 0;
        for (int i = 0; i < 4; ++i) {
          const Vec3& a = v[i];
          const Vec3& b = v[(i + 1) % 4];
          const bool ina = a.z() >= kNear, inb = b.z() >= kNear;
          if (ina) clipped[n++] = a;
          if (ina != inb) clipped[n++] = a + (b - a) * ((kNear - a.z()) / (b.z() - a.z()));
        }
        if (n < 3) continue;
        Poly poly;
        poly.n = n;
        for (int i = 0; i < n; ++i) {
          poly.x[i] = cam.fx * clipped[i].x() / clipped[i].z() + cam.cx;
          poly.y[i] = cam.fy * clipped[i].y() / clipped[i].z() + cam.cy;
        }
        Face F;
        double an[3];
        affine(N, an);
        for (int k = 0; k < 3; ++k) F.iz[k] = an[k] / d;
        const double L1 = q.e1.norm() * q.texture->texels_per_m;
        const double L2 = q.e2.norm() * q.texture->texels_per_m;
        const Vec3 M1 = E2.cross(N), M2 = E1.cross(N);
        double a1[3], a2[3];
        affine(M1, a1);
        affine(M2, a2);
        const double o1 = O.dot(M1), o2 = O.dot(M2);
        const double k1 = E1.dot(M1), k2 = E2.dot(M2);
        for (int k = 0; k < 3; ++k) {
          F.sz[k] = L1 * (a1[k] - o1 * F.iz[k]) / k1;
          F.tz[k] = L2 * (F.iz[k] - (a2[k] - o2 * F.iz[k]) / k2);  // row 0 at t = 1 (upright)
        }
        F.plane_dist = -d / N.norm();
        F.footprint = q.texture->texels_per_m / fmean;
        const auto& levels = q.texture->levels;
        F.max_level = std::min(3, static_cast<int>(levels.size()) - 1);
        for (int k = 0; k <= F.max_level; ++k) {
          const cv::Mat& L = levels[k];
          F.lv[k] = {L.data,
                     L.step[0],
                     L.cols,
                     L.rows,
                     static_cast<float>(L.cols) / levels[0].cols,
                     static_cast<float>(L.rows) / levels[0].rows};
        }
        const Vec3 n_w = (R_wp * q.e1.cross(q.e2)).normalized();
        F.brightness =
            static_cast<int>(std::lround(256 * (0.55 + 0.45 * (0.5 + 0.5 * n_w.dot(w.light_w)))));
        F.instance = pp.part->instance;
        faces.push_back(F);
        raster(poly, static_cast<int>(faces.size()) - 1);
      }
    }
    w.posed_cutouts(t, cutouts);
    bb_instance.clear();
    for (const auto& pc : cutouts) billboard(pc, T_wc, T_cw);
  }

  // Pixel bounds [u0, u1] x [v0, v1] of the billboard rectangle (world corners), the whole image
  // when a corner is behind the near plane; false when it is entirely outside the image.
  bool bounds(const SE3& T_cw, const Vec3 (&corner)[4], int& u0, int& v0, int& u1, int& v1) const {
    double umin = 1e300, umax = -1e300, vmin = 1e300, vmax = -1e300;
    for (const Vec3& c : corner) {
      const Vec3 p = T_cw * c;
      if (p.z() <= kNear) {
        umin = vmin = 0, umax = W - 1, vmax = H - 1;
        break;
      }
      const double u = cam.fx * p.x() / p.z() + cam.cx, v = cam.fy * p.y() / p.z() + cam.cy;
      umin = std::min(umin, u), umax = std::max(umax, u);
      vmin = std::min(vmin, v), vmax = std::max(vmax, v);
    }
    u0 = static_cast<int>(std::max(0.0, std::floor(umin)));
    v0 = static_cast<int>(std::max(0.0, std::floor(vmin)));
    u1 = static_cast<int>(std::min(W - 1.0, std::ceil(umax)));
    v1 = static_cast<int>(std::min(H - 1.0, std::ceil(vmax)));
    return u0 <= u1 && v0 <= v1;
  }

  // One cut-out into the z-buffer: an upright billboard through its bottom centre that faces the
  // camera (normal n, horizontal); colour and relief from its pixel where the ray meets the plane.
  void billboard(const detail::PosedCutout& pc, const SE3& T_wc, const SE3& T_cw) {
    const detail::Cutout& k = *pc.cutout;
    const Vec3 O = pc.T_wo.translation(), C = T_wc.translation();
    Vec3 n(C.x() - O.x(), C.y() - O.y(), 0);
    if (n.norm() < 1e-6) return;  // the camera right above it: seen edge-on
    n.normalize();
    const Vec3 r = Vec3::UnitZ().cross(n);  // the viewer's right
    const Vec3 corner[4] = {O + r * k.left_m, O + r * k.right_m,
                            O + r * k.left_m + Vec3(0, 0, k.height_m),
                            O + r * k.right_m + Vec3(0, 0, k.height_m)};
    int u0, v0, u1, v1;
    if (!bounds(T_cw, corner, u0, v0, u1, v1)) return;
    const Mat3 R_cw = T_cw.rotation_matrix();
    const Vec3 Oc = T_cw * O, nc = R_cw * n, rc = R_cw * r, zc = R_cw * Vec3::UnitZ();
    const double plane = nc.dot(Oc);
    const int slot = static_cast<int>(bb_instance.size());
    bb_instance.push_back(pc.instance);
    for (int v = v0; v <= v1; ++v) {
      const double y = (v - cam.cy) / cam.fy;
      for (int u = u0; u <= u1; ++u) {
        const double x = (u - cam.cx) / cam.fx;
        const double den = nc.x() * x + nc.y() * y + nc.z();
        if (std::abs(den) < 1e-12) continue;
        const double lam = plane / den;  // depth of the plane along this ray
        if (lam <= kNear) continue;
        const Vec3 d(lam * x - Oc.x(), lam * y - Oc.y(), lam - Oc.z());
        const int col = fast_floor(static_cast<float>(k.u_axis + d.dot(rc) / k.m_per_px_x));
        const int row = fast_floor(static_cast<float>(k.v_bottom - d.dot(zc) / k.m_per_px_y));
        if (col < 0 || row < 0 || col >= k.color.cols || row >= k.color.rows) continue;
        const float relief = k.relief_m.at<float>(row, col);
        if (std::isnan(relief)) continue;
        const double z = lam - relief * nc.z();  // relief is along -n, away from the camera
        if (z <= kNear) continue;
        const size_t i = static_cast<size_t>(v) * W + u;
        const float iz = static_cast<float>(1.0 / z);
        if (iz <= zbuf[i]) continue;
        zbuf[i] = iz;
        fid[i] = -2 - slot;
        bb_color[i] = k.color.at<cv::Vec3b>(row, col);
      }
    }
  }

  // Shades every pixel: colour (and, when `full`, exact depth, grazing flags and instances).
  void shade(cv::Mat& color, RenderedFrame* full) {
    const float cos_max = static_cast<float>(std::cos(sensor.max_incidence_deg * M_PI / 180.0));
    for (int y = 0; y < H; ++y) {
      auto* crow = color.ptr<cv::Vec3b>(y);
      float* drow = full ? full->depth_true_m.ptr<float>(y) : nullptr;
      uint8_t* irow = full ? full->instances.ptr<uint8_t>(y) : nullptr;
      const size_t base = static_cast<size_t>(y) * W;
      const int32_t* frow = fid.data() + base;
      const float* rn = rnorm.data() + base;
      const float* irn = inv_rnorm.data() + base;
      uint8_t* gz = graze.data() + base;
      int x = 0;
      while (x < W) {
        // A run of pixels of one face: its quantities advance by constant steps along the row.
        const int32_t f = frow[x];
        int end = x + 1;
        while (end < W && frow[end] == f) ++end;
        if (f == -1) {
          for (; x < end; ++x) {
            crow[x] = cv::Vec3b(0, 0, 0);
            if (full) drow[x] = 0, irow[x] = 0, gz[x] = 1;
          }
          continue;
        }
        if (f < -1) {  // a billboard: real colour, no shading, always a reading
          const uint8_t instance = bb_instance[static_cast<size_t>(-2 - f)];
          for (; x < end; ++x) {
            crow[x] = bb_color[base + x];
            if (full) drow[x] = 1.0f / zbuf[base + x], irow[x] = instance, gz[x] = 0;
          }
          continue;
        }
        const Face& F = faces[f];
        double iz = F.iz[0] * x + F.iz[1] * y + F.iz[2];
        double sn = F.sz[0] * x + F.sz[1] * y + F.sz[2];
        double tn = F.tz[0] * x + F.tz[1] * y + F.tz[2];
        const double diz = F.iz[0], dsn = F.sz[0], dtn = F.tz[0];
        const double pd = F.plane_dist;
        const float fpk = static_cast<float>(F.footprint);
        const int bright = F.brightness, max_level = F.max_level;
        for (; x < end; ++x, iz += diz, sn += dsn, tn += dtn) {
          const double z = 1.0 / iz;
          const float zf = static_cast<float>(z);
          const float cosang = static_cast<float>(pd * iz) * irn[x];
          // Footprint of the pixel on the surface in level-0 texels, squared and stretched by
          // 1/cos; each mip level halves it.
          const float fp = zf * rn[x] * fpk;
          const float fp2 = fp * fp, c2 = std::max(cosang, 0.02f);
          const int level = std::min(max_level, fp2 < 2.25f * c2 ? 0
                                                : fp2 < 9 * c2   ? 1
                                                : fp2 < 36 * c2  ? 2
                                                                 : 3);
          const Level& L = F.lv[level];
          const float tx = static_cast<float>(sn) * zf * L.sx - 0.5f;
          const float ty = static_cast<float>(tn) * zf * L.sy - 0.5f;
          const int ix = fast_floor(tx), iy = fast_floor(ty);
          const int ax = static_cast<int>((tx - ix) * 256), ay = static_cast<int>((ty - iy) * 256);
          const int x0 = std::clamp(ix, 0, L.cols - 1), x1 = std::clamp(ix + 1, 0, L.cols - 1);
          const int y0 = std::clamp(iy, 0, L.rows - 1), y1 = std::clamp(iy + 1, 0, L.rows - 1);
          const auto* r0 = reinterpret_cast<const uint32_t*>(L.data + L.step * y0);
          const auto* r1 = reinterpret_cast<const uint32_t*>(L.data + L.step * y1);
          // Bilinear weights with the shading folded in; they sum to `bright` (<= 256), so each
          // 16-bit lane of the sums below stays under 255 * 256.
          const uint32_t wx1 = static_cast<uint32_t>(ax), wx0 = 256 - wx1;
          const uint32_t wy1 = static_cast<uint32_t>(ay), wy0 = 256 - wy1;
          const uint32_t w00 = (wx0 * wy0 * bright) >> 16, w01 = (wx1 * wy0 * bright) >> 16;
          const uint32_t w10 = (wx0 * wy1 * bright) >> 16;
          const uint32_t w11 = static_cast<uint32_t>(bright) - w00 - w01 - w10;
          const uint32_t p00 = r0[x0], p01 = r0[x1], p10 = r1[x0], p11 = r1[x1];
          constexpr uint32_t kLo = 0x00FF00FF;
          const uint32_t rb =
              ((p00 & kLo) * w00 + (p01 & kLo) * w01 + (p10 & kLo) * w10 + (p11 & kLo) * w11) >> 8;
          const uint32_t g = (((p00 >> 8) & kLo) * w00 + ((p01 >> 8) & kLo) * w01 +
                              ((p10 >> 8) & kLo) * w10 + ((p11 >> 8) & kLo) * w11) >>
                             8;
          const cv::Vec3b c(static_cast<uint8_t>(rb), static_cast<uint8_t>(g),
                            static_cast<uint8_t>(rb >> 16));
          crow[x] = c;
          if (full) {
            drow[x] = static_cast<float>(z);
            irow[x] = F.instance;
            gz[x] = cosang < cos_max;
          }
        }
      }
    }
  }

  void sensor_depth(RenderedFrame& out, uint64_t stream) {
    IndexStream rs(Rng::for_stream(seed ^ kDepthStream, stream));
    const auto& table = normal_table();
    const double factor = cam.depth_factor;
    const double jump = sensor.edge_jump_m;
    for (int y = 0; y < H; ++y) {
      const float* z0 = out.depth_true_m.ptr<float>(y);
      const float* zu = out.depth_true_m.ptr<float>(std::max(0, y - 1));
      const float* zd = out.depth_true_m.ptr<float>(std::min(H - 1, y + 1));
      uint16_t* raw = out.depth.ptr<uint16_t>(y);
      const uint8_t* gz = graze.data() + static_cast<size_t>(y) * W;
      for (int x = 0; x < W; ++x) {
        const double z = z0[x];
        raw[x] = 0;
        if (z <= 0 || gz[x]) continue;
        if (sensor.edge_dropout > 0) {
          const float zl = z0[std::max(0, x - 1)], zr = z0[std::min(W - 1, x + 1)];
          const bool edge = std::abs(zl - z) > jump || std::abs(zr - z) > jump ||
                            std::abs(zu[x] - z) > jump || std::abs(zd[x] - z) > jump;
          if (edge && rs.uniform() < sensor.edge_dropout) continue;
        }
        double zn = z;
        if (sensor.depth_noise > 0) zn += sensor.depth_noise * kinect_sigma(z) * table[rs.next()];
        if (zn < sensor.depth_min_m || zn > sensor.depth_max_m) continue;
        const double r = zn * factor + 0.5;  // zn > 0: rounds half up
        raw[x] = static_cast<uint16_t>(std::clamp(r, 1.0, 65535.0));
      }
    }
  }

  void color_noise(cv::Mat& color, uint64_t stream) {
    IndexStream rs(Rng::for_stream(seed ^ kColorStream, stream));
    const auto& table = normal_table();
    const float sigma = static_cast<float>(sensor.color_noise);
    for (int y = 0; y < H; ++y) {
      auto* row = color.ptr<uint8_t>(y);
      for (int x = 0; x < 3 * W; ++x)
        row[x] = cv::saturate_cast<uint8_t>(row[x] + sigma * table[rs.next()]);
    }
  }
};

Renderer::Renderer(const PinholeRgbd& camera, const SensorSpec& sensor, uint64_t seed)
    : impl_(std::make_unique<Impl>(camera, sensor, seed)) {}

Renderer::Renderer(const World& world)
    : Renderer(world.scenario().pinhole(), world.scenario().sensor, world.scenario().seed) {}

Renderer::~Renderer() = default;
Renderer::Renderer(Renderer&&) noexcept = default;
Renderer& Renderer::operator=(Renderer&&) noexcept = default;

const PinholeRgbd& Renderer::camera() const {
  return impl_->cam;
}
const SensorSpec& Renderer::sensor() const {
  return impl_->sensor;
}

void Renderer::render(const World& world, double t, const SE3& T_wc, uint64_t stream,
                      RenderedFrame& out, const SE3* T_wc_exposure_start) {
  Impl& m = *impl_;
  if (!T_wc.is_finite()) throw Error("Renderer::render: camera pose is not finite");
  out.color.create(m.H, m.W, CV_8UC3);
  out.depth.create(m.H, m.W, CV_16UC1);
  out.depth_true_m.create(m.H, m.W, CV_32FC1);
  out.instances.create(m.H, m.W, CV_8UC1);
  out.depth_factor = m.cam.depth_factor;
  m.rasterise(world, t, T_wc);
  m.shade(out.color, &out);
  m.sensor_depth(out, stream);
  const int n = m.sensor.motion_blur_samples;
  if (n > 1 && m.sensor.exposure_s > 0) {
    m.accum.assign(static_cast<size_t>(m.W) * m.H * 3, 0);
    auto add = [&](const cv::Mat& c) {
      for (int y = 0; y < m.H; ++y) {
        const uint8_t* row = c.ptr<uint8_t>(y);
        uint16_t* acc = m.accum.data() + static_cast<size_t>(y) * m.W * 3;
        for (int x = 0; x < 3 * m.W; ++x) acc[x] = static_cast<uint16_t>(acc[x] + row[x]);
      }
    };
    add(out.color);
    const SE3 T_start = T_wc_exposure_start ? *T_wc_exposure_start : T_wc;
    const Vec6 xi = (T_start.inverse() * T_wc).log();
    cv::Mat sub(m.H, m.W, CV_8UC3);
    for (int k = 0; k + 1 < n; ++k) {
      const double a = static_cast<double>(k) / (n - 1);  // 0 = exposure start
      const SE3 T = T_start * SE3::exp(xi * a);
      m.rasterise(world, t - m.sensor.exposure_s * (1 - a), T);
      m.shade(sub, nullptr);
      add(sub);
    }
    // Rounded mean; the z-buffer now holds the last sub-frame, which nothing reads after this.
    for (int y = 0; y < m.H; ++y) {
      uint8_t* row = out.color.ptr<uint8_t>(y);
      const uint16_t* acc = m.accum.data() + static_cast<size_t>(y) * m.W * 3;
      for (int x = 0; x < 3 * m.W; ++x) row[x] = static_cast<uint8_t>((acc[x] + n / 2) / n);
    }
  }
  if (m.sensor.color_noise > 0) m.color_noise(out.color, stream);
}

RenderedFrame Renderer::render(const World& world, double t, const SE3& T_wc, uint64_t stream) {
  RenderedFrame out;
  render(world, t, T_wc, stream, out);
  return out;
}

}  // namespace motionslam::sim
