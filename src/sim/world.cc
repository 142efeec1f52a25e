// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/sim/world.h"

#include <algorithm>
#include <cmath>

#include "motionslam/core/error.h"
#include "motionslam/core/random.h"
#include "world_impl.h"

namespace motionslam::sim {
namespace detail {
namespace {

constexpr double kDeg = M_PI / 180.0;

Mat3 rot_z(double a) {
  return Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix();
}
Mat3 rot_y(double a) {
  return Eigen::AngleAxisd(a, Vec3::UnitY()).toRotationMatrix();
}
Mat3 rot_x(double a) {
  return Eigen::AngleAxisd(a, Vec3::UnitX()).toRotationMatrix();
}

double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3 - 2 * x);
}

Vec3 horizontal(const Vec3& v) {
  Vec3 h(v.x(), v.y(), 0);
  const double n = h.norm();
  return n > 1e-9 ? Vec3(h / n) : Vec3(1, 0, 0);
}

// ---- static scene ------------------------------------------------------------------------------

struct FurnitureItem {
  int wall;       // 0: +x, 1: -x, 2: +y, 3: -y
  double offset;  // along the wall from its centre (m)
  double width, depth, height;
  double elevation;  // bottom above the floor
  double inset;      // gap to the wall
  Material front;    // material of the face towards the room
};

// The built-in furniture: shelves, cabinets, a desk, a sofa, a screen, boxes on top.
std::vector<FurnitureItem> standard_furniture() {
  using M = Material;
  return {
      {0, -1.30, 1.10, 0.40, 1.90, 0.00, 0.00, M::Books},
      {0, 0.25, 1.00, 0.50, 0.80, 0.00, 0.00, M::Furniture},
      {0, 0.25, 0.60, 0.20, 0.38, 0.80, 0.12, M::Screen},
      {0, 1.45, 0.45, 0.45, 1.20, 0.00, 0.05, M::Furniture},
      {1, 0.90, 1.20, 0.50, 1.00, 0.00, 0.00, M::Furniture},
      {1, 0.75, 0.45, 0.35, 0.30, 1.00, 0.05, M::Cardboard},
      {1, -1.20, 0.90, 0.35, 1.70, 0.00, 0.00, M::Books},
      {2, 0.60, 1.40, 0.75, 0.75, 0.00, 0.00, M::Furniture},
      {2, 0.95, 0.40, 0.30, 0.30, 0.75, 0.10, M::Cardboard},
      {2, -1.60, 0.90, 0.55, 2.00, 0.00, 0.00, M::Furniture},
      {3, 0.30, 1.80, 0.85, 0.42, 0.00, 0.00, M::Furniture},
      {3, 0.30, 1.80, 0.22, 0.45, 0.42, 0.00, M::Furniture},
      {3, -1.80, 0.80, 0.35, 1.50, 0.00, 0.00, M::Books},
      {3, 1.90, 0.50, 0.50, 0.60, 0.00, 0.10, M::Cardboard},
  };
}

Texture* keep(WorldImpl& w, Texture t) {
  w.textures.push_back(std::make_unique<Texture>(std::move(t)));
  return w.textures.back().get();
}

void add_box(WorldImpl& w, const Vec3& bottom_center, const Vec3& size, double yaw, int front,
             Material front_mat, Material other_mat, uint64_t seed) {
  std::vector<const Texture*> tex(6);
  for (int f = 0; f < 6; ++f) {
    const auto [fw, fh] = box_face_size(size, f);
    tex[f] = keep(w, make_texture(f == front ? front_mat : other_mat, fw, fh, 250,
                                  mix_seed(seed, static_cast<uint64_t>(f))));
  }
  const SE3 T(rot_z(yaw), bottom_center);
  for (const Quad& q : box_quads(Vec3(0, 0, size.z() / 2), size, tex, bottom_center.z() > 0.01)) {
    Quad g = q;
    g.origin = T * q.origin;
    g.e1 = T.rotation() * q.e1;
    g.e2 = T.rotation() * q.e2;
    w.static_part.quads.push_back(g);
  }
}

void build_room(WorldImpl& w) {
  const RoomSpec& r = w.scenario.room;
  const double a = r.size.x() / 2, b = r.size.y() / 2, H = r.size.z();
  const double ppm = r.texels_per_m;
  const uint64_t seed = r.texture_seed;
  const Vec3 X = Vec3::UnitX(), Y = Vec3::UnitY(), Z = Vec3::UnitZ();
  auto& q = w.static_part.quads;
  q.push_back(
      make_quad(Vec3(0, 0, 0), Z, X, 2 * a, 2 * b,
                keep(w, make_texture(Material::Floor, 2 * a, 2 * b, ppm, mix_seed(seed, 1)))));
  q.push_back(
      make_quad(Vec3(0, 0, H), -Z, X, 2 * a, 2 * b,
                keep(w, make_texture(Material::Ceiling, 2 * a, 2 * b, ppm, mix_seed(seed, 2)))));
  // Walls face into the room; their height runs up (u = n x ... chosen so that n x u = +z).
  struct WallDef {
    Vec3 c, n;
    double len;
  };
  const WallDef walls[4] = {{Vec3(a, 0, H / 2), -X, 2 * b},
                            {Vec3(-a, 0, H / 2), X, 2 * b},
                            {Vec3(0, b, H / 2), -Y, 2 * a},
                            {Vec3(0, -b, H / 2), Y, 2 * a}};
  for (int i = 0; i < 4; ++i) {
    const Vec3 u = Z.cross(walls[i].n);  // n x u = n x (z x n) = z
    q.push_back(make_quad(walls[i].c, walls[i].n, u, walls[i].len, H,
                          keep(w, make_texture(Material::Wall, walls[i].len, H, ppm,
                                               mix_seed(seed, 10 + static_cast<uint64_t>(i))))));
  }
  if (r.furniture == "standard") {
    int k = 0;
    for (const auto& f : standard_furniture()) {
      ++k;
      const bool on_x = f.wall < 2;
      const double wall_half = on_x ? b : a;
      const double other_half = on_x ? a : b;
      if (std::abs(f.offset) + f.width / 2 > wall_half - 0.05) continue;
      if (f.depth + f.inset > other_half * 0.6 || f.elevation + f.height > H - 0.05) continue;
      const double sgn = (f.wall == 0 || f.wall == 2) ? 1 : -1;
      const double across = sgn * (other_half - f.inset - f.depth / 2);
      const Vec3 c =
          on_x ? Vec3(across, f.offset, f.elevation) : Vec3(f.offset, across, f.elevation);
      const Vec3 size = on_x ? Vec3(f.depth, f.width, f.height) : Vec3(f.width, f.depth, f.height);
      const int front = f.wall == 0 ? 1 : f.wall == 1 ? 0 : f.wall == 2 ? 3 : 2;
      add_box(w, c, size, 0, front, f.front, Material::Furniture, mix_seed(seed, 100 + k));
    }
  }
  int k = 0;
  for (const auto& bx : r.boxes)
    add_box(w, bx.position, bx.size, bx.yaw_deg * kDeg, 0, Material::Furniture, Material::Furniture,
            mix_seed(seed, 1000 + k++));
}

// ---- objects -----------------------------------------------------------------------------------

// Person geometry for height 1.75 m (scaled by height / 1.75): parts hang from joints.
struct PartDef {
  Vec3 joint, center, size;
  Material mat;
};

std::vector<PartDef> person_parts() {
  using M = Material;
  return {
      {{0, 0, 0.84}, {0, 0, 0.30}, {0.22, 0.40, 0.60}, M::Cloth},           // torso
      {{0, 0, 1.44}, {0, 0, 0.03}, {0.10, 0.10, 0.07}, M::Skin},            // neck
      {{0, 0, 1.48}, {0, 0, 0.135}, {0.21, 0.18, 0.27}, M::Face},           // head
      {{0, 0.255, 1.41}, {0, 0, -0.32}, {0.09, 0.09, 0.64}, M::Cloth},      // left arm
      {{0, -0.255, 1.41}, {0, 0, -0.32}, {0.09, 0.09, 0.64}, M::Cloth},     // right arm
      {{0, 0.095, 0.84}, {0, 0, -0.42}, {0.14, 0.14, 0.84}, M::Trousers},   // left leg
      {{0, -0.095, 0.84}, {0, 0, -0.42}, {0.14, 0.14, 0.84}, M::Trousers},  // right leg
  };
}

void build_person(SimObject& o, uint64_t seed) {
  Rng rng(seed);
  const double k = o.spec.height_m / 1.75;
  const cv::Vec3d shirt(rng.uniform(20, 230), rng.uniform(20, 230), rng.uniform(20, 230));
  const cv::Vec3d trousers(rng.uniform(30, 110), rng.uniform(30, 100), rng.uniform(20, 90));
  int part_index = 0;
  for (const auto& pd : person_parts()) {
    const Vec3 size = pd.size * k;
    std::vector<const Texture*> tex(6);
    for (int f = 0; f < 6; ++f) {
      const auto [fw, fh] = box_face_size(size, f);
      Material m = pd.mat;
      if (m == Material::Face && f != 0) m = f == 4 ? Material::Trousers : Material::Skin;
      const cv::Vec3d tint = m == Material::Cloth      ? shirt
                             : m == Material::Trousers ? trousers
                                                       : cv::Vec3d(-1, -1, -1);
      o.textures.push_back(std::make_unique<Texture>(make_texture(
          m, fw, fh, 300, mix_seed(seed, static_cast<uint64_t>(part_index * 8 + f)), tint)));
      tex[f] = o.textures.back().get();
    }
    Part p;
    p.instance = static_cast<uint8_t>(o.id);
    p.quads = box_quads(pd.center * k, size, tex, true);
    o.parts.push_back(std::move(p));
    o.joints.push_back(pd.joint * k);
    ++part_index;
  }
}

void build_box(SimObject& o, uint64_t seed) {
  const Material m = (o.spec.class_name == "chair" || o.spec.class_name == "table")
                         ? Material::Furniture
                         : Material::Cardboard;
  std::vector<const Texture*> tex(6);
  for (int f = 0; f < 6; ++f) {
    const auto [fw, fh] = box_face_size(o.spec.size, f);
    o.textures.push_back(std::make_unique<Texture>(
        make_texture(m, fw, fh, 250, mix_seed(seed, static_cast<uint64_t>(f)))));
    tex[f] = o.textures.back().get();
  }
  Part p;
  p.instance = static_cast<uint8_t>(o.id);
  p.quads = box_quads(Vec3(0, 0, o.spec.size.z() / 2), o.spec.size, tex, true);
  o.parts.push_back(std::move(p));
  o.joints.push_back(Vec3::Zero());
}

// Distance from a point to a box's footprint (rectangle of size sx x sy, yaw, centre c).
double footprint_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& c, double yaw, double sx,
                          double sy) {
  const Eigen::Vector2d d = p - c;
  const double lx = std::cos(yaw) * d.x() + std::sin(yaw) * d.y();
  const double ly = -std::sin(yaw) * d.x() + std::cos(yaw) * d.y();
  return std::hypot(std::max(std::abs(lx) - sx / 2, 0.0), std::max(std::abs(ly) - sy / 2, 0.0));
}

}  // namespace

double WorldImpl::travelled(const SimObject& o, double t) const {
  const ObjectSpec& s = o.spec;
  if (s.motion == "waypoints") return s.speed_mps * std::max(0.0, t - s.start_time_s);
  if (s.motion == "linear")
    return Vec3(s.velocity.x(), s.velocity.y(), 0).norm() *
           std::clamp(t - s.start_time_s, 0.0, s.duration_s);
  if (s.motion == "crossing") return s.speed_mps * std::abs(t - o.cross_time);
  return 0;
}

ObjectState WorldImpl::state(const SimObject& o, double t) const {
  const ObjectSpec& s = o.spec;
  ObjectState st;
  st.id = o.id;
  st.kind = s.kind;
  st.class_name = s.class_name;
  Vec3 p = s.position;
  double yaw = s.yaw_deg * kDeg;
  if (s.motion == "linear") {
    const double dt = std::clamp(t - s.start_time_s, 0.0, s.duration_s);
    p = s.position + s.velocity * dt;
    yaw += s.yaw_rate_dps * kDeg * dt;
    if (t >= s.start_time_s && t < s.start_time_s + s.duration_s) {
      st.velocity_w = s.velocity;
      st.yaw_rate = s.yaw_rate_dps * kDeg;
    }
    if (s.velocity.head<2>().norm() > 1e-9 && (s.kind == "person" || s.kind == "cutout"))
      yaw = std::atan2(s.velocity.y(), s.velocity.x());
  } else if (s.motion == "waypoints") {
    const double d = travelled(o, t);
    const Eigen::Vector2d xy = o.path.position(d);
    p = Vec3(xy.x(), xy.y(), s.elevation_m);
    yaw = o.path.heading(d);
    if (t >= s.start_time_s && o.path.moving_at(d) && s.speed_mps > 0) {
      const Eigen::Vector2d dir = o.path.direction(d);
      st.velocity_w = Vec3(dir.x(), dir.y(), 0) * s.speed_mps;
      const double e = 1e-3;
      const double dh =
          std::remainder(o.path.heading(d + e) - o.path.heading(std::max(0.0, d - e)), 2 * M_PI);
      st.yaw_rate = dh / (d + e - std::max(0.0, d - e)) * s.speed_mps;
    }
  } else if (s.motion == "crossing") {
    p = o.cross_origin + o.cross_dir * (s.speed_mps * (t - o.cross_time));
    yaw = std::atan2(o.cross_dir.y(), o.cross_dir.x());
    st.velocity_w = o.cross_dir * s.speed_mps;
  }
  if (s.kind == "pushed_box" && std::isfinite(o.s_contact)) {
    const SimObject& pusher = objects[o.pusher];
    const double d = travelled(pusher, t);
    if (d >= o.s_contact) {
      const double d_used = std::min(d, o.s_release);
      const Eigen::Vector2d shift =
          pusher.path.position(d_used) - pusher.path.position(o.s_contact);
      p += Vec3(shift.x(), shift.y(), 0);
      if (d < o.s_release && pusher.path.moving_at(d)) st.velocity_w = state(pusher, t).velocity_w;
    }
  }
  st.T_wo = SE3(rot_z(yaw), p);
  st.moving = st.velocity_w.norm() > 1e-12 || std::abs(st.yaw_rate) > 1e-12;
  return st;
}

SE3 WorldImpl::background_pose(double t) const {
  const Background& b = *background;
  const int n = b.frames();
  int k = 0;  // last frame at or before t
  while (k + 1 < n && b.time_s(k + 1) <= t) ++k;
  if (k + 1 >= n || t <= b.time_s(k)) return b.T_wc(k);
  const double a = (t - b.time_s(k)) / (b.time_s(k + 1) - b.time_s(k));
  const SE3 T0 = b.T_wc(k);
  return T0 * SE3::exp((T0.inverse() * b.T_wc(k + 1)).log() * a);
}

SE3 WorldImpl::camera_pose(double t) const {
  if (background) return background_pose(t);
  const CameraPathSpec& c = scenario.camera_path;
  const double tau = 2 * M_PI;
  auto pitched = [&](const Vec3& fwd_h, double pitch_deg) {
    const double p = pitch_deg * kDeg;
    return Vec3(fwd_h * std::cos(p) + Vec3::UnitZ() * std::sin(p));
  };
  const Mat3& R0 = camera_base_R;
  if (c.type == "still") return SE3(R0, c.position);
  if (c.type == "static") {
    const double j = c.jitter_m, a = c.jitter_deg * kDeg;
    const Vec3 dp(j * std::sin(tau * 0.37 * t + 0.3), j * std::sin(tau * 0.23 * t + 1.1),
                  j * std::sin(tau * 0.31 * t + 2.0));
    const Mat3 dR = rot_z(a * std::sin(tau * 0.29 * t)) *
                    rot_x(a * std::sin(tau * 0.41 * t + 0.5)) *
                    rot_y(a * std::sin(tau * 0.19 * t + 1.3));
    return SE3(R0 * dR, c.position + R0 * dp);
  }
  if (c.type == "xyz") {
    const Vec3 d(c.amplitude_m.x() * std::sin(tau * t / c.period_s.x()),
                 c.amplitude_m.y() * std::sin(tau * t / c.period_s.y()),
                 c.amplitude_m.z() * std::sin(tau * t / c.period_s.z()));
    return SE3(R0, c.position + R0 * d);
  }
  if (c.type == "rpy") {
    const double roll = c.amplitude_deg.x() * kDeg * std::sin(tau * t / c.period_s.x());
    const double pitch = c.amplitude_deg.y() * kDeg * std::sin(tau * t / c.period_s.y());
    const double yaw = c.amplitude_deg.z() * kDeg * std::sin(tau * t / c.period_s.z());
    return SE3(R0 * rot_y(yaw) * rot_x(pitch) * rot_z(roll), c.position);
  }
  if (c.type == "halfsphere") {
    const double az = c.sweep_deg.x() * kDeg * std::sin(tau * t / c.sweep_period_s.x());
    const double el = c.sweep_deg.y() * kDeg * std::sin(tau * t / c.sweep_period_s.y());
    const Vec3 right = R0.col(0), up = -R0.col(1), fwd = R0.col(2);
    const Vec3 centre = c.position - c.radius_m * fwd;
    const Vec3 p = centre + c.radius_m * (std::sin(az) * std::cos(el) * right + std::sin(el) * up +
                                          std::cos(az) * std::cos(el) * fwd);
    return SE3(look_rotation(c.look_at - p), p);
  }
  if (c.type == "loop") {
    const double phi = c.phase_deg * kDeg + tau * t / c.lap_s;
    const Vec3 p(c.center.x() + c.radii_m.x() * std::cos(phi),
                 c.center.y() + c.radii_m.y() * std::sin(phi), c.height_m);
    Vec3 f;
    if (c.look == "forward") {
      f = horizontal(Vec3(-c.radii_m.x() * std::sin(phi), c.radii_m.y() * std::cos(phi), 0));
    } else {
      f = horizontal(Vec3(std::cos(phi), std::sin(phi), 0));
      if (c.look == "inward") f = -f;
    }
    return SE3(look_rotation(pitched(f, c.pitch_deg)), p);
  }
  if (c.type == "robot") {
    const double d = c.speed_mps * std::max(0.0, t - c.start_time_s);
    const Eigen::Vector2d xy = camera_path.position(d);
    const double yaw = camera_path.heading(d);
    const Vec3 f(std::cos(yaw), std::sin(yaw), 0);
    return SE3(look_rotation(pitched(f, c.pitch_deg)), Vec3(xy.x(), xy.y(), c.height_m));
  }
  // follow: drive along the person's path distance_m behind the person, looking at the person.
  const SimObject& target = objects[c.target - 1];
  const double dp = travelled(target, t);
  const double dr = dp - c.distance_m;
  Eigen::Vector2d xy;
  if (dr >= 0) {
    xy = target.path.position(dr);
  } else {
    xy = target.path.position(0) + target.path.direction(0) * dr;
  }
  const Eigen::Vector2d to = target.path.position(dp) - xy;
  const double yaw =
      to.norm() > 0.05 ? std::atan2(to.y(), to.x()) : target.path.heading(std::max(dr, 0.0));
  const Vec3 f(std::cos(yaw), std::sin(yaw), 0);
  return SE3(look_rotation(pitched(f, c.pitch_deg)), Vec3(xy.x(), xy.y(), c.height_m));
}

void WorldImpl::posed_parts(double t, std::vector<PosedPart>& out) const {
  out.clear();
  out.push_back({&static_part, SE3()});
  for (const auto& o : objects) {
    if (o.cutout) continue;
    const ObjectState st = state(o, t);
    if (o.spec.kind != "person") {
      out.push_back({&o.parts[0], st.T_wo});
      continue;
    }
    const double k = o.spec.height_m / 1.75;
    const double phase = 2 * M_PI * travelled(o, t) / (1.35 * k);
    const double leg = 22 * kDeg * std::sin(phase);
    double arm_l = -18 * kDeg * std::sin(phase), arm_r = -arm_l;
    // Both arms go forward to push, from 0.5 s before the contact until 0.5 s after the release.
    const double push_w = std::min(smoothstep((t - (o.push_t0 - 0.5)) / 0.5),
                                   1.0 - smoothstep((t - o.push_t1) / 0.5));
    if (push_w > 0) {
      arm_l = (1 - push_w) * arm_l + push_w * (-55 * kDeg);
      arm_r = (1 - push_w) * arm_r + push_w * (-55 * kDeg);
    }
    const double angles[7] = {0, 0, 0, arm_l, arm_r, leg, -leg};
    for (size_t i = 0; i < o.parts.size(); ++i)
      out.push_back({&o.parts[i], st.T_wo * SE3(rot_y(angles[i]), o.joints[i])});
  }
}

void WorldImpl::posed_cutouts(double t, std::vector<PosedCutout>& out) const {
  out.clear();
  for (const auto& o : objects)
    if (o.cutout) out.push_back({o.cutout.get(), state(o, t).T_wo, static_cast<uint8_t>(o.id)});
}

}  // namespace detail

Mat3 look_rotation(const Vec3& forward) {
  const Vec3 z = forward.normalized();
  Vec3 x = z.cross(Vec3::UnitZ());
  if (x.norm() < 1e-9) x = Vec3::UnitX();  // looking straight up or down: any right vector
  x.normalize();
  const Vec3 y = z.cross(x);
  Mat3 R;
  R.col(0) = x;
  R.col(1) = y;
  R.col(2) = z;
  return R;
}

World::World(Scenario scenario) : impl_(std::make_unique<detail::WorldImpl>()) {
  using detail::Polyline;
  scenario.validate();
  auto& w = *impl_;
  w.scenario = std::move(scenario);
  const Scenario& s = w.scenario;
  w.light_w = w.light_w.normalized();
  if (s.background.enabled()) {
    w.background = std::make_shared<const Background>(s);
  } else {
    detail::build_room(w);
  }

  for (size_t i = 0; i < s.objects.size(); ++i) {
    detail::SimObject o;
    o.spec = s.objects[i];
    o.id = static_cast<int>(i) + 1;
    const uint64_t seed =
        o.spec.texture_seed
            ? o.spec.texture_seed
            : detail::mix_seed(s.room.texture_seed, 5000 + static_cast<uint64_t>(o.id));
    if (o.spec.motion == "waypoints")
      o.path = Polyline(o.spec.waypoints, Polyline::repeat_of(o.spec.repeat));
    if (o.spec.kind == "person") {
      detail::build_person(o, seed);
    } else if (o.spec.kind == "cutout") {
      o.cutout = std::make_shared<const detail::Cutout>(
          detail::load_cutout(o.spec.cutout, cat("objects[", i, "].cutout")));
    } else {
      detail::build_box(o, seed);
    }
    w.objects.push_back(std::move(o));
  }
  const CameraPathSpec& c = s.camera_path;
  if (c.type == "robot") w.camera_path = Polyline(c.waypoints, Polyline::repeat_of(c.repeat));
  w.camera_base_R = look_rotation(c.look_at - c.position);

  // Crossing objects cross the initial view at right angles.
  const SE3 T0 = w.camera_pose(0.0);
  const double duration = frame_time(s.frames - 1);
  for (auto& o : w.objects) {
    if (o.spec.motion != "crossing") continue;
    const Vec3 f = detail::horizontal(T0.rotation_matrix().col(2));
    const Vec3 r(f.y(), -f.x(), 0);  // the viewer's right: f x z
    o.cross_dir = o.spec.direction == "left_to_right" ? r : Vec3(-r);
    const Vec3 c0 = T0.translation();
    o.cross_origin = Vec3(c0.x(), c0.y(), 0) + f * o.spec.distance_m;
    o.cross_origin.z() = o.spec.elevation_m;
    o.cross_time = o.spec.cross_time_s >= 0 ? o.spec.cross_time_s : duration / 2;
  }

  // Pushed boxes: find where the pusher's path first comes within contact_m of the footprint.
  for (auto& o : w.objects) {
    if (o.spec.kind != "pushed_box") continue;
    o.pusher = o.spec.pushed_by - 1;
    auto& p = w.objects[o.pusher];
    const Eigen::Vector2d c2 = o.spec.position.head<2>();
    const double yaw = o.spec.yaw_deg * detail::kDeg;
    const double end = p.path.periodic() ? 2 * p.path.period() : p.path.period();
    for (double d = 0; d <= end; d += 0.002) {
      if (detail::footprint_distance(p.path.position(d), c2, yaw, o.spec.size.x(),
                                     o.spec.size.y()) <= o.spec.contact_m) {
        o.s_contact = d;
        o.s_release = d + o.spec.push_distance_m;
        break;
      }
    }
    if (std::isfinite(o.s_contact) && p.spec.speed_mps > 0) {
      p.push_t0 = std::min(p.push_t0, p.spec.start_time_s + o.s_contact / p.spec.speed_mps);
      const double release =
          p.path.periodic() ? o.s_release : std::min(o.s_release, p.path.period());
      p.push_t1 = std::max(p.push_t1, p.spec.start_time_s + release / p.spec.speed_mps);
    }
  }

  // The camera must stay inside the room.
  const Vec3 half = s.room.size / 2;
  for (int i = 0; i < s.frames && !w.background; ++i) {
    const Vec3 p = w.camera_pose(frame_time(i)).translation();
    if (std::abs(p.x()) >= half.x() || std::abs(p.y()) >= half.y() || p.z() <= 0 ||
        p.z() >= s.room.size.z())
      throw Error(cat("key camera_path: the camera leaves the room at t = ", frame_time(i),
                      " s (frame ", i, ", position ", p.x(), " ", p.y(), " ", p.z(), ")"));
  }
}

World::~World() = default;
World::World(World&&) noexcept = default;
World& World::operator=(World&&) noexcept = default;

const Scenario& World::scenario() const {
  return impl_->scenario;
}
int World::num_objects() const {
  return static_cast<int>(impl_->objects.size());
}

ObjectState World::object_state(int id, double t) const {
  if (id < 1 || id > num_objects())
    throw Error(
        cat("World::object_state: no object with id ", id, " (ids 1..", num_objects(), ")"));
  return impl_->state(impl_->objects[id - 1], t);
}

std::vector<ObjectState> World::object_states(double t) const {
  std::vector<ObjectState> out;
  for (const auto& o : impl_->objects) out.push_back(impl_->state(o, t));
  return out;
}

SE3 World::camera_pose(double t) const {
  return impl_->camera_pose(t);
}

const Background* World::background() const {
  return impl_->background.get();
}

double World::frame_time(int i) const {
  if (impl_->background && i >= 0 && i < impl_->background->frames())
    return impl_->background->time_s(i);
  return static_cast<double>(std::llround(i * 1e6 / impl_->scenario.fps)) / 1e6;
}

}  // namespace motionslam::sim
