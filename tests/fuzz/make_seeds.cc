// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// Writes the binary seed inputs of the fuzz targets into corpus/<target>/ (scripts/fuzz.sh
// --seeds): small valid images, flow and PLY files, a three-keyframe map file, and one encoded
// message of every LCM type (RGB-D frames raw and compressed). The text seeds (settings, lists,
// trajectories) are copied by scripts/fuzz.sh from config/ and the TUM-layout test data.
// Usage: make_seeds CORPUS_DIR
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "lcm_samples.h"
#include "motionslam/core/error.h"
#include "motionslam/feature/orb_extractor.h"
#include "motionslam/io/flow_file.h"
#include "motionslam/io/ply.h"
#include "motionslam/map/key_frame.h"
#include "motionslam/map/map_file.h"

namespace fs = std::filesystem;
using namespace motionslam;

namespace {

std::string dir_of(const std::string& root, const std::string& target) {
  const std::string d = root + "/" + target;
  fs::create_directories(d);
  return d;
}

void write_bytes(const std::string& path, const std::vector<uint8_t>& b) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(b.data()), std::streamsize(b.size()));
  if (!out) throw Error(cat(path, ": cannot write"));
}

void images(const std::string& root) {
  const std::string d = dir_of(root, "image");
  cv::Mat bgr;
  cv::cvtColor(testing::sample_texture(40, 30, 1), bgr, cv::COLOR_GRAY2BGR);
  cv::Mat d16;
  testing::sample_texture(40, 30, 2).convertTo(d16, CV_16U, 40);
  std::vector<uint8_t> b;
  cv::imencode(".png", bgr, b), write_bytes(d + "/bgr8.png", b);
  cv::imencode(".png", d16, b), write_bytes(d + "/depth16.png", b);
  cv::imencode(".png", testing::sample_texture(40, 30, 3), b), write_bytes(d + "/grey8.png", b);
  cv::imencode(".jpg", bgr, b, {cv::IMWRITE_JPEG_QUALITY, 80}), write_bytes(d + "/bgr.jpg", b);
  cv::imencode(".jpg", bgr, b, {cv::IMWRITE_JPEG_PROGRESSIVE, 1}), write_bytes(d + "/prog.jpg", b);
}

void flow_and_ply(const std::string& root) {
  cv::Mat flow(6, 8, CV_32FC2, cv::Scalar(1.5f, -0.25f));
  write_flo(dir_of(root, "flo") + "/small.flo", flow);
  PointCloud c;
  for (int i = 0; i < 5; ++i) {
    c.xyz.emplace_back(0.1f * i, -0.2f * i, 1.0f + i);
    c.rgb.push_back({uint8_t(10 * i), 20, 30});
    c.label.push_back(i % 2);
  }
  const std::string d = dir_of(root, "ply");
  write_ply(d + "/binary.ply", c, "seed");
  std::ofstream(d + "/ascii.ply") << "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\n"
                                     "property float y\nproperty float z\nend_header\n"
                                     "0 0 1\n0.5 -0.5 2\n";
}

void map_file(const std::string& root) {
  PinholeRgbd cam;
  cam.fx = cam.fy = 525, cam.cx = 319.5, cam.cy = 239.5, cam.bf = 40, cam.th_depth_m = 3.05;
  cam.width = 640, cam.height = 480;
  OrbOptions oo;
  oo.n_features = 60;
  oo.n_levels = 2;
  const OrbExtractor orb{oo};
  Map map;
  std::vector<KeyFramePtr> kfs;
  for (int k = 0; k < 3; ++k) {
    RgbdImage img;
    img.color = testing::sample_texture(640, 480, 7 + k);
    img.depth_m = cv::Mat(480, 640, CV_32F, cv::Scalar(2.0f));
    img.timestamp = 10.0 + k;
    Frame f(img, cam, orb, 5 * k);
    f.set_pose(SE3(Eigen::Quaterniond::Identity(), Vec3(0.1 * k, 0, 0)));
    auto kf = std::make_shared<KeyFrame>(f, map.new_keyframe_id());
    map.add_keyframe(kf);
    kfs.push_back(kf);
  }
  for (size_t i = 0; i < kfs[0]->size(); i += 2) {
    auto p = std::make_shared<MapPoint>(map.new_point_id(), kfs[0]->unproject_world(i), 0, 0);
    for (int k = 0; k < 2; ++k) {
      if (i >= kfs[k]->size()) continue;
      p->add_observation(kfs[k].get(), static_cast<int>(i));
      kfs[k]->set_map_point(i, p);
    }
    p->compute_distinctive_descriptor();
    p->update_normal_and_depth();
    map.add_point(p);
  }
  for (const auto& kf : kfs) kf->update_connections();
  const std::string d = dir_of(root, "map_file");
  const std::string tmp = d + "/.map.msmap";
  save_map_file(tmp, map, cam, {{0, 2}});
  std::ifstream in(tmp, std::ios::binary);
  std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), {});
  fs::remove(tmp);
  for (uint8_t fix : {0, 1}) {  // first byte: 1 = the target fixes the checksum
    std::vector<uint8_t> b = {fix};
    b.insert(b.end(), bytes.begin(), bytes.end());
    write_bytes(d + "/map" + std::to_string(fix) + ".msmap", b);
  }
}

void lcm_messages(const std::string& root) {
  const std::string d = dir_of(root, "lcm");
  for (const auto& m : testing::lcm_samples()) {
    std::vector<uint8_t> b = {m.fuzz_type};  // the fuzz target's type byte in front
    b.insert(b.end(), m.bytes.begin(), m.bytes.end());
    write_bytes(d + "/" + m.name, b);
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_seeds CORPUS_DIR\n");
    return 2;
  }
  try {
    images(argv[1]);
    flow_and_ply(argv[1]);
    map_file(argv[1]);
    lcm_messages(argv[1]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "make_seeds: %s\n", e.what());
    return 1;
  }
  return 0;
}
