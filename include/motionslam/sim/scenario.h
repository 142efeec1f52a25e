// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// Scenarios: everything that defines one synthetic RGB-D sequence. A scenario is a YAML file in
/// OpenCV FileStorage form (`%YAML:1.0` first line; nested maps and sequences). Every key is
/// optional unless marked (required); unknown keys, values of the wrong type and values outside
/// the range below are errors naming the file, the key path (e.g. `objects[1].speed_mps`) and
/// what is allowed. Units: metres, seconds, degrees; world frame z up, floor at z = 0, the room
/// spans x in [-size/2, size/2], y likewise, z in [0, size.z].
///
/// Top level
///   name: text                     scenario name (default: file name without .yaml)
///   description: text              one line shown by make_sequence --list
///   frames: int [1, 100000]        number of frames (300)
///   fps: real [1, 120]             frame rate (30)
///   seed: int [0, 2^31-1]          seed of all noise: sensor, perception (0)
///   t0: real [0, 4e9]              timestamp of frame 0, seconds (1700000000)
///   png_compression: int [0, 9]    PNG compression level of the images written (1)
/// camera:        intrinsics (defaults = config/synthetic.yaml)
///   fx, fy: real [1, 1e5] (525)   cx, cy: real (319.5, 239.5; inside the image)
///   width, height: int [16, 8192] (640, 480)   bf: real [1e-3, 1e6] (40)
///   th_depth: real [1e-3, 1e4] (40)   depth_factor: real [1, 65535] (5000 units per metre)
/// sensor:        Kinect-like depth model and image effects
///   depth_noise: real [0, 20]          scale of sigma(z) = 0.0012 + 0.0019 (z - 0.4)^2 m;
///                                      0 = exact depth (1)
///   depth_min_m: real [0, 10]          no reading nearer than this (0.4)
///   depth_max_m: real [0.1, 13]        no reading beyond this (5.0)
///   max_incidence_deg: real [1, 90]    no reading where ray and surface normal differ more (78)
///   edge_dropout: real [0, 1]          chance of no reading at a depth discontinuity (0)
///   edge_jump_m: real [0.001, 10]      depth step to a neighbour that counts as one (0.1)
///   color_noise: real [0, 50]          sigma of Gaussian colour noise, grey levels (0)
///   motion_blur_samples: int [1, 32]   colour sub-frames averaged over the exposure; 1 = off (1)
///   exposure_s: real [0, 0.5]          exposure time for motion blur (0.02)
/// room:
///   size: [x, y, z] real [1, 50]      room extent (6, 5, 2.8)
///   furniture: standard|none         built-in furniture along the walls (standard)
///   boxes: list of static boxes, each {position: [x, y, z_bottom], size: [sx, sy, sz], yaw_deg}
///   texture_seed: int [0, 2^31-1]    seed of every texture (walls, furniture, objects) (1)
///   texels_per_m: real [20, 2000]    texture resolution of walls, floor and ceiling (200)
/// camera_path:   T_wc over time; `type` decides which other keys apply
///   type: still|static|xyz|rpy|halfsphere|loop|robot|follow (still)
///   still, static, xyz, rpy, halfsphere:
///     position: [x, y, z]             camera centre (-2.0, 0, 1.3)
///     look_at: [x, y, z]              point the optical axis goes through (2.5, 0, 1.0)
///   static:     jitter_m [0, 0.2] (0.004), jitter_deg [0, 10] (0.4): small hand-held shake
///   xyz:        amplitude_m [right, down, forward] [0, 3] (0.3, 0.15, 0.25),
///               period_s [3 values] [0.1, 1000] (6, 7.5, 9): sinusoidal translation
///   rpy:        amplitude_deg [roll, pitch, yaw] [0, 90] (12, 10, 20), period_s as xyz
///   halfsphere: radius_m [0.05, 5] (0.6), sweep_deg [azimuth, elevation] [0, 90] (50, 30),
///               sweep_period_s [2 values] [0.1, 1000] (12, 8): camera on the front half sphere
///               through `position`, always looking at `look_at`
///   loop:       center [x, y] (0, 0), radii_m [rx, ry] [0.05, 20] (1.0, 0.8), height_m [0.05, 5]
///               (1.3), lap_s [0.5, 10000] (30), phase_deg [-360, 360] (180), pitch_deg
///               [-80, 80] (0), look outward|inward|forward (outward): one lap of an ellipse per
///               lap_s, starting at angle phase_deg; it is back at its start after lap_s
///   robot:      waypoints [[x, y], ...] (required, >= 2), speed_mps [0.001, 5] (0.3),
///               repeat none|loop|pingpong (loop), height_m [0.01, 3] (0.2), pitch_deg [-80, 80]
///               (0), start_time_s [0, 1e6] (0): a ground robot, planar, looking along its path
///   follow:     target: int (object id, a person on waypoints; required), distance_m [0.3, 10]
///               (1.5), height_m (0.2), pitch_deg (0): a ground robot that drives along the
///               person's path `distance_m` behind and looks at the person
/// background:    a real static RGB-D sequence behind the objects instead of the synthetic room
///   sequence: path                   TUM-layout folder with groundtruth.txt (T_wc) (required in
///                                    the section); relative paths start at the scenario file's
///                                    folder. The camera follows its ground truth; its colour and
///                                    depth are kept, and each object pixel is z-tested against
///                                    the real depth (nearer, or no real reading: the object's
///                                    colour, sensor depth and id; else the real pixel, id 0)
///   first: int [0, 1e6]              index of the first frame used, associations order (0);
///                                    frames first .. first + frames - 1 must exist
///   still_frame: int [-1, 1e6]       >= 0: this one frame for every output frame, a still camera
///                                    (like TUM walking_static); -1: the moving camera (-1)
///   depth_factor: real [1, 65535]    raw depth units per metre of the background (1000, 7-Scenes)
///   up: [x, y, z]                    world up in the background's world frame; [0, 0, 0] =
///                                    estimated from the floor, table and counter tops (0, 0, 0)
///   camera_height_m: real [-1, 5]    mean camera centre above the scenario floor (z = 0); -1 =
///                                    estimated from the lowest horizontal surface seen (-1)
///   hole_fill_px: int [0, 50]        for the z-test, a real pixel without a reading counts as
///                                    the nearest reading within this many pixels, so objects
///                                    do not show through the small holes of a nearer real
///                                    surface; larger holes (and 0) let the object win (8)
///   The scenario's world: x along the cameras' mean viewing direction (level), y to its left, z
///   up, origin on the floor below the mean camera centre (the still frame's centre when still),
///   so object positions read as "x m in front of the camera". The room is not rendered (only
///   room.texture_seed is used), sensor.* applies to the objects' pixels only (the real ones are
///   kept as recorded), camera_path must be left out, the camera block defaults to
///   7-Scenes (fx = fy = 585, cx = 320, cy = 240, 640 x 480, depth_factor 1000) and must match
///   the background's image size; timestamps are the background's (still: t0 + i / fps).
/// objects:       list of moving objects; ids 1..N in file order (instance mask values)
///   kind: person|box|pushed_box|cutout (required)
///   class: text                      semantic class, one word (default person / box / chair /
///                                    person)
///   texture_seed: int                texture of this object (0 = from room.texture_seed and id)
///   height_m: real [0.5, 2.5]        person height (1.75)
///   size: [sx, sy, sz] [0.02, 20]    box extent in its own frame, x forward (0.5, 0.4, 0.6)
///   motion: static|linear|waypoints|crossing (person, box: waypoints; pushed_box: static)
///     static:    position [x, y, z_bottom], yaw_deg
///     linear:    position, velocity [vx, vy, vz] [-20, 20] m/s, yaw_deg, yaw_rate_dps [-720, 720],
///                start_time_s [0, 1e6] (0), duration_s [0, 1e9] (1e9 = no end)
///     waypoints: waypoints [[x, y], ...] (required, >= 2), speed_mps [0, 10] (1.0),
///                repeat none|loop|pingpong (pingpong), start_time_s (0), elevation_m [0, 20] (0)
///     crossing:  distance_m [0.2, 50] (1.0), speed_mps [0, 10] (0.1), cross_time_s
///                [-1, 1e6] (-1 = middle of the sequence), direction left_to_right|right_to_left,
///                elevation_m (0): crosses the camera's initial view at right angles, at
///                `distance_m` in front of the initial camera centre, on the optical axis at
///                cross_time_s
///   cutout only: `cutout:` a person cut out of a real RGB-D image with its mask, drawn as an
///                upright billboard that faces the camera, with the real colour and the person's
///                real depth relief, moving like a person (motion keys as above)
///     image, depth, mask: path       colour, uint16 depth and uint8 mask files (required);
///                                    relative to the scenario file's folder
///     mask_value: int [0, 255] (0)   mask pixels of this value belong to people
///     component: int [0, 100] (0)    which connected region of them, largest first
///     fx, fy, cx, cy: real           source camera (535.4, 539.2, 320.1, 247.6: TUM fr3)
///     depth_factor: real [1, 65535]  raw depth units per metre of `depth` (5000, TUM)
///     max_relief_m: real [0.05, 2]   mask pixels farther than this from the region's median
///                                    depth are background, not person (0.4)
///     scale: real [0.2, 5] (1)       size factor (1 = the person's real size)
///   pushed_box only: pushed_by (id of a person on waypoints, required), push_distance_m
///                [0, 100] (1.5), contact_m [0, 2] (0.35): static until the person comes within
///                contact_m of its footprint, then moves with the person for push_distance_m
/// perception:    simulated detector and segmenter (from ground truth plus noise)
///   miss_prob: real [0, 1] (0.05)          a visible instance gets no detection
///   box_jitter_px: real [0, 100] (2)       sigma of each box edge
///   confidence_min, confidence_max: [0, 1] (0.6, 0.95)
///   false_positives_per_frame: [0, 10] (0) expected spurious boxes per frame
///   min_visible_px: int [0, 1e7] (150)     smaller instances are never detected
///   contour_px: int [-30, 30] (3)          segmentation misses the contour by this (< 0: grows)
///   segmentation_miss_prob: real [0, 1] (0.03)  an instance is absent from the segmentation

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "motionslam/core/camera.h"
#include "motionslam/core/se3.h"

namespace motionslam::sim {

using Vec2 = Eigen::Vector2d;

/// Camera intrinsics; defaults equal config/synthetic.yaml.
struct CameraSpec {
  double fx = 525.0, fy = 525.0;  ///< pixels
  double cx = 319.5, cy = 239.5;  ///< pixels
  int width = 640, height = 480;  ///< pixels
  double bf = 40.0;               ///< baseline (m) times fx
  double th_depth = 40.0;         ///< ThDepth, in baselines
  double depth_factor = 5000.0;   ///< raw depth units per metre (DepthMapFactor)
};

/// Kinect-like depth model and colour effects.
struct SensorSpec {
  double depth_noise = 1.0;       ///< scale of sigma(z) = 0.0012 + 0.0019 (z - 0.4)^2 m; 0 exact
  double depth_min_m = 0.4;       ///< m
  double depth_max_m = 5.0;       ///< m
  double max_incidence_deg = 78;  ///< deg between ray and surface normal
  double edge_dropout = 0.0;      ///< probability of no reading at a depth discontinuity
  double edge_jump_m = 0.1;       ///< m
  double color_noise = 0.0;       ///< grey levels (sigma)
  int motion_blur_samples = 1;    ///< 1 = off
  double exposure_s = 0.02;       ///< s
};

/// A static textured box standing in the room (furniture).
struct StaticBoxSpec {
  Vec3 position{0, 0, 0};  ///< centre of the bottom face, world (m)
  Vec3 size{0.5, 0.5, 0.5};
  double yaw_deg = 0;
};

struct RoomSpec {
  Vec3 size{6.0, 5.0, 2.8};            ///< m
  std::string furniture = "standard";  ///< standard | none
  std::vector<StaticBoxSpec> boxes;    ///< extra static boxes
  uint64_t texture_seed = 1;
  double texels_per_m = 200;
};

/// The camera's motion (see the file comment for which keys each type uses).
struct CameraPathSpec {
  std::string type = "still";
  Vec3 position{-2.0, 0.0, 1.3};
  Vec3 look_at{2.5, 0.0, 1.0};
  double jitter_m = 0.004, jitter_deg = 0.4;      // static
  Vec3 amplitude_m{0.3, 0.15, 0.25};              // xyz
  Vec3 amplitude_deg{12, 10, 20};                 // rpy
  Vec3 period_s{6, 7.5, 9};                       // xyz, rpy
  double radius_m = 0.6;                          // halfsphere
  Vec2 sweep_deg{50, 30}, sweep_period_s{12, 8};  // halfsphere
  Vec2 center{0, 0}, radii_m{1.0, 0.8};           // loop
  double lap_s = 30, phase_deg = 180;             // loop
  std::string look = "outward";                   // loop
  std::vector<Vec2> waypoints;                    // robot
  double speed_mps = 0.3;                         // robot
  std::string repeat = "loop";                    // robot
  double start_time_s = 0;                        // robot
  int target = 0;                                 // follow
  double distance_m = 1.5;                        // follow
  double height_m = -1;  ///< loop, robot, follow: camera height (m); -1 = 1.3 (loop), 0.2
  double pitch_deg = 0;  ///< loop, robot, follow: + looks up (deg)
};

/// A real RGB-D sequence behind the objects (see the file comment).
struct BackgroundSpec {
  std::string sequence;          ///< folder; "" = no background (the synthetic room)
  int first = 0;                 ///< first frame used (index in associations order)
  int still_frame = -1;          ///< >= 0: this frame for every output frame (still camera)
  double depth_factor = 1000.0;  ///< raw depth units per metre
  Vec3 up{0, 0, 0};              ///< world up in the background's frame; zero = estimated
  double camera_height_m = -1;   ///< m above the floor; -1 = estimated
  int hole_fill_px = 8;          ///< real holes occlude like the nearest reading this near

  bool enabled() const { return !sequence.empty(); }
};

/// A person cut out of a real RGB-D image (see the file comment).
struct CutoutSpec {
  std::string image, depth, mask;  ///< files
  int mask_value = 0;
  int component = 0;                                      ///< largest region first
  double fx = 535.4, fy = 539.2, cx = 320.1, cy = 247.6;  ///< pixels, source camera
  double depth_factor = 5000.0;
  double max_relief_m = 0.4;  ///< m
  double scale = 1.0;
};

/// One moving object (see the file comment).
struct ObjectSpec {
  std::string kind;        ///< person | box | pushed_box | cutout
  std::string class_name;  ///< "" = by kind: person, box, chair
  uint64_t texture_seed = 0;
  double height_m = 1.75;                   ///< person
  Vec3 size{0.5, 0.4, 0.6};                 ///< box, pushed_box
  std::string motion;                       ///< "" = by kind
  Vec3 position{0, 0, 0};                   ///< static, linear: bottom centre
  double yaw_deg = 0;                       ///< static, linear
  Vec3 velocity{0, 0, 0};                   ///< linear (m/s)
  double yaw_rate_dps = 0;                  ///< linear
  double start_time_s = 0;                  ///< linear, waypoints
  double duration_s = 1e9;                  ///< linear
  std::vector<Vec2> waypoints;              ///< waypoints
  double speed_mps = -1;                    ///< waypoints (1.0), crossing (0.1); -1 = by motion
  std::string repeat = "pingpong";          ///< waypoints
  double elevation_m = 0;                   ///< waypoints, crossing: bottom height above the floor
  double distance_m = 1.0;                  ///< crossing
  double cross_time_s = -1;                 ///< crossing; -1 = middle of the sequence
  std::string direction = "left_to_right";  ///< crossing
  int pushed_by = 0;                        ///< pushed_box
  double push_distance_m = 1.5;             ///< pushed_box
  double contact_m = 0.35;                  ///< pushed_box
  CutoutSpec cutout;                        ///< cutout
};

/// Noise of the simulated detector and segmenter.
struct PerceptionSpec {
  double miss_prob = 0.05;
  double box_jitter_px = 2.0;
  double confidence_min = 0.6, confidence_max = 0.95;
  double false_positives_per_frame = 0.0;
  int min_visible_px = 150;
  int contour_px = 3;
  double segmentation_miss_prob = 0.03;
};

struct Scenario {
  std::string name = "unnamed";
  std::string description;
  int frames = 300;
  double fps = 30;
  uint64_t seed = 0;
  double t0 = 1700000000.0;  ///< s
  int png_compression = 1;
  CameraSpec camera;
  SensorSpec sensor;
  RoomSpec room;
  CameraPathSpec camera_path;
  BackgroundSpec background;
  std::vector<ObjectSpec> objects;
  PerceptionSpec perception;

  /// Fills the by-kind defaults ("" class and motion, -1 speed) and checks every value and every
  /// cross-reference (ranges, follow target, pushed_by). Throws Error naming the key path.
  void validate();
  /// The pinhole camera (fps from `fps`).
  PinholeRgbd pinhole() const;
};

/// The camera of 7-Scenes (fx = fy = 585, cx = 320, cy = 240, 640 x 480, depth factor 1000):
/// the camera defaults of a scenario with a background.
CameraSpec sevenscenes_camera();

/// Parses a scenario file. `overrides` are "key.path=value" assignments applied to the file's
/// tree before parsing (e.g. "objects.0.speed_mps=0.05", "camera_path.type=still"). Relative
/// paths (background.sequence, objects[i].cutout.*) are made absolute from the file's folder.
/// The result is validated. Throws Error naming the file (or the override) and the key.
Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides = {});
/// As load_scenario, from YAML text; `origin` names the text in errors; relative paths are
/// left as they are (relative to the current folder).
Scenario parse_scenario(const std::string& yaml_text, const std::string& origin,
                        const std::vector<std::string>& overrides = {});
/// The scenario with every value spelled out, as YAML that parse_scenario reads back to the same
/// scenario.
std::string scenario_to_yaml(const Scenario& s);

/// Folders searched for scenario names: $MOTIONSLAM_SCENARIO_DIR, the source tree's
/// config/scenarios, and PREFIX/share/motionslam/config/scenarios of the installed library.
std::vector<std::string> scenario_search_dirs();
/// A path to a scenario file: `name_or_path` itself when it names a file, else NAME.yaml in the
/// search folders. Throws Error listing where it looked.
std::string resolve_scenario_path(const std::string& name_or_path);
/// Names (file stems) of the scenarios in `dir`, sorted.
std::vector<std::string> list_scenarios(const std::string& dir);

}  // namespace motionslam::sim
