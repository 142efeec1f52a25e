// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// The shipped walking scenarios put people on 10-40 % of the image (as in TUM's walking
// sequences), over their first 60 frames; the other scenarios have what they promise.
#include <gtest/gtest.h>

#include "motionslam/sim/renderer.h"
#include "motionslam/sim/world.h"
#include "sim_test_util.h"

namespace motionslam::sim {
namespace {

struct Coverage {
  double person = 0, dynamic = 0;
};

// Mean fractions of the image covered by people and by any object, over frames [0, frames).
Coverage coverage(const World& w, int frames) {
  Renderer r(w);
  RenderedFrame f;
  Coverage c;
  const double pixels = 640.0 * 480.0;
  for (int i = 0; i < frames; ++i) {
    const double t = w.frame_time(i);
    r.render(w, t, w.camera_pose(t), static_cast<uint64_t>(i), f);
    int ppl = 0, dyn = 0;
    for (int v = 0; v < f.instances.rows; ++v)
      for (int u = 0; u < f.instances.cols; ++u) {
        const int id = f.instances.at<uint8_t>(v, u);
        if (!id) continue;
        ++dyn;
        ppl += w.scenario().objects[id - 1].kind == "person";
      }
    c.person += ppl / pixels / frames;
    c.dynamic += dyn / pixels / frames;
  }
  return c;
}

TEST(Coverage, WalkingScenariosHaveTenToFortyPercentPeople) {
  for (const char* name : {"walking_xyz", "walking_static", "walking_rpy", "walking_halfsphere"}) {
    const World w(load_scenario(testing::scenario_file(name)));
    const Coverage c = coverage(w, 60);
    RecordProperty(name, std::to_string(c.person));
    EXPECT_GE(c.person, 0.10) << name;
    EXPECT_LE(c.person, 0.40) << name;
  }
}

TEST(Coverage, StaticRoomHasNothingMovingAndLargeBoxCoversAThird) {
  EXPECT_EQ(coverage(World(load_scenario(testing::scenario_file("static_room"))), 5).dynamic, 0.0);
  const Coverage big = coverage(World(load_scenario(testing::scenario_file("box_large"))), 5);
  EXPECT_GT(big.dynamic, 0.25);
  EXPECT_LT(big.dynamic, 0.40);
}

}  // namespace
}  // namespace motionslam::sim
