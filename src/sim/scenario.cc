// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// Scenario parsing, checking and writing. One description of the keys (the visit() functions)
// drives three visitors: Parser (YAML tree -> struct, type errors and unknown keys), Checker
// (ranges and choices) and Writer (struct -> YAML), so that the three can never disagree.
#include "motionslam/sim/scenario.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "motionslam/core/error.h"
#include "motionslam/core/text.h"
#include "yaml_tree.h"

#ifndef MOTIONSLAM_SOURCE_SCENARIO_DIR
#define MOTIONSLAM_SOURCE_SCENARIO_DIR ""
#endif
#ifndef MOTIONSLAM_INSTALL_SCENARIO_DIR
#define MOTIONSLAM_INSTALL_SCENARIO_DIR ""
#endif

namespace motionslam::sim {
namespace {
using detail::YNode;
using Choices = std::vector<std::string>;

constexpr double kInf = std::numeric_limits<double>::infinity();
// OpenCV reads YAML integers as 32-bit ints (larger ones wrap), so seeds stay below 2^31.
constexpr double kMaxSeed = 2147483647.0;

std::string join(const Choices& c, const char* sep) {
  std::string out;
  for (size_t i = 0; i < c.size(); ++i) out += (i ? sep : "") + c[i];
  return out;
}

std::string range_text(double lo, double hi) {
  return cat("[", std::isinf(lo) ? "-inf" : format_number(lo), ", ",
             std::isinf(hi) ? "inf" : format_number(hi), "]");
}

// ---- the keys ----------------------------------------------------------------------------------

template <class V>
void visit(V& v, CameraSpec& c) {
  v.real("fx", c.fx, 1, 1e5);
  v.real("fy", c.fy, 1, 1e5);
  v.real("cx", c.cx, -1e5, 1e5);
  v.real("cy", c.cy, -1e5, 1e5);
  v.integer("width", c.width, 16, 8192);
  v.integer("height", c.height, 16, 8192);
  v.real("bf", c.bf, 1e-3, 1e6);
  v.real("th_depth", c.th_depth, 1e-3, 1e4);
  v.real("depth_factor", c.depth_factor, 1, 65535);
}

template <class V>
void visit(V& v, SensorSpec& s) {
  v.real("depth_noise", s.depth_noise, 0, 20);
  v.real("depth_min_m", s.depth_min_m, 0, 10);
  v.real("depth_max_m", s.depth_max_m, 0.1, 13);
  v.real("max_incidence_deg", s.max_incidence_deg, 1, 90);
  v.real("edge_dropout", s.edge_dropout, 0, 1);
  v.real("edge_jump_m", s.edge_jump_m, 0.001, 10);
  v.real("color_noise", s.color_noise, 0, 50);
  v.integer("motion_blur_samples", s.motion_blur_samples, 1, 32);
  v.real("exposure_s", s.exposure_s, 0, 0.5);
}

template <class V>
void visit(V& v, StaticBoxSpec& b) {
  v.vec3("position", b.position, -100, 100);
  v.vec3("size", b.size, 0.01, 50);
  v.real("yaw_deg", b.yaw_deg, -360, 360);
}

template <class V>
void visit(V& v, RoomSpec& r) {
  v.vec3("size", r.size, 1, 50);
  v.choice("furniture", r.furniture, {"standard", "none"});
  v.list("boxes", r.boxes);
  v.seed("texture_seed", r.texture_seed);
  v.real("texels_per_m", r.texels_per_m, 20, 2000);
}

template <class V>
void visit(V& v, CameraPathSpec& p) {
  v.choice("type", p.type,
           {"still", "static", "xyz", "rpy", "halfsphere", "loop", "robot", "follow"});
  const std::string& t = p.type;
  if (t == "still" || t == "static" || t == "xyz" || t == "rpy" || t == "halfsphere") {
    v.vec3("position", p.position, -100, 100);
    v.vec3("look_at", p.look_at, -100, 100);
  }
  if (t == "static") {
    v.real("jitter_m", p.jitter_m, 0, 0.2);
    v.real("jitter_deg", p.jitter_deg, 0, 10);
  } else if (t == "xyz") {
    v.vec3("amplitude_m", p.amplitude_m, 0, 3);
    v.vec3("period_s", p.period_s, 0.1, 1000);
  } else if (t == "rpy") {
    v.vec3("amplitude_deg", p.amplitude_deg, 0, 90);
    v.vec3("period_s", p.period_s, 0.1, 1000);
  } else if (t == "halfsphere") {
    v.real("radius_m", p.radius_m, 0.05, 5);
    v.vec2("sweep_deg", p.sweep_deg, 0, 90);
    v.vec2("sweep_period_s", p.sweep_period_s, 0.1, 1000);
  } else if (t == "loop") {
    if (p.height_m < 0) p.height_m = 1.3;
    v.vec2("center", p.center, -100, 100);
    v.vec2("radii_m", p.radii_m, 0.05, 20);
    v.real("height_m", p.height_m, 0.05, 5);
    v.real("lap_s", p.lap_s, 0.5, 10000);
    v.real("phase_deg", p.phase_deg, -360, 360);
    v.real("pitch_deg", p.pitch_deg, -80, 80);
    v.choice("look", p.look, {"outward", "inward", "forward"});
  } else if (t == "robot") {
    if (p.height_m < 0) p.height_m = 0.2;
    v.points("waypoints", p.waypoints, -100, 100, 2);
    v.real("speed_mps", p.speed_mps, 0.001, 5);
    v.choice("repeat", p.repeat, {"none", "loop", "pingpong"});
    v.real("height_m", p.height_m, 0.01, 3);
    v.real("pitch_deg", p.pitch_deg, -80, 80);
    v.real("start_time_s", p.start_time_s, 0, 1e6);
  } else if (t == "follow") {
    if (p.height_m < 0) p.height_m = 0.2;
    v.integer("target", p.target, 1, 255);
    v.real("distance_m", p.distance_m, 0.3, 10);
    v.real("height_m", p.height_m, 0.01, 3);
    v.real("pitch_deg", p.pitch_deg, -80, 80);
  }
}

template <class V>
void visit(V& v, BackgroundSpec& b) {
  v.text("sequence", b.sequence);
  v.integer("first", b.first, 0, 1000000);
  v.integer("still_frame", b.still_frame, -1, 1000000);
  v.real("depth_factor", b.depth_factor, 1, 65535);
  v.vec3("up", b.up, -1e3, 1e3);
  v.real("camera_height_m", b.camera_height_m, -1, 5);
  v.integer("hole_fill_px", b.hole_fill_px, 0, 50);
}

template <class V>
void visit(V& v, CutoutSpec& c) {
  v.text("image", c.image);
  v.text("depth", c.depth);
  v.text("mask", c.mask);
  v.integer("mask_value", c.mask_value, 0, 255);
  v.integer("component", c.component, 0, 100);
  v.real("fx", c.fx, 1, 1e5);
  v.real("fy", c.fy, 1, 1e5);
  v.real("cx", c.cx, -1e5, 1e5);
  v.real("cy", c.cy, -1e5, 1e5);
  v.real("depth_factor", c.depth_factor, 1, 65535);
  v.real("max_relief_m", c.max_relief_m, 0.05, 2);
  v.real("scale", c.scale, 0.2, 5);
}

std::string default_class(const std::string& kind) {
  if (kind == "person" || kind == "cutout") return "person";
  return kind == "box" ? "box" : "chair";
}

template <class V>
void visit(V& v, ObjectSpec& o) {
  v.choice("kind", o.kind, {"person", "box", "pushed_box", "cutout"}, /*required=*/true);
  if (o.class_name.empty()) o.class_name = default_class(o.kind);
  v.text("class", o.class_name);
  v.seed("texture_seed", o.texture_seed);
  if (o.kind == "person") {
    v.real("height_m", o.height_m, 0.5, 2.5);
  } else if (o.kind == "cutout") {
    v.section("cutout", o.cutout);
  } else {
    v.vec3("size", o.size, 0.02, 20);
  }
  if (o.motion.empty()) o.motion = o.kind == "pushed_box" ? "static" : "waypoints";
  if (o.kind == "pushed_box") {
    v.choice("motion", o.motion, {"static"});
  } else {
    v.choice("motion", o.motion, {"static", "linear", "waypoints", "crossing"});
  }
  const std::string& m = o.motion;
  if (o.speed_mps < 0) o.speed_mps = m == "crossing" ? 0.1 : 1.0;
  if (m == "static" || m == "linear") {
    v.vec3("position", o.position, -100, 100);
    v.real("yaw_deg", o.yaw_deg, -360, 360);
  }
  if (m == "linear") {
    v.vec3("velocity", o.velocity, -20, 20);
    v.real("yaw_rate_dps", o.yaw_rate_dps, -720, 720);
    v.real("start_time_s", o.start_time_s, 0, 1e6);
    v.real("duration_s", o.duration_s, 0, 1e9);
  } else if (m == "waypoints") {
    v.points("waypoints", o.waypoints, -100, 100, 2);
    v.real("speed_mps", o.speed_mps, 0, 10);
    v.choice("repeat", o.repeat, {"none", "loop", "pingpong"});
    v.real("start_time_s", o.start_time_s, 0, 1e6);
    v.real("elevation_m", o.elevation_m, 0, 20);
  } else if (m == "crossing") {
    v.real("distance_m", o.distance_m, 0.2, 50);
    v.real("speed_mps", o.speed_mps, 0, 10);
    v.real("cross_time_s", o.cross_time_s, -1, 1e6);
    v.choice("direction", o.direction, {"left_to_right", "right_to_left"});
    v.real("elevation_m", o.elevation_m, 0, 20);
  }
  if (o.kind == "pushed_box") {
    v.integer("pushed_by", o.pushed_by, 1, 255, /*required=*/true);
    v.real("push_distance_m", o.push_distance_m, 0, 100);
    v.real("contact_m", o.contact_m, 0, 2);
  }
}

template <class V>
void visit(V& v, PerceptionSpec& p) {
  v.real("miss_prob", p.miss_prob, 0, 1);
  v.real("box_jitter_px", p.box_jitter_px, 0, 100);
  v.real("confidence_min", p.confidence_min, 0, 1);
  v.real("confidence_max", p.confidence_max, 0, 1);
  v.real("false_positives_per_frame", p.false_positives_per_frame, 0, 10);
  v.integer("min_visible_px", p.min_visible_px, 0, 10000000);
  v.integer("contour_px", p.contour_px, -30, 30);
  v.real("segmentation_miss_prob", p.segmentation_miss_prob, 0, 1);
}

template <class V>
void visit(V& v, Scenario& s) {
  v.text("name", s.name);
  v.text("description", s.description);
  v.integer("frames", s.frames, 1, 100000);
  v.real("fps", s.fps, 1, 120);
  v.seed("seed", s.seed);
  v.real("t0", s.t0, 0, 4e9);
  v.integer("png_compression", s.png_compression, 0, 9);
  v.section("camera", s.camera);
  v.section("sensor", s.sensor);
  v.section("room", s.room);
  v.section("camera_path", s.camera_path, /*write=*/!s.background.enabled());
  v.section("background", s.background, /*write=*/s.background.enabled());
  v.list("objects", s.objects);
  v.section("perception", s.perception);
}

// ---- Parser: YAML tree -> struct ----------------------------------------------------------------

class Parser {
 public:
  Parser(const YNode& root, std::string origin) : origin_(std::move(origin)) {
    if (!root.is_map())
      throw Error::at(origin_, 0, "the scenario must be a map of keys (is the file empty?)");
    stack_.push_back({&root, "", {}});
  }

  void finish() { close_map(); }

  void real(const char* key, double& v, double, double) {
    if (const YNode* n = get(key)) v = number_of(*n, key);
  }
  void integer(const char* key, int& v, int lo, int hi, bool required = false) {
    const YNode* n = get(key);
    if (!n && required) throw fail(key, cat("is required (an integer in [", lo, ", ", hi, "])"));
    if (n) {
      const double d = number_of(*n, key);
      if (d != std::floor(d) || std::abs(d) > 2e9)
        throw fail(key, cat("expected an integer, got ", n->describe()));
      v = static_cast<int>(d);
    }
  }
  void seed(const char* key, uint64_t& v) {
    if (const YNode* n = get(key)) {
      const double d = number_of(*n, key);
      if (d != std::floor(d) || d < 0 || d > kMaxSeed)
        throw fail(key, cat("value ", n->describe(), " is not an integer in [0, 2147483647]"));
      v = static_cast<uint64_t>(d);
    }
  }
  void text(const char* key, std::string& v) {
    if (const YNode* n = get(key)) {
      if (n->type == YNode::Type::String) {
        v = n->text;
      } else if (n->type == YNode::Type::Number) {
        v = format_number(n->number);
      } else if (n->type == YNode::Type::Null) {
        v.clear();
      } else {
        throw fail(key, cat("expected a text, got ", n->describe()));
      }
    }
  }
  void choice(const char* key, std::string& v, const Choices& choices, bool required = false) {
    const YNode* n = get(key);
    if (!n && required) throw fail(key, cat("is required (one of ", join(choices, ", "), ")"));
    if (n) {
      if (n->type != YNode::Type::String)
        throw fail(key, cat("expected one of ", join(choices, ", "), "; got ", n->describe()));
      if (std::find(choices.begin(), choices.end(), n->text) == choices.end())
        throw fail(key, cat("value '", n->text, "' is not one of ", join(choices, ", "),
                            did_you_mean(n->text, choices)));
      v = n->text;
    }
  }
  void vec3(const char* key, Vec3& v, double, double) {
    if (const YNode* n = get(key)) {
      const auto d = numbers_of(*n, key, 3);
      v = Vec3(d[0], d[1], d[2]);
    }
  }
  void vec2(const char* key, Vec2& v, double, double) {
    if (const YNode* n = get(key)) {
      const auto d = numbers_of(*n, key, 2);
      v = Vec2(d[0], d[1]);
    }
  }
  void points(const char* key, std::vector<Vec2>& v, double, double, size_t) {
    if (const YNode* n = get(key)) {
      if (!n->is_seq())
        throw fail(key, cat("expected a list of [x, y] points, got ", n->describe()));
      v.clear();
      for (size_t i = 0; i < n->items.size(); ++i) {
        const auto d = numbers_of(n->items[i], cat(key, "[", i, "]"), 2);
        v.emplace_back(d[0], d[1]);
      }
    }
  }
  template <class T>
  void section(const char* key, T& sub, bool = true) {
    const YNode* n = get(key);
    if (!n || n->type == YNode::Type::Null) return;
    if (!n->is_map()) throw fail(key, cat("expected a map of keys, got ", n->describe()));
    stack_.push_back({n, path_of(key), {}});
    visit(*this, sub);
    close_map();
  }
  template <class T>
  void list(const char* key, std::vector<T>& items) {
    const YNode* n = get(key);
    if (!n || n->type == YNode::Type::Null) return;
    if (!n->is_seq()) throw fail(key, cat("expected a list, got ", n->describe()));
    items.clear();
    for (size_t i = 0; i < n->items.size(); ++i) {
      const YNode& item = n->items[i];
      const std::string p = cat(path_of(key), "[", i, "]");
      if (!item.is_map())
        throw Error::at(origin_, 0,
                        cat("key ", p, ": expected a map of keys, got ", item.describe()));
      items.emplace_back();
      stack_.push_back({&item, p, {}});
      visit(*this, items.back());
      close_map();
    }
  }

 private:
  struct Frame {
    const YNode* node;
    std::string path;
    Choices asked;
  };

  std::string path_of(const std::string& key) const {
    const std::string& base = stack_.back().path;
    return base.empty() ? key : base + "." + key;
  }
  Error fail(const std::string& key, const std::string& what) const {
    return Error::at(origin_, 0, cat("key ", path_of(key), ": ", what));
  }
  const YNode* get(const char* key) {
    stack_.back().asked.push_back(key);
    return stack_.back().node->find(key);
  }
  double number_of(const YNode& n, const std::string& key) const {
    if (n.type != YNode::Type::Number)
      throw fail(key, cat("expected a number, got ", n.describe()));
    return n.number;
  }
  std::vector<double> numbers_of(const YNode& n, const std::string& key, size_t count) const {
    if (!n.is_seq() || n.items.size() != count)
      throw fail(key, cat("expected a list of ", count, " numbers, got ", n.describe()));
    std::vector<double> out;
    for (const auto& item : n.items) out.push_back(number_of(item, key));
    return out;
  }
  void close_map() {
    const Frame& f = stack_.back();
    for (const auto& [k, child] : f.node->entries) {
      if (std::find(f.asked.begin(), f.asked.end(), k) != f.asked.end()) continue;
      const std::string p = f.path.empty() ? k : f.path + "." + k;
      throw Error::at(origin_, 0,
                      cat("key ", p, ": unknown key", did_you_mean(k, f.asked),
                          "; allowed here: ", join(f.asked, ", ")));
    }
    stack_.pop_back();
  }

  std::string origin_;
  std::vector<Frame> stack_;
};

// ---- Checker: ranges and choices of the struct --------------------------------------------------

class Checker {
 public:
  void real(const char* key, double& v, double lo, double hi) {
    if (!(std::isfinite(v) && v >= lo && v <= hi))
      throw fail(key, cat("value ", format_number(v), " is outside the allowed range ",
                          range_text(lo, hi)));
  }
  void integer(const char* key, int& v, int lo, int hi, bool required = false) {
    if (required && v == 0)
      throw fail(key, cat("is required (an integer in [", lo, ", ", hi, "])"));
    if (v < lo || v > hi)
      throw fail(key, cat("value ", v, " is outside the allowed range [", lo, ", ", hi, "]"));
  }
  void seed(const char* key, uint64_t& v) {
    if (static_cast<double>(v) > kMaxSeed)
      throw fail(key, cat("value ", v, " is outside the allowed range [0, 2147483647]"));
  }
  void text(const char* key, std::string& v) {
    if (v.find_first_of("\n\r\"#") != std::string::npos)
      throw fail(key, "must be one line without double quotes or '#'");
  }
  void choice(const char* key, std::string& v, const Choices& choices, bool required = false) {
    if (v.empty() && required)
      throw fail(key, cat("is required (one of ", join(choices, ", "), ")"));
    if (std::find(choices.begin(), choices.end(), v) == choices.end())
      throw fail(key, cat("value '", v, "' is not one of ", join(choices, ", ")));
  }
  void vec3(const char* key, Vec3& v, double lo, double hi) {
    for (int i = 0; i < 3; ++i) real(cat(key, "[", i, "]").c_str(), v[i], lo, hi);
  }
  void vec2(const char* key, Vec2& v, double lo, double hi) {
    for (int i = 0; i < 2; ++i) real(cat(key, "[", i, "]").c_str(), v[i], lo, hi);
  }
  void points(const char* key, std::vector<Vec2>& v, double lo, double hi, size_t min_count) {
    if (v.size() < min_count)
      throw fail(key, cat("needs at least ", min_count, " [x, y] points, got ", v.size()));
    for (size_t i = 0; i < v.size(); ++i) vec2(cat(key, "[", i, "]").c_str(), v[i], lo, hi);
  }
  template <class T>
  void section(const char* key, T& sub, bool = true) {
    paths_.push_back(path_of(key));
    visit(*this, sub);
    paths_.pop_back();
  }
  template <class T>
  void list(const char* key, std::vector<T>& items) {
    for (size_t i = 0; i < items.size(); ++i) {
      paths_.push_back(cat(path_of(key), "[", i, "]"));
      visit(*this, items[i]);
      paths_.pop_back();
    }
  }

 private:
  std::string path_of(const std::string& key) const {
    return paths_.empty() ? key : paths_.back() + "." + key;
  }
  Error fail(const std::string& key, const std::string& what) const {
    return Error(cat("key ", path_of(key), ": ", what));
  }
  std::vector<std::string> paths_;
};

// ---- Writer: struct -> YAML ---------------------------------------------------------------------

class Writer {
 public:
  std::string str() const { return os_.str(); }

  void real(const char* key, double& v, double, double) { line(key, format_number(v)); }
  void integer(const char* key, int& v, int, int, bool = false) { line(key, std::to_string(v)); }
  void seed(const char* key, uint64_t& v) { line(key, std::to_string(v)); }
  void text(const char* key, std::string& v) { line(key, "\"" + v + "\""); }
  void choice(const char* key, std::string& v, const Choices&, bool = false) {
    line(key, "\"" + v + "\"");
  }
  void vec3(const char* key, Vec3& v, double, double) {
    line(key,
         cat("[", format_number(v[0]), ", ", format_number(v[1]), ", ", format_number(v[2]), "]"));
  }
  void vec2(const char* key, Vec2& v, double, double) { line(key, pair(v)); }
  void points(const char* key, std::vector<Vec2>& v, double, double, size_t) {
    std::string s = "[";
    for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + pair(v[i]);
    line(key, s + "]");
  }
  // `write` false leaves an unused section out (a scenario without a background).
  template <class T>
  void section(const char* key, T& sub, bool write = true) {
    if (!write) return;
    line(key, "");
    ++depth_;
    visit(*this, sub);
    --depth_;
  }
  template <class T>
  void list(const char* key, std::vector<T>& items) {
    if (items.empty()) {
      line(key, "[]");
      return;
    }
    line(key, "");
    ++depth_;
    for (auto& item : items) {
      dash_ = true;
      ++depth_;
      visit(*this, item);
      --depth_;
    }
    --depth_;
  }

 private:
  static std::string pair(const Vec2& v) {
    return cat("[", format_number(v[0]), ", ", format_number(v[1]), "]");
  }
  void line(const std::string& key, const std::string& value) {
    if (dash_) {
      os_ << std::string(2 * (depth_ - 1), ' ') << "- ";
      dash_ = false;
    } else {
      os_ << std::string(2 * depth_, ' ');
    }
    os_ << key << ":" << (value.empty() ? "" : " ") << value << "\n";
  }
  std::ostringstream os_;
  int depth_ = 0;
  bool dash_ = false;
};

// ---- cross-checks
// --------------------------------------------------------------------------------

void check_polyline(const std::vector<Vec2>& pts, const std::string& key) {
  for (size_t i = 1; i < pts.size(); ++i)
    if ((pts[i] - pts[i - 1]).norm() < 1e-6)
      throw Error(cat("key ", key, ": points ", i - 1, " and ", i, " are the same"));
}

bool inside_room(const RoomSpec& r, const Vec3& p) {
  return std::abs(p.x()) < r.size.x() / 2 && std::abs(p.y()) < r.size.y() / 2 && p.z() > 0 &&
         p.z() < r.size.z();
}

// Relative file paths of the scenario made absolute from `base` (the scenario file's folder).
void resolve_paths(Scenario& s, const std::filesystem::path& base) {
  auto fix = [&](std::string& p) {
    if (!p.empty() && std::filesystem::path(p).is_relative())
      p = (base / p).lexically_normal().string();
  };
  fix(s.background.sequence);
  for (auto& o : s.objects) {
    fix(o.cutout.image);
    fix(o.cutout.depth);
    fix(o.cutout.mask);
  }
}

// A background changes two things before the keys are read: the camera defaults (7-Scenes) and
// the camera path, which the background's ground truth replaces.
void prepare_for_background(const YNode& root, const std::string& origin, Scenario& s) {
  const YNode* bg = root.find("background");
  if (!bg || bg->type == YNode::Type::Null) return;
  s.camera = sevenscenes_camera();
  if (root.find("camera_path"))
    throw Error::at(origin, 0,
                    "key camera_path: not used with a background (the camera follows the "
                    "background's ground truth, or background.still_frame); leave it out");
  const YNode* seq = bg->is_map() ? bg->find("sequence") : nullptr;
  if (bg->is_map() && (!seq || seq->type == YNode::Type::Null))
    throw Error::at(origin, 0,
                    "key background.sequence: is required (the folder of a TUM-layout sequence "
                    "with groundtruth.txt)");
}

Scenario parse_tree(YNode root, const std::string& origin,
                    const std::vector<std::string>& overrides, const std::string& default_name,
                    const std::string& base_dir) {
  for (const auto& o : overrides) {
    const auto eq = o.find('=');
    if (eq == std::string::npos || eq == 0)
      throw Error(cat("override '", o, "': expected key.path=value"));
    const std::string key = o.substr(0, eq);
    const std::string where = cat("override ", o);
    detail::set_yaml_path(root, key, detail::parse_yaml_value(o.substr(eq + 1), where), where);
  }
  Scenario s;
  s.name = default_name;
  prepare_for_background(root, origin, s);
  Parser p(root, origin);
  visit(p, s);
  p.finish();
  if (!base_dir.empty()) resolve_paths(s, base_dir);
  try {
    s.validate();
  } catch (const Error& e) {
    throw Error::at(origin, 0, e.what());
  }
  return s;
}

}  // namespace

void Scenario::validate() {
  Checker c;
  visit(c, *this);
  auto fail = [](const std::string& key, const std::string& what) {
    return Error(cat("key ", key, ": ", what));
  };
  if (!(camera.cx >= 0 && camera.cx <= camera.width))
    throw fail("camera.cx", cat("value ", format_number(camera.cx),
                                " is outside the image [0, camera.width = ", camera.width, "]"));
  if (!(camera.cy >= 0 && camera.cy <= camera.height))
    throw fail("camera.cy", cat("value ", format_number(camera.cy),
                                " is outside the image [0, camera.height = ", camera.height, "]"));
  try {
    pinhole().validate();
  } catch (const Error& e) {
    throw fail("camera", e.what());
  }
  if (sensor.depth_min_m >= sensor.depth_max_m)
    throw fail("sensor.depth_min_m",
               cat("must be below sensor.depth_max_m (", format_number(sensor.depth_max_m), ")"));
  if (perception.confidence_min > perception.confidence_max)
    throw fail("perception.confidence_min", "must not exceed perception.confidence_max");
  if (objects.size() > 255) throw fail("objects", cat("at most 255 objects, got ", objects.size()));
  const auto& cp = camera_path;
  const bool aimed = cp.type == "still" || cp.type == "static" || cp.type == "xyz" ||
                     cp.type == "rpy" || cp.type == "halfsphere";
  if (aimed) {
    if ((cp.look_at - cp.position).norm() < 1e-3)
      throw fail("camera_path.look_at", "must differ from camera_path.position");
    const Vec3 d = (cp.look_at - cp.position).normalized();
    if (std::abs(d.z()) > 0.999)
      throw fail("camera_path.look_at", "the camera must not look straight up or down");
    if (!inside_room(room, cp.position))
      throw fail("camera_path.position",
                 cat("is outside the room (room.size ", format_number(room.size.x()), " x ",
                     format_number(room.size.y()), " x ", format_number(room.size.z()),
                     ", centred on x = y = 0)"));
  }
  if (cp.type == "robot") check_polyline(cp.waypoints, "camera_path.waypoints");
  if (cp.type == "follow") {
    if (cp.target < 1 || cp.target > static_cast<int>(objects.size()))
      throw fail("camera_path.target",
                 cat("object id ", cp.target, " does not exist (ids 1..", objects.size(), ")"));
    const ObjectSpec& t = objects[cp.target - 1];
    if (t.kind != "person" || t.motion != "waypoints")
      throw fail("camera_path.target", cat("object ", cp.target,
                                           " must be a person with motion "
                                           "waypoints (it is a ",
                                           t.kind, " with motion ", t.motion, ")"));
  }
  if (background.enabled()) {
    if (sensor.motion_blur_samples > 1)
      throw fail("sensor.motion_blur_samples",
                 "must be 1 with a background (the real images carry their own blur)");
    if (background.still_frame >= 0 && background.first != 0)
      throw fail("background.first",
                 "is not used with background.still_frame (give one of the two)");
  }
  for (size_t i = 0; i < objects.size(); ++i) {
    const ObjectSpec& o = objects[i];
    const std::string base = cat("objects[", i, "]");
    if (o.kind == "cutout") {
      for (const auto& [key, file] :
           {std::pair<const char*, const std::string*>{"image", &o.cutout.image},
            {"depth", &o.cutout.depth},
            {"mask", &o.cutout.mask}})
        if (file->empty())
          throw fail(cat(base, ".cutout.", key), "is required (the path of an image file)");
    }
    if (o.class_name.empty()) throw fail(base + ".class", "must not be empty");
    if (o.class_name.find_first_of(" \t") != std::string::npos)
      throw fail(base + ".class", cat("'", o.class_name, "' must be one word (no spaces)"));
    if (o.class_name == "background") throw fail(base + ".class", "'background' is reserved");
    if (o.motion == "waypoints") check_polyline(o.waypoints, base + ".waypoints");
    if (o.kind == "pushed_box") {
      const int by = o.pushed_by;
      if (by > static_cast<int>(objects.size()) || by == static_cast<int>(i) + 1)
        throw fail(base + ".pushed_by",
                   cat("object id ", by, " is not another object (ids 1..", objects.size(), ")"));
      const ObjectSpec& p = objects[by - 1];
      if (p.kind != "person" || p.motion != "waypoints")
        throw fail(base + ".pushed_by",
                   cat("object ", by, " must be a person with motion waypoints"));
    }
  }
}

CameraSpec sevenscenes_camera() {
  CameraSpec c;
  c.fx = c.fy = 585.0;
  c.cx = 320.0;
  c.cy = 240.0;
  c.width = 640;
  c.height = 480;
  c.bf = 40.0;
  c.th_depth = 40.0;
  c.depth_factor = 1000.0;
  return c;
}

PinholeRgbd Scenario::pinhole() const {
  PinholeRgbd c;
  c.fx = camera.fx;
  c.fy = camera.fy;
  c.cx = camera.cx;
  c.cy = camera.cy;
  c.width = camera.width;
  c.height = camera.height;
  c.fps = fps;
  c.bf = camera.bf;
  c.th_depth_m = camera.th_depth * camera.bf / camera.fx;
  c.depth_factor = camera.depth_factor;
  c.rgb = true;
  return c;
}

Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides) {
  const std::filesystem::path base = std::filesystem::absolute(path).parent_path();
  return parse_tree(detail::read_yaml_file(path), path, overrides,
                    std::filesystem::path(path).stem().string(), base.string());
}

Scenario parse_scenario(const std::string& yaml_text, const std::string& origin,
                        const std::vector<std::string>& overrides) {
  return parse_tree(detail::parse_yaml_text(yaml_text, origin), origin, overrides, "unnamed", "");
}

std::string scenario_to_yaml(const Scenario& s) {
  Scenario copy = s;
  Writer w;
  visit(w, copy);
  return "%YAML:1.0\n# motionslam scenario, every value spelled out (sim/scenario.h documents "
         "the keys)\n" +
         w.str();
}

std::vector<std::string> scenario_search_dirs() {
  std::vector<std::string> dirs;
  if (const char* env = std::getenv("MOTIONSLAM_SCENARIO_DIR"); env && *env) dirs.push_back(env);
  for (const char* d : {MOTIONSLAM_SOURCE_SCENARIO_DIR, MOTIONSLAM_INSTALL_SCENARIO_DIR})
    if (*d) dirs.push_back(d);
  return dirs;
}

std::string resolve_scenario_path(const std::string& name_or_path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_regular_file(name_or_path, ec)) return name_or_path;
  const bool bare =
      name_or_path.find('/') == std::string::npos && fs::path(name_or_path).extension() != ".yaml";
  if (!bare) throw Error::at(name_or_path, 0, "scenario file does not exist");
  std::string looked;
  for (const auto& d : scenario_search_dirs()) {
    const fs::path p = fs::path(d) / (name_or_path + ".yaml");
    if (fs::is_regular_file(p, ec)) return p.string();
    looked += (looked.empty() ? "" : ", ") + d;
  }
  throw Error(cat("scenario '", name_or_path, "' is neither a file nor a scenario name in ",
                  looked.empty() ? "(no scenario folders)" : looked));
}

std::vector<std::string> list_scenarios(const std::string& dir) {
  namespace fs = std::filesystem;
  std::vector<std::string> names;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    if (it->path().extension() == ".yaml" && it->is_regular_file(ec))
      names.push_back(it->path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace motionslam::sim
