// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/core/settings.h"
#include "motionslam/core/settings_check.h"

#include <gtest/gtest.h>

#include "motionslam/core/camera.h"
#include "motionslam/core/error.h"
#include "test_support.h"

namespace motionslam {
namespace {
using testing::error_of;
using testing::scratch_dir;
using testing::source_dir;
using testing::write_file;

// The head of ORB-SLAM2's own TUM1.yaml layout, Viewer section included.
const char* kOrbSlam2File = R"(%YAML:1.0
Camera.fx: 517.306408
Camera.fy: 516.469215
Camera.cx: 318.643040
Camera.cy: 255.313989
Camera.k1: 0.262383
Camera.k2: -0.953104
Camera.p1: -0.005358
Camera.p2: 0.002628
Camera.k3: 1.163314
Camera.fps: 30.0
Camera.bf: 40.0
Camera.RGB: 1
ThDepth: 40.0
DepthMapFactor: 5000.0
ORBextractor.nFeatures: 1000
ORBextractor.scaleFactor: 1.2
ORBextractor.nLevels: 8
ORBextractor.iniThFAST: 20
ORBextractor.minThFAST: 7
Viewer.KeyFrameSize: 0.05
Viewer.KeyFrameLineWidth: 1
Viewer.GraphLineWidth: 0.9
Viewer.PointSize:2
Viewer.CameraSize: 0.08
Viewer.CameraLineWidth: 3
Viewer.ViewpointX: 0
Viewer.ViewpointY: -0.7
Viewer.ViewpointZ: -1.8
Viewer.ViewpointF: 500
)";

TEST(Settings, OrbSlam2FileLoadsUnchanged) {
  const std::string dir = scratch_dir("settings_orbslam2");
  write_file(dir + "/TUM1.yaml", kOrbSlam2File);
  const Settings s = Settings::load(dir + "/TUM1.yaml");
  EXPECT_DOUBLE_EQ(s.get_real("Camera.fx"), 517.306408);
  EXPECT_DOUBLE_EQ(s.get_real("Camera.k3"), 1.163314);
  EXPECT_EQ(s.get_int("ORBextractor.nLevels"), 8);
  EXPECT_EQ(s.get_int("Camera.width"), 640);  // not in the file: default
  EXPECT_FALSE(s.has("Camera.width"));
  EXPECT_TRUE(s.has("Camera.fx"));
  EXPECT_FALSE(s.get_bool("System.Deterministic"));
  EXPECT_EQ(s.ignored_keys().size(), 10u);  // the Viewer.* keys
  const PinholeRgbd cam = PinholeRgbd::from_settings(s);
  EXPECT_NEAR(cam.th_depth_m, 40.0 * 40.0 / 517.306408, 1e-12);
  EXPECT_DOUBLE_EQ(cam.depth_factor, 5000.0);
  EXPECT_TRUE(cam.has_distortion());
}

TEST(Settings, ShippedConfigsLoad) {
  for (const char* name : {"TUM1", "TUM2", "TUM3", "sevenscenes", "synthetic"}) {
    const std::string path = source_dir() + "/config/" + name + ".yaml";
    const Settings s = Settings::load(path);
    const PinholeRgbd cam = PinholeRgbd::from_settings(s);
    EXPECT_EQ(cam.width, 640) << name;
    EXPECT_TRUE(s.ignored_keys().empty()) << name;
  }
  const Settings seven = Settings::load(source_dir() + "/config/sevenscenes.yaml");
  EXPECT_DOUBLE_EQ(seven.get_real("DepthMapFactor"), 1000.0);
  EXPECT_DOUBLE_EQ(seven.get_real("Camera.fx"), 585.0);
  const Settings tum2 = Settings::load(source_dir() + "/config/TUM2.yaml");
  EXPECT_DOUBLE_EQ(tum2.get_real("DepthMapFactor"), 5208.0);
}

TEST(Settings, UnknownKeyInOwnSectionIsAnErrorWithSuggestion) {
  const std::string dir = scratch_dir("settings_unknown");
  write_file(dir + "/s.yaml", "%YAML:1.0\nCamera.fx: 500\nSystem.Determinstic: 1\n");
  const std::string msg = error_of([&] { Settings::load(dir + "/s.yaml"); });
  EXPECT_NE(msg.find("s.yaml"), std::string::npos) << msg;
  EXPECT_NE(msg.find("System.Determinstic"), std::string::npos) << msg;
  EXPECT_NE(msg.find("did you mean System.Deterministic"), std::string::npos) << msg;
  write_file(dir + "/t.yaml", "%YAML:1.0\nFilters.Whatever: 1\n");
  EXPECT_NE(error_of([&] { Settings::load(dir + "/t.yaml"); }).find("unknown key Filters.Whatever"),
            std::string::npos);
}

TEST(Settings, BadValuesNameKeyValueAndRange) {
  const std::string dir = scratch_dir("settings_bad");
  struct Case {
    const char* line;
    const char* expect;
  } cases[] = {
      {"System.Deterministic: 2", "value 2 is not 0 or 1"},
      {"ORBextractor.nLevels: 0", "value 0 is not an integer in [1, 32]"},
      {"ORBextractor.nLevels: 2.5", "not an integer in [1, 32]"},
      {"Camera.fx: -3", "Camera.fx: value -3 is not a number in"},
      {"Camera.fx: abc", "Camera.fx: value 'abc' is not a number"},
      {"DepthMapFactor: [1, 2]", "DepthMapFactor: expected a number"},
  };
  for (const auto& c : cases) {
    write_file(dir + "/s.yaml", std::string("%YAML:1.0\n") + c.line + "\n");
    const std::string msg = error_of([&] { Settings::load(dir + "/s.yaml"); });
    EXPECT_NE(msg.find(c.expect), std::string::npos) << c.line << " -> " << msg;
    EXPECT_NE(msg.find("s.yaml"), std::string::npos) << msg;
  }
}

TEST(Settings, MissingOrCorruptFile) {
  const std::string dir = scratch_dir("settings_corrupt");
  EXPECT_NE(error_of([&] { Settings::load(dir + "/nope.yaml"); }).find("nope.yaml"),
            std::string::npos);
  write_file(dir + "/c.yaml", "%YAML:1.0\nCamera.fx: [1, 2\n  : : :\n");
  const std::string msg = error_of([&] { Settings::load(dir + "/c.yaml"); });
  EXPECT_NE(msg.find("c.yaml"), std::string::npos) << msg;
}

TEST(Settings, RequiredKeyMissingNamesIt) {
  const std::string dir = scratch_dir("settings_required");
  write_file(dir + "/s.yaml", "%YAML:1.0\nCamera.fx: 500\nCamera.fy: 500\nCamera.cx: 320\n");
  const Settings s = Settings::load(dir + "/s.yaml");
  const std::string msg = error_of([&] { PinholeRgbd::from_settings(s); });
  EXPECT_NE(msg.find("missing required key Camera.cy"), std::string::npos) << msg;
}

TEST(Settings, NestedMapsFlatten) {
  const std::string dir = scratch_dir("settings_nested");
  write_file(dir + "/s.yaml", "%YAML:1.0\nSystem:\n  Deterministic: 1\n  Seed: 12\n");
  const Settings s = Settings::load(dir + "/s.yaml");
  EXPECT_TRUE(s.get_bool("System.Deterministic"));
  EXPECT_EQ(s.get_int("System.Seed"), 12);
}

TEST(Settings, SetOverridesAndValidates) {
  Settings s;
  s.set_assignment("System.Deterministic=1");
  EXPECT_TRUE(s.get_bool("System.Deterministic"));
  s.set("ORBextractor.nFeatures", "2000");
  EXPECT_EQ(s.get_int("ORBextractor.nFeatures"), 2000);
  EXPECT_NE(error_of([&] { s.set("ORBextractor.nFeatures", "lots"); }).find("not an integer"),
            std::string::npos);
  EXPECT_NE(error_of([&] { s.set("ORBextractor.nFeatures", "5"); }).find("[16, 100000]"),
            std::string::npos);
  EXPECT_NE(error_of([&] { s.set_assignment("NoEquals"); }).find("Key=Value"), std::string::npos);
  EXPECT_NE(error_of([&] { s.set("Sytem.Seed", "1"); }).find("did you mean System.Seed"),
            std::string::npos);
  EXPECT_EQ(s.get_int("ORBextractor.nFeatures"), 2000);  // a failed set changes nothing
}

TEST(Settings, ToYamlReadsBackTheSame) {
  Settings s = Settings::load(source_dir() + "/config/TUM1.yaml");
  s.set("System.Seed", "77");
  s.set("System.Deterministic", "1");
  const std::string dir = scratch_dir("settings_yaml");
  write_file(dir + "/dump.yaml", s.to_yaml());
  const Settings back = Settings::load(dir + "/dump.yaml");
  for (const auto& spec : settings_schema()) {
    if (spec.required && !s.has(spec.key)) continue;
    switch (spec.kind) {
      case ValueKind::Int:
      case ValueKind::Real:
        EXPECT_EQ(back.get_real(spec.key), s.get_real(spec.key)) << spec.key;
        break;
      case ValueKind::Bool:
        EXPECT_EQ(back.get_bool(spec.key), s.get_bool(spec.key)) << spec.key;
        break;
      case ValueKind::String:
        EXPECT_EQ(back.get_string(spec.key), s.get_string(spec.key)) << spec.key;
        break;
      case ValueKind::RealList:
        EXPECT_EQ(back.get_reals(spec.key), s.get_reals(spec.key)) << spec.key;
        break;
      case ValueKind::StringList:
        EXPECT_EQ(back.get_strings(spec.key), s.get_strings(spec.key)) << spec.key;
        break;
    }
  }
  EXPECT_EQ(back.get_int("System.Seed"), 77);
}

TEST(Settings, SchemaIsConsistent) {
  for (const auto& spec : settings_schema()) {
    EXPECT_FALSE(spec.doc.empty()) << spec.key;
    EXPECT_EQ(find_key_spec(spec.key), &spec) << "duplicate key " << spec.key;
    if (!spec.required) {
      Settings s;  // every default must pass its own validation
      EXPECT_NO_THROW(s.set(spec.key, spec.default_value)) << spec.key;
    }
  }
}

TEST(Settings, MisspeltOrbSlam2KeysAreWarningsWithASuggestion) {
  const std::string dir = scratch_dir("settings_misspelt");
  write_file(dir + "/s.yaml",
             "%YAML:1.0\nCamera.fx: 500.0\nORBextractor.nFeature: 700\nThDepht: 35.0\n"
             "Viewer.KeyFrameSize: 0.05\nFile.version: \"1.0\"\n");
  const Settings s = Settings::load(dir + "/s.yaml");
  EXPECT_EQ(s.get_int("ORBextractor.nFeatures"), 1000);  // the misspelt key changed nothing
  const std::vector<std::string> w = settings_warnings(s);
  ASSERT_EQ(w.size(), 2u);  // Viewer.* and File.* (other ORB-SLAM sections) stay silent
  EXPECT_NE(w[0].find("ORBextractor.nFeature "), std::string::npos) << w[0];
  EXPECT_NE(w[0].find("did you mean ORBextractor.nFeatures?"), std::string::npos) << w[0];
  EXPECT_NE(w[0].find(dir + "/s.yaml"), std::string::npos) << w[0];
  EXPECT_NE(w[1].find("did you mean ThDepth?"), std::string::npos) << w[1];
  EXPECT_NE(settings_warnings_as_comments(s).find("# warning: "), std::string::npos);
  // An ORB-SLAM2 file as shipped has nothing to warn about.
  write_file(dir + "/TUM1.yaml", kOrbSlam2File);
  EXPECT_TRUE(settings_warnings(Settings::load(dir + "/TUM1.yaml")).empty());
  EXPECT_TRUE(settings_warnings_as_comments(Settings::load(dir + "/TUM1.yaml")).empty());
}

}  // namespace
}  // namespace motionslam
