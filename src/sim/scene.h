// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
// Scene geometry (internal to sim): textured planar rectangles ("quads") grouped into rigid
// parts; a part is placed in the world by a pose at each time.

#include <memory>
#include <vector>

#include "motionslam/core/se3.h"
#include "texture.h"

namespace motionslam::sim::detail {

/// The rectangle p(s, t) = origin + s * e1 + t * e2, s and t in [0, 1], in its part's frame.
/// Only the side e1 x e2 points to is visible. Texture: column s |e1| and row (1 - t) |e2|
/// metres from the texture's top-left corner, so that a texture stands upright when e2 is up.
struct Quad {
  Vec3 origin, e1, e2;
  const Texture* texture = nullptr;
};

/// A rigid group of quads with one instance id (0 = static scene).
struct Part {
  std::vector<Quad> quads;
  uint8_t instance = 0;
};

/// A part placed in the world at one time: p_w = T_wp * p_part.
struct PosedPart {
  const Part* part = nullptr;
  SE3 T_wp;
};

/// A quad centred at `center` with outward normal `n` (unit) and width along the unit `u`
/// (perpendicular to n); its height runs along n x u.
inline Quad make_quad(const Vec3& center, const Vec3& n, const Vec3& u, double width, double height,
                      const Texture* tex) {
  const Vec3 v = n.cross(u);
  Quad q;
  q.origin = center - u * (width / 2) - v * (height / 2);
  q.e1 = u * width;
  q.e2 = v * height;
  q.texture = tex;
  return q;
}

/// The faces of an axis-aligned box with centre `c` and extents `size`, normals outward, in the
/// order +x -x +y -y +z -z (vertical faces upright: their height runs along +z).
/// `textures[i]` textures face i; `with_bottom` false leaves out the -z face.
inline std::vector<Quad> box_quads(const Vec3& c, const Vec3& size,
                                   const std::vector<const Texture*>& textures, bool with_bottom) {
  const Vec3 X = Vec3::UnitX(), Y = Vec3::UnitY(), Z = Vec3::UnitZ();
  const double sx = size.x(), sy = size.y(), sz = size.z();
  std::vector<Quad> q;
  q.push_back(make_quad(c + X * sx / 2, X, Y, sy, sz, textures[0]));
  q.push_back(make_quad(c - X * sx / 2, -X, -Y, sy, sz, textures[1]));
  q.push_back(make_quad(c + Y * sy / 2, Y, -X, sx, sz, textures[2]));
  q.push_back(make_quad(c - Y * sy / 2, -Y, X, sx, sz, textures[3]));
  q.push_back(make_quad(c + Z * sz / 2, Z, X, sx, sy, textures[4]));
  if (with_bottom) q.push_back(make_quad(c - Z * sz / 2, -Z, X, sx, sy, textures[5]));
  return q;
}

/// Width and height (m) of face i of box_quads for a box of extents `size`.
inline std::pair<double, double> box_face_size(const Vec3& size, int i) {
  switch (i) {
    case 0:
    case 1:
      return {size.y(), size.z()};
    case 2:
    case 3:
      return {size.x(), size.z()};
    default:
      return {size.x(), size.y()};
  }
}

}  // namespace motionslam::sim::detail
