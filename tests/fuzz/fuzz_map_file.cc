// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// Map files, loaded into an empty map for the camera the seed maps were made with (TUM's
// 640 x 480, fx = fy = 525). The checksum is made to match the payload first (first input byte
// odd), so that the fuzzer reaches the content checks and not only the checksum test.
#include <cstring>

#include "fuzz_support.h"
#include "motionslam/core/error.h"
#include "motionslam/map/map_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace motionslam;
  if (size == 0) return 0;
  std::vector<uint8_t> b(data + 1, data + size);
  if ((data[0] & 1) && b.size() >= 28) {
    // magic (8), version (4), payload size (8), payload, FNV-1a hash (8)
    const uint64_t payload = b.size() - 28;
    std::memcpy(&b[12], &payload, 8);
    uint64_t h = 1469598103934665603ull;
    for (size_t i = 20; i < 20 + payload; ++i) h = (h ^ b[i]) * 1099511628211ull;
    std::memcpy(&b[20 + payload], &h, 8);
  }
  const std::string path = fuzz::write("map.msmap", b.data(), b.size());
  PinholeRgbd cam;
  cam.fx = cam.fy = 525, cam.cx = 319.5, cam.cy = 239.5, cam.bf = 40, cam.th_depth_m = 3.05;
  cam.width = 640, cam.height = 480;
  Map map;
  LoopEdges loops;
  try {
    load_map_file(path, map, cam, loops);
  } catch (const Error&) {
  }
  return 0;
}
