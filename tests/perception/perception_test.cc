// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/perception/perception.h"

#include <gtest/gtest.h>

#include <sys/resource.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "motionslam/core/error.h"
#include "motionslam/filter/keypoint_filter.h"
#include "motionslam/io/flow_file.h"
#include "motionslam/perception/carry.h"
#include "test_support.h"

using namespace motionslam;
using namespace motionslam::testing;
namespace fs = std::filesystem;

namespace {
PerceptionOptions options_of(const Settings& s) {
  return PerceptionOptions::from_settings(s);
}

cv::Mat texture(int seed, cv::Size size) {
  cv::Mat t(size, CV_8UC1);
  cv::RNG rng(seed);
  rng.fill(t, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(t, t, cv::Size(0, 0), 2.0);
  cv::normalize(t, t, 0, 255, cv::NORM_MINMAX);
  return t;
}
}  // namespace

TEST(Perception, FileDetectorAndSegmenterReadTheSimulatorLayout) {
  const std::string dir = scratch_dir("perception_files");
  write_file(dir + "/perception/detections.txt",
             "# timestamp class confidence u0 v0 u1 v1\n"
             "1700000000.000000 person 0.9 10 20 30 40\n"
             "1700000000.000000 chair 0.8 50 50 60 70\n"
             "1700000000.000000 person 0.2 0 0 5 5\n"
             "1700000000.033333 person 0.9 -5 0 700 479\n");
  write_file(dir + "/perception/classes.txt", "0 background\n1 person\n2 chair\n");
  fs::create_directories(dir + "/perception/segmentation");
  cv::Mat seg = cv::Mat::zeros(480, 640, CV_8UC1);
  seg(cv::Rect(10, 20, 21, 21)).setTo(1);
  cv::imwrite(dir + "/perception/segmentation/1700000000.000000.png", seg);
  Settings s;
  s.set("Perception.Detector.Type", "sim");
  s.set("Perception.Segmenter.Type", "sim");
  s.set("Perception.DataDir", dir);
  Perception p(options_of(s), {true, true, false, false});
  EXPECT_TRUE(p.needs_color());
  const cv::Mat img(480, 640, CV_8UC3, cv::Scalar(0, 0, 0)), gray(480, 640, CV_8UC1);
  const PerceptionResult r = p.run(img, gray, cv::Mat(), 1700000000.0);
  ASSERT_EQ(r.detections.size(), 2u);  // the 0.2 one is below Perception.Detector.Confidence
  EXPECT_EQ(r.detections[0].class_name, "person");
  EXPECT_TRUE(r.detections[0].dynamic);
  EXPECT_EQ(r.detections[0].box, cv::Rect(10, 20, 21, 21));
  EXPECT_FALSE(r.detections[1].dynamic);  // chair is not in Perception.Detector.DynamicClasses
  EXPECT_EQ(r.segment_classes, (std::vector<std::string>{"background", "person", "chair"}));
  EXPECT_EQ(r.segment_dynamic[1], 1);
  EXPECT_EQ(r.segment_dynamic[2], 0);
  EXPECT_EQ(cv::countNonZero(r.segmentation), 21 * 21);
  // The next frame's box is clipped to the image; the next frame has no mask: a clear error.
  s.set("Perception.Segmenter.Type", "none");
  Perception q(options_of(s), {true, false, false, false});
  const PerceptionResult r2 = q.run(img, gray, cv::Mat(), 1700000000.033333);
  ASSERT_EQ(r2.detections.size(), 1u);
  EXPECT_EQ(r2.detections[0].box, cv::Rect(0, 0, 640, 480));
  s.set("Perception.Segmenter.Type", "sim");
  Perception q2(options_of(s), {false, true, false, false});
  EXPECT_NE(error_of([&] { q2.run(img, gray, cv::Mat(), 1700000000.033333); }).find("no mask"),
            std::string::npos);
}

TEST(Perception, MissingSourcesAreStartUpErrors) {
  Settings s;
  // The filter needs a detector but none is configured.
  EXPECT_NE(error_of([&] {
              Perception p(options_of(s), {true, false, false, false});
            }).find("Perception.Detector.Type"),
            std::string::npos);
  s.set("Perception.Detector.Type", "darknet");
  s.set("Perception.Detector.Model", "no/such.weights");
  s.set("Perception.Detector.Config", "no/such.cfg");
  s.set("Perception.ModelDir", "/nonexistent");
  const std::string e = error_of([&] { Perception p(options_of(s), {true, false, false, false}); });
  EXPECT_NE(e.find("Perception.Detector.Model"), std::string::npos) << e;
  EXPECT_NE(e.find("/nonexistent/no/such.weights"), std::string::npos) << e;
  // Not needed: not opened.
  EXPECT_EQ(error_of([&] { Perception p(options_of(s), {false, false, false, false}); }), "");
  s.set("Perception.Segmenter.Type", "onnx");
  s.set("Perception.Segmenter.Model", "missing.onnx");
  EXPECT_NE(error_of([&] {
              Perception p(options_of(s), {false, true, false, false});
            }).find("Perception.Segmenter.Model"),
            std::string::npos);
  // A file that is not a model.
  const std::string dir = scratch_dir("perception_bad_model");
  write_file(dir + "/bad.onnx", "not a network");
  s.set("Perception.Segmenter.Model", dir + "/bad.onnx");
  EXPECT_NE(error_of([&] {
              Perception p(options_of(s), {false, true, false, false});
            }).find("cannot load"),
            std::string::npos);
  // MOTIONSLAM_MODELS overrides Perception.ModelDir.
  ::setenv("MOTIONSLAM_MODELS", "/models-from-env", 1);
  EXPECT_EQ(options_of(s).model_dir, "/models-from-env");
  ::unsetenv("MOTIONSLAM_MODELS");
  EXPECT_EQ(resolve_model_path("a/b.onnx", "/m"), "/m/a/b.onnx");
  EXPECT_EQ(resolve_model_path("/abs/b.onnx", "/m"), "/abs/b.onnx");
}

TEST(Perception, DenseFlowPointsFromThisFrameToThePreviousOne) {
  const cv::Mat prev = texture(7, cv::Size(160, 120));
  cv::Mat cur;
  const cv::Mat shift = (cv::Mat_<double>(2, 3) << 1, 0, 3, 0, 1, -2);  // content moves +3, -2
  cv::warpAffine(prev, cur, shift, prev.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT);
  for (const char* type : {"dis_ultrafast", "dis_medium", "farneback"}) {
    Settings s;
    s.set("Perception.Flow.Type", type);
    Perception p(options_of(s), {false, false, true, false});
    EXPECT_FALSE(p.needs_color()) << type;  // the flow reads grey only (no colour given here)
    const cv::Mat img;
    const PerceptionResult r = p.run(img, cur, prev, 1.0);
    ASSERT_EQ(r.flow.type(), CV_32FC2) << type;
    const cv::Scalar m = cv::mean(r.flow(cv::Rect(30, 30, 100, 60)));
    EXPECT_NEAR(m[0], -3.0, 0.3) << type;
    EXPECT_NEAR(m[1], 2.0, 0.3) << type;
  }
  // .flo files named by timestamp.
  const std::string dir = scratch_dir("perception_flo");
  cv::Mat f(120, 160, CV_32FC2, cv::Scalar(1.5f, -0.5f));
  write_flo(dir + "/2.500000.flo", f);
  Settings s;
  s.set("Perception.Flow.Type", "file");
  s.set("Perception.Flow.Dir", dir);
  Perception p(options_of(s), {false, false, true, false});
  const PerceptionResult r = p.run(cv::Mat(), cur, prev, 2.5);
  EXPECT_FLOAT_EQ(r.flow.at<cv::Vec2f>(5, 5)[0], 1.5f);
  EXPECT_NE(error_of([&] { p.run(cv::Mat(), cur, prev, 3.0); }).find("no .flo"), std::string::npos);
}

namespace {
// The real TUM walking_xyz frames and models of ../shared.
struct RealData {
  std::string shared = shared_dir();
  std::vector<fs::path> frames;
  bool ok() {
    if (shared.empty()) return false;
    const fs::path d = fs::path(shared) / "data/tum_walking_xyz_2frames/rgb";
    if (!fs::is_directory(d)) return false;
    for (const auto& e : fs::directory_iterator(d)) frames.push_back(e.path());
    std::sort(frames.begin(), frames.end());
    return !frames.empty();
  }
  cv::Mat person_mask(const fs::path& rgb) const {
    const cv::Mat m = cv::imread(
        (rgb.parent_path().parent_path() / "mask" / rgb.filename()).string(), cv::IMREAD_GRAYSCALE);
    return m == 0;
  }
};
double iou(const cv::Mat& a, const cv::Mat& b) {
  return static_cast<double>(cv::countNonZero(a & b)) / std::max(1, cv::countNonZero(a | b));
}
}  // namespace

TEST(Perception, RealNetworksFindThePeopleInTumWalkingXyz) {
  RealData data;
  if (!data.ok()) MOTIONSLAM_SKIP("../shared/data/tum_walking_xyz_2frames is absent");
  Settings s = Settings::load(source_dir() + "/config/TUM3.yaml");
  s.set("Perception.ModelDir", data.shared + "/models");
  s.set("Perception.Async", "0");  // each frame's own inference
  Perception p(options_of(s), {true, true, false, false});
  for (const auto& f : data.frames) {
    const cv::Mat bgr = cv::imread(f.string(), cv::IMREAD_COLOR);
    cv::Mat gray;
    cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
    const PerceptionResult r = p.run(bgr, gray, cv::Mat(), 0.0);
    int people = 0;
    for (const auto& d : r.detections) people += d.dynamic && d.class_name == "person";
    EXPECT_GE(people, 1) << f;
    const cv::Mat truth = data.person_mask(f);
    const cv::Mat dyn = bbox_reduction_mask(r, bgr.size(), 2);
    EXPECT_GE(iou(dyn, truth), 0.6) << f;
    // The naive box variant covers far more than the people.
    cv::Mat boxes = cv::Mat::zeros(bgr.size(), CV_8UC1);
    for (const auto& d : r.detections)
      if (d.dynamic) boxes(d.box).setTo(255);
    EXPECT_LT(iou(boxes, truth), iou(dyn, truth)) << f;
  }
  // FastestDet through the ONNX path finds a person too.
  s.set("Perception.Detector.Type", "onnx");
  s.set("Perception.Detector.Model", "fastestdet/FastestDet.onnx");
  s.set("Perception.Detector.Classes", "fastestdet/coco.names");
  s.set("Perception.Detector.InputSize", "352");
  s.set("Perception.Detector.Confidence", "0.5");
  Perception q(options_of(s), {true, false, false, false});
  const cv::Mat bgr = cv::imread(data.frames[0].string(), cv::IMREAD_COLOR);
  const PerceptionResult r = q.run(bgr, cv::Mat(), cv::Mat(), 0.0);
  int people = 0;
  for (const auto& d : r.detections) people += d.class_name == "person";
  EXPECT_GE(people, 1);
}

TEST(Perception, GroundTruthMasksAreTheMovingObjects) {
  const std::string dir = scratch_dir("perception_gt");
  fs::create_directories(dir + "/gt/masks");
  cv::Mat ids = cv::Mat::zeros(20, 20, CV_8UC1);
  ids(cv::Rect(0, 0, 5, 5)).setTo(1);
  ids(cv::Rect(10, 10, 5, 5)).setTo(2);
  cv::imwrite(dir + "/gt/masks/5.000000.png", ids);
  write_file(dir + "/gt/objects.txt",
             "# timestamp id tx ty tz qx qy qz qw vx vy vz\n"
             "5.000000 1 0 0 0 0 0 0 1 0.5 0 0\n"
             "5.000000 2 0 0 0 0 0 0 1 0 0 0\n");
  const GroundTruthMasks gt(dir);
  const cv::Mat m = gt.moving_mask(5.0);
  EXPECT_EQ(cv::countNonZero(m), 25);
  EXPECT_EQ(m.at<uint8_t>(2, 2), 255);
  EXPECT_EQ(m.at<uint8_t>(12, 12), 0);  // object 2 stands still
  EXPECT_NE(error_of([&] { gt.moving_mask(6.0); }), "");
}

// Carrying: the flow says where each pixel was in the earlier frame, so an object the earlier
// frame's labels and boxes show moves with it.
TEST(Perception, CarriedLabelsAndBoxesFollowTheFlow) {
  cv::Mat labels = cv::Mat::zeros(60, 80, CV_8UC1);
  labels(cv::Rect(20, 10, 15, 12)).setTo(15);
  // Every pixel was 3 px left and 2 px lower in the earlier frame: the scene moved by (+3, -2).
  cv::Mat flow(labels.size(), CV_32FC2, cv::Scalar(-3.0f, 2.0f));
  const cv::Mat carried = carry_labels(labels, flow);
  cv::Mat expected = cv::Mat::zeros(labels.size(), CV_8UC1);
  expected(cv::Rect(23, 8, 15, 12)).setTo(15);
  EXPECT_EQ(cv::countNonZero(carried != expected), 0);
  // What came from outside the image is background.
  const cv::Mat edge = carry_labels(cv::Mat(labels.size(), CV_8UC1, cv::Scalar(7)), flow);
  EXPECT_EQ(edge.at<uint8_t>(30, 0), 0);   // came from u = -3
  EXPECT_EQ(edge.at<uint8_t>(59, 40), 0);  // from v = 61
  EXPECT_EQ(edge.at<uint8_t>(30, 40), 7);

  Detection2D d;
  d.class_name = "person";
  d.box = cv::Rect(20, 10, 15, 12);
  Detection2D gone = d;
  gone.box = cv::Rect(0, 0, 2, 2);
  cv::Mat away(labels.size(), CV_32FC2, cv::Scalar(40.0f, 0.0f));  // moved 40 px left
  const auto boxes = carry_detections({d}, flow);
  ASSERT_EQ(boxes.size(), 1u);
  EXPECT_EQ(boxes[0].box, cv::Rect(23, 8, 15, 12));
  EXPECT_EQ(boxes[0].class_name, "person");
  EXPECT_TRUE(carry_detections({gone}, away).empty());
  EXPECT_THROW(carry_labels(labels, cv::Mat(labels.size(), CV_32FC1)), Error);
}

// The nice value of this process's thread named `name` (Linux /proc), or -100 when none is.
int nice_of_thread(const std::string& name) {
  namespace fs = std::filesystem;
  for (const auto& task : fs::directory_iterator("/proc/self/task")) {
    std::ifstream comm(task.path() / "comm");
    std::string c;
    std::getline(comm, c);
    if (c != name) continue;
    std::ifstream stat(task.path() / "stat");
    std::string line;
    std::getline(stat, line);
    // Fields after the ")" that ends the name: state is field 3, nice field 19.
    std::istringstream rest(line.substr(line.rfind(')') + 2));
    std::string field;
    for (int i = 3; i <= 19 && rest >> field; ++i) {
    }
    return std::stoi(field);
  }
  return -100;
}

// Perception.Async: the networks run on their own thread; a frame takes the newest result that
// has come back, carried to it by the flow, while it is no older than Perception.MaxAgeS.
TEST(Perception, AsyncInferenceRunsBesideTheCallerAndCarriesItsResult) {
  RealData data;
  if (!data.ok()) MOTIONSLAM_SKIP("../shared/data/tum_walking_xyz_2frames is absent");
  Settings s = Settings::load(source_dir() + "/config/TUM3.yaml");
  s.set("Perception.ModelDir", data.shared + "/models");
  const cv::Mat bgr = cv::imread(data.frames[0].string(), cv::IMREAD_COLOR);
  cv::Mat gray;
  cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
  const cv::Mat truth = data.person_mask(data.frames[0]);
  {
    Perception p(options_of(s), {true, true, false, false});
    ASSERT_TRUE(p.asynchronous());
    const PerceptionResult r0 = p.run(bgr, gray, cv::Mat(), 10.0);
    EXPECT_EQ(r0.detector_ms, 0);  // nothing inferred on this thread
    EXPECT_EQ(r0.segmenter_ms, 0);
    p.wait_for_inference();
    // Perception.AsyncNice (10): the inference thread yields to tracking.
    EXPECT_EQ(nice_of_thread("ms-infer"), std::max(10, getpriority(PRIO_PROCESS, 0)));
    // The next frame (the same image: zero flow) gets frame 0's result, 1/30 s old.
    const PerceptionResult r1 = p.run(bgr, gray, gray, 10.0 + 1.0 / 30);
    EXPECT_TRUE(r1.fresh);
    EXPECT_GT(r1.worker_ms, 0);
    EXPECT_EQ(r1.detector_ms, 0);
    EXPECT_NEAR(r1.age_s, 1.0 / 30, 1e-9);
    int people = 0;
    for (const auto& d : r1.detections) people += d.dynamic && d.class_name == "person";
    EXPECT_GE(people, 1);
    EXPECT_GE(iou(bbox_reduction_mask(r1, bgr.size(), 2), truth), 0.6);
    // Without the flow to this frame (a frame was lost) the result cannot be carried here.
    p.wait_for_inference();
    const PerceptionResult r2 = p.run(bgr, gray, cv::Mat(), 10.0 + 2.0 / 30);
    EXPECT_EQ(r2.age_s, -1);
    EXPECT_TRUE(r2.detections.empty());
    EXPECT_TRUE(r2.segmentation.empty());
  }
  {
    s.set("Perception.MaxAgeS", "0.05");
    s.set("Perception.AsyncNice", "0");
    Perception p(options_of(s), {true, true, false, false});
    p.run(bgr, gray, cv::Mat(), 10.0);
    p.wait_for_inference();
    EXPECT_EQ(nice_of_thread("ms-infer"), getpriority(PRIO_PROCESS, 0));
    const PerceptionResult late = p.run(bgr, gray, gray, 10.1);  // 0.1 s > MaxAgeS
    EXPECT_TRUE(late.fresh);
    EXPECT_EQ(late.age_s, -1);
    EXPECT_TRUE(late.detections.empty());
  }
  // Deterministic runs infer inline, on every frame.
  s.set("System.Deterministic", "1");
  Perception inline_p(options_of(s), {true, false, false, false});
  EXPECT_FALSE(inline_p.asynchronous());
  const PerceptionResult r = inline_p.run(bgr, gray, cv::Mat(), 0.0);
  EXPECT_EQ(r.age_s, 0);
  EXPECT_GT(r.detector_ms, 0);
}
