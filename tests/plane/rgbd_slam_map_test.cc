// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// Planes of the map that rgbd_slam builds from the synthetic static_room: make_sequence writes the
// sequence, rgbd_slam maps it (map.ply in the first camera frame), and the segmentation, with only
// the first frame's up (-y of the camera) as a hint, must find the floor and every room wall
// that holds enough map points, labelled ground and wall.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "motionslam/core/error.h"
#include "motionslam/io/ply.h"
#include "motionslam/io/trajectory.h"
#include "motionslam/plane/plane_segmenter.h"
#include "test_support.h"

namespace motionslam {
namespace {
namespace fs = std::filesystem;
using V = Eigen::Vector3f;

int run(const std::string& cmd, std::string& output) {
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  char buf[512];
  output.clear();
  while (p && fgets(buf, sizeof buf, p)) output += buf;
  const int status = p ? pclose(p) : -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(RgbdSlamMap, StaticRoomFloorAndWallsFoundAndLabelled) {
  const std::string bin = testing::binary_dir() + "/bin/";
  if (!fs::exists(bin + "make_sequence") || !fs::exists(bin + "rgbd_slam"))
    MOTIONSLAM_SKIP("make_sequence or rgbd_slam not built");
  const std::string d = testing::scratch_dir("plane_rgbd_slam_map");
  std::string out;
  ASSERT_EQ(
      run(cat(bin, "make_sequence --scenario static_room --out ", d, "/seq --set frames=150"), out),
      0)
      << out;
  ASSERT_EQ(run(cat(bin, "rgbd_slam --settings ", d, "/seq/settings.yaml --sequence ", d,
                    "/seq --out ", d, "/slam --quiet --deterministic"),
                out),
            0)
      << out;
  const PointCloud map = read_ply(d + "/slam/map.ply");
  ASSERT_GT(map.size(), 500u);

  PlaneOptions o;
  o.up_hint = V(0, -1, 0);  // a level first camera frame (x right, y down, z forward)
  const PlaneSegmentation seg = PlaneSegmenter(o).segment(map.xyz);
  ASSERT_TRUE(seg.up_estimated);

  // The map frame is the first camera frame: its world pose is the first ground-truth pose.
  const Trajectory gt = read_tum_trajectory(d + "/seq/groundtruth.txt");
  ASSERT_FALSE(gt.empty());
  const Eigen::Matrix3f R = gt.poses.front().rotation_matrix().cast<float>();
  const V t = gt.poses.front().translation().cast<float>();
  EXPECT_GT((R * seg.up).z(), 0.999f) << "up is not the world's z";

  struct Surface {
    const char* name;
    V normal;  // world, into the room
    float d;
    PlaneLabel label;
  };
  const Surface surfaces[] = {
      {"floor", V(0, 0, 1), 0.0f, PlaneLabel::Ground},
      {"wall x+", V(-1, 0, 0), 3.0f, PlaneLabel::Wall},
      {"wall x-", V(1, 0, 0), 3.0f, PlaneLabel::Wall},
      {"wall y+", V(0, -1, 0), 2.5f, PlaneLabel::Wall},
      {"wall y-", V(0, 1, 0), 2.5f, PlaneLabel::Wall},
  };
  int checked = 0;
  for (const Surface& s : surfaces) {
    size_t near = 0;
    for (const V& p : map.xyz) near += std::abs(s.normal.dot(R * p + t) + s.d) < 0.03f;
    if (near < 2u * static_cast<size_t>(o.min_inliers)) continue;  // hardly mapped
    ++checked;
    bool found = false;
    for (const Plane& p : seg.planes) {
      const V n_w = R * p.normal;
      const float d_w = p.d - n_w.dot(t);
      if (std::abs(n_w.dot(s.normal)) < std::cos(3.0f * static_cast<float>(M_PI) / 180)) continue;
      const float d_s = n_w.dot(s.normal) > 0 ? d_w : -d_w;
      if (std::abs(d_s - s.d) > 0.05f) continue;
      found = true;
      EXPECT_EQ(p.label, s.label) << s.name << " labelled " << to_string(p.label);
    }
    EXPECT_TRUE(found) << s.name << " (" << near << " map points) not found";
  }
  EXPECT_GE(checked, 2) << "the map should hold the floor and the front wall at least";
}

}  // namespace
}  // namespace motionslam
