// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// Scenario files: every shipped scenario loads, writes back to the same scenario, and bad input
// (unknown key, wrong type, out-of-range value, missing file, bad reference) is an Error that
// names the file and the key.
#include <gtest/gtest.h>

#include <filesystem>

#include "motionslam/core/camera.h"
#include "motionslam/core/error.h"
#include "motionslam/core/settings.h"
#include "motionslam/sim/scenario.h"
#include "sim_test_util.h"
#include "test_support.h"

namespace motionslam::sim {
namespace {
namespace fs = std::filesystem;
using motionslam::testing::error_of;
using motionslam::testing::scratch_dir;
using motionslam::testing::source_dir;
using motionslam::testing::write_file;

// Synthetic rooms, then real backgrounds (which load without ../shared: nothing is read yet).
const char* const kShipped[] = {
    "static_room", "walking_xyz", "walking_static", "walking_rpy", "walking_halfsphere",
    "box_push",    "loop",        "robot_follow",   "box_cross",   "box_large"};
const char* const kShippedReal[] = {
    "kitchen_walking",    "kitchen_walking_b", "kitchen_walking_still", "kitchen_box_push",
    "kitchen_box_push_b", "kitchen_box_cross", "kitchen_box_cross_far"};

std::string minimal(const std::string& extra) {
  return "%YAML:1.0\nframes: 10\n" + extra;
}

TEST(Scenario, ShippedScenariosLoadAndRoundTrip) {
  std::vector<const char*> names(std::begin(kShipped), std::end(kShipped));
  names.insert(names.end(), std::begin(kShippedReal), std::end(kShippedReal));
  for (const char* name : names) {
    SCOPED_TRACE(name);
    const Scenario s = load_scenario(testing::scenario_file(name));
    EXPECT_EQ(s.name, name);
    EXPECT_FALSE(s.description.empty());
    const std::string yaml = scenario_to_yaml(s);
    const Scenario back = parse_scenario(yaml, "roundtrip");
    EXPECT_EQ(scenario_to_yaml(back), yaml);
  }
}

TEST(Scenario, RequiredScenariosAreListed) {
  const auto names = list_scenarios(source_dir() + "/config/scenarios");
  for (const char* name : kShipped)
    EXPECT_NE(std::find(names.begin(), names.end(), name), names.end()) << name;
  for (const char* name : kShippedReal)
    EXPECT_NE(std::find(names.begin(), names.end(), name), names.end()) << name;
  const std::string p = resolve_scenario_path("walking_xyz");
  EXPECT_TRUE(fs::is_regular_file(p)) << p;
  EXPECT_EQ(fs::path(p).filename(), "walking_xyz.yaml");
  EXPECT_NE(error_of([] { resolve_scenario_path("no_such_scenario"); }).find("no_such_scenario"),
            std::string::npos);
}

TEST(Scenario, CameraDefaultsEqualSyntheticYaml) {
  const Settings st = Settings::load(source_dir() + "/config/synthetic.yaml");
  const PinholeRgbd ref = PinholeRgbd::from_settings(st);
  const PinholeRgbd c = Scenario().pinhole();
  EXPECT_EQ(c.fx, ref.fx);
  EXPECT_EQ(c.fy, ref.fy);
  EXPECT_EQ(c.cx, ref.cx);
  EXPECT_EQ(c.cy, ref.cy);
  EXPECT_EQ(c.width, ref.width);
  EXPECT_EQ(c.height, ref.height);
  EXPECT_EQ(c.bf, ref.bf);
  EXPECT_EQ(c.th_depth_m, ref.th_depth_m);
  EXPECT_EQ(c.depth_factor, ref.depth_factor);
  EXPECT_EQ(c.fps, ref.fps);
}

TEST(Scenario, ParsesNestedValuesAndComments) {
  const Scenario s = parse_scenario(minimal(R"(
camera_path:
  type: xyz              # a comment after a plain string
  amplitude_m: [0.1, 0.2, 0.3]
objects:
  - kind: person
    waypoints: [[0, 1], [1, 1]]
    speed_mps: 0.5
  - kind: box
    class: suitcase
    motion: crossing
    distance_m: 3
)"),
                                    "text");
  EXPECT_EQ(s.frames, 10);
  EXPECT_EQ(s.camera_path.type, "xyz");
  EXPECT_EQ(s.camera_path.amplitude_m, Vec3(0.1, 0.2, 0.3));
  ASSERT_EQ(s.objects.size(), 2u);
  EXPECT_EQ(s.objects[0].class_name, "person");
  EXPECT_EQ(s.objects[0].motion, "waypoints");
  EXPECT_EQ(s.objects[0].speed_mps, 0.5);
  EXPECT_EQ(s.objects[0].waypoints.size(), 2u);
  EXPECT_EQ(s.objects[1].class_name, "suitcase");
  EXPECT_EQ(s.objects[1].distance_m, 3.0);
  EXPECT_EQ(s.objects[1].speed_mps, 0.1);  // the crossing default
}

TEST(Scenario, UnknownKeyNamesFileKeyAndSuggestion) {
  const std::string dir = scratch_dir("sim_scenario_unknown");
  const std::string path = dir + "/bad.yaml";
  write_file(path, minimal("sensor:\n  depth_nosie: 0\n"));
  const std::string msg = error_of([&] { load_scenario(path); });
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find("sensor.depth_nosie"), std::string::npos) << msg;
  EXPECT_NE(msg.find("did you mean depth_noise"), std::string::npos) << msg;

  // A key of another camera path type is unknown for this one.
  const std::string msg2 =
      error_of([] { parse_scenario(minimal("camera_path:\n  type: still\n  lap_s: 3\n"), "t"); });
  EXPECT_NE(msg2.find("camera_path.lap_s"), std::string::npos) << msg2;
  const std::string msg3 = error_of([] { parse_scenario(minimal("frame: 3\n"), "t"); });
  EXPECT_NE(msg3.find("did you mean frames"), std::string::npos) << msg3;
}

TEST(Scenario, OutOfRangeValueNamesKeyAndRange) {
  const std::string dir = scratch_dir("sim_scenario_range");
  const std::string path = dir + "/bad.yaml";
  write_file(
      path,
      minimal("objects:\n  - kind: person\n    waypoints: [[0, 0], [1, 0]]\n    speed_mps: 12\n"));
  const std::string msg = error_of([&] { load_scenario(path); });
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find("objects[0].speed_mps"), std::string::npos) << msg;
  EXPECT_NE(msg.find("[0, 10]"), std::string::npos) << msg;

  const std::string m2 = error_of([] { parse_scenario(minimal("fps: 0\n"), "t"); });
  EXPECT_NE(m2.find("fps"), std::string::npos);
  EXPECT_NE(m2.find("[1, 120]"), std::string::npos) << m2;
  const std::string m3 = error_of([] { parse_scenario(minimal("room:\n  size: [6, 5]\n"), "t"); });
  EXPECT_NE(m3.find("room.size"), std::string::npos) << m3;
  EXPECT_NE(m3.find("3 numbers"), std::string::npos) << m3;
  const std::string m4 = error_of([] { parse_scenario(minimal("png_compression: 2.5\n"), "t"); });
  EXPECT_NE(m4.find("integer"), std::string::npos) << m4;
  const std::string m5 =
      error_of([] { parse_scenario(minimal("sensor:\n  depth_noise: lots\n"), "t"); });
  EXPECT_NE(m5.find("expected a number"), std::string::npos) << m5;
  const std::string m6 =
      error_of([] { parse_scenario(minimal("camera_path:\n  type: circle\n"), "t"); });
  EXPECT_NE(m6.find("one of still, static"), std::string::npos) << m6;
}

TEST(Scenario, MissingFileAndSyntaxError) {
  const std::string missing = scratch_dir("sim_scenario_missing") + "/nope.yaml";
  const std::string msg = error_of([&] { load_scenario(missing); });
  EXPECT_NE(msg.find(missing), std::string::npos) << msg;
  EXPECT_NE(msg.find("does not exist"), std::string::npos) << msg;

  const std::string dir = scratch_dir("sim_scenario_syntax");
  write_file(dir + "/a.yaml", "%YAML:1.0\nroom:\n  size: [1, 2\n");
  EXPECT_NE(error_of([&] { load_scenario(dir + "/a.yaml"); }).find(dir + "/a.yaml"),
            std::string::npos);
  write_file(dir + "/b.yaml", "frames: 3\n");
  EXPECT_NE(error_of([&] { load_scenario(dir + "/b.yaml"); }).find("%YAML:1.0"), std::string::npos);
  write_file(dir + "/c.yaml", "%YAML:1.0\nframes: 3\nframes: 4\n");
  EXPECT_NE(error_of([&] { load_scenario(dir + "/c.yaml"); }).find("given twice"),
            std::string::npos);
}

TEST(Scenario, CrossReferencesAreChecked) {
  const std::string follow = minimal(
      "camera_path:\n  type: follow\n  target: 2\nobjects:\n  - kind: person\n"
      "    waypoints: [[0, 0], [1, 0]]\n");
  EXPECT_NE(error_of([&] { parse_scenario(follow, "t"); }).find("camera_path.target"),
            std::string::npos);
  const std::string push = minimal(
      "objects:\n  - kind: box\n    motion: static\n  - kind: pushed_box\n    pushed_by: 1\n");
  EXPECT_NE(error_of([&] { parse_scenario(push, "t"); }).find("objects[1].pushed_by"),
            std::string::npos);
  const std::string no_kind = minimal("objects:\n  - class: person\n");
  EXPECT_NE(error_of([&] { parse_scenario(no_kind, "t"); }).find("objects[0].kind: is required"),
            std::string::npos);
  const std::string out = minimal("camera_path:\n  position: [9, 0, 1]\n");
  EXPECT_NE(error_of([&] { parse_scenario(out, "t"); }).find("outside the room"),
            std::string::npos);
  const std::string range = minimal("sensor:\n  depth_min_m: 6\n  depth_max_m: 5\n");
  EXPECT_NE(error_of([&] { parse_scenario(range, "t"); }).find("sensor.depth_min_m"),
            std::string::npos);
}

TEST(Scenario, BackgroundSetsSevenScenesCameraAndResolvesPaths) {
  const std::string dir = scratch_dir("sim_scenario_background");
  write_file(dir + "/sub/s.yaml",
             "%YAML:1.0\nframes: 2\ncamera:\n  fy: 580\nbackground:\n  sequence: ../data/seq\n"
             "objects:\n  - kind: cutout\n    motion: static\n    cutout:\n      image: a.png\n"
             "      depth: /abs/d.png\n      mask: m/m.png\n");
  const Scenario s = load_scenario(dir + "/sub/s.yaml");
  EXPECT_EQ(s.camera.fx, 585);
  EXPECT_EQ(s.camera.fy, 580);
  EXPECT_EQ(s.camera.cx, 320);
  EXPECT_EQ(s.camera.depth_factor, 1000);
  EXPECT_EQ(s.background.sequence, fs::path(dir + "/data/seq").lexically_normal().string());
  EXPECT_EQ(s.objects[0].cutout.image, fs::path(dir + "/sub/a.png").lexically_normal().string());
  EXPECT_EQ(s.objects[0].cutout.depth, "/abs/d.png");
  EXPECT_EQ(s.objects[0].class_name, "person");
  // From text, relative paths stay relative (to the current folder); without a background the
  // camera defaults stay config/synthetic.yaml's.
  EXPECT_EQ(parse_scenario("%YAML:1.0\nbackground:\n  sequence: x/y\n", "t").background.sequence,
            "x/y");
  EXPECT_EQ(parse_scenario("%YAML:1.0\nframes: 2\n", "t").camera.fx, 525);
  // The written scenario has no camera_path and reads back the same.
  const std::string yaml = scenario_to_yaml(s);
  EXPECT_EQ(yaml.find("camera_path"), std::string::npos);
  EXPECT_EQ(scenario_to_yaml(parse_scenario(yaml, "back")), yaml);
}

TEST(Scenario, OverridesPatchTheFile) {
  const Scenario s =
      load_scenario(testing::scenario_file("box_cross"),
                    {"objects.0.speed_mps=0.05", "objects.0.distance_m=3",
                     "camera_path.type=static", "frames=12", "sensor.depth_noise=0"});
  EXPECT_EQ(s.objects[0].speed_mps, 0.05);
  EXPECT_EQ(s.objects[0].distance_m, 3.0);
  EXPECT_EQ(s.camera_path.type, "static");
  EXPECT_EQ(s.frames, 12);
  EXPECT_EQ(s.sensor.depth_noise, 0.0);
  const std::string f = testing::scenario_file("box_cross");
  EXPECT_NE(error_of([&] { load_scenario(f, {"objects.3.speed_mps=1"}); }).find("out of range"),
            std::string::npos);
  EXPECT_NE(
      error_of([&] { load_scenario(f, {"objects.0.sped=1"}); }).find("did you mean speed_mps"),
      std::string::npos);
  EXPECT_NE(error_of([&] { load_scenario(f, {"frames"}); }).find("key.path=value"),
            std::string::npos);
  EXPECT_NE(error_of([&] { load_scenario(f, {"fps=500"}); }).find("[1, 120]"), std::string::npos);
}

TEST(Scenario, SeedsRoundTripUpToTheirLimit) {
  Scenario s = testing::empty_room();
  s.seed = 2147483647;
  s.room.texture_seed = 123456789;
  const Scenario back = parse_scenario(scenario_to_yaml(s), "t");
  EXPECT_EQ(back.seed, 2147483647u);
  EXPECT_EQ(back.room.texture_seed, 123456789u);
  s.seed = 2147483648u;
  EXPECT_NE(error_of([&] { s.validate(); }).find("[0, 2147483647]"), std::string::npos);
  EXPECT_NE(error_of([] { parse_scenario(minimal("seed: -4\n"), "t"); }).find("seed"),
            std::string::npos);
}

TEST(Scenario, ValidateCatchesProgrammaticMistakes) {
  Scenario s = testing::empty_room();
  s.sensor.max_incidence_deg = 120;
  EXPECT_NE(error_of([&] { s.validate(); }).find("sensor.max_incidence_deg"), std::string::npos);
  s = testing::empty_room();
  s.objects.push_back(testing::static_box(Vec3(1, 0, 0), Vec3(0.5, 0.5, 0.5)));
  s.objects[0].class_name = "two words";
  EXPECT_NE(error_of([&] { s.validate(); }).find("objects[0].class"), std::string::npos);
  s.objects[0].class_name = "box";
  EXPECT_NO_THROW(s.validate());
}

}  // namespace
}  // namespace motionslam::sim
