// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/sim/sequence_writer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <thread>

#include <time.h>

#include <opencv2/imgcodecs.hpp>

#include "async_writer.h"
#include "motionslam/core/atomic_file.h"
#include "motionslam/core/error.h"
#include "motionslam/core/settings.h"
#include "motionslam/core/text.h"
#include "motionslam/core/timing.h"
#include "motionslam/io/trajectory.h"
#include "motionslam/sim/background.h"
#include "motionslam/sim/perception_sim.h"
#include "motionslam/sim/renderer.h"
#include "motionslam/sim/world.h"
#include "yaml_tree.h"

namespace motionslam::sim {
namespace fs = std::filesystem;

namespace {

const char* const kDirs[] = {"rgb", "depth", "gt", "perception"};
const char* const kFiles[] = {"summary.json",     "rgb.txt",         "depth.txt",
                              "associations.txt", "groundtruth.txt", "settings.yaml",
                              "scenario.yaml"};

// Makes `out` ready: missing, empty, or an earlier sequence whose files are removed (summary.json
// first, so that it reads as incomplete from the first moment).
void prepare_out_dir(const std::string& out) {
  std::error_code ec;
  if (fs::exists(out, ec)) {
    if (!fs::is_directory(out, ec))
      throw Error::at(out, 0, "output path exists and is not a folder");
    bool looks_like_sequence = false;
    bool empty = true;
    for (fs::directory_iterator it(out, ec), end; !ec && it != end; it.increment(ec)) {
      empty = false;
      const std::string name = it->path().filename().string();
      for (const char* f : kFiles) looks_like_sequence |= name == f;
      looks_like_sequence |= name == "rgb";
    }
    if (ec) throw Error::at(out, 0, cat("cannot read the output folder: ", ec.message()));
    if (!empty && !looks_like_sequence)
      throw Error::at(out, 0,
                      "output folder is not empty and holds no sequence; refusing to write into it "
                      "(give a new or empty folder)");
    for (const char* f : kFiles) {
      fs::remove(fs::path(out) / f, ec);
      if (ec)
        throw Error::at((fs::path(out) / f).string(), 0, cat("cannot remove: ", ec.message()));
    }
    for (const char* d : kDirs) {
      fs::remove_all(fs::path(out) / d, ec);
      if (ec)
        throw Error::at((fs::path(out) / d).string(), 0, cat("cannot remove: ", ec.message()));
    }
  }
  for (const char* d : {"rgb", "depth", "gt/masks", "perception/segmentation"}) {
    fs::create_directories(fs::path(out) / d, ec);
    if (ec) throw Error::at(out, 0, cat("cannot create the output folder: ", ec.message()));
  }
  // Creating folders can succeed where writing files does not (e.g. read-only bind mounts).
  write_text_atomically((fs::path(out) / "gt" / ".write_test").string(), "");
  fs::remove(fs::path(out) / "gt" / ".write_test", ec);
}

std::string settings_yaml(const Scenario& s) {
  Settings st;
  const CameraSpec& c = s.camera;
  st.set("Camera.fx", format_number(c.fx));
  st.set("Camera.fy", format_number(c.fy));
  st.set("Camera.cx", format_number(c.cx));
  st.set("Camera.cy", format_number(c.cy));
  for (const char* k : {"Camera.k1", "Camera.k2", "Camera.p1", "Camera.p2", "Camera.k3"})
    st.set(k, "0");
  st.set("Camera.width", std::to_string(c.width));
  st.set("Camera.height", std::to_string(c.height));
  st.set("Camera.fps", format_number(s.fps));
  st.set("Camera.bf", format_number(c.bf));
  st.set("Camera.RGB", "1");
  st.set("ThDepth", format_number(c.th_depth));
  st.set("DepthMapFactor", format_number(c.depth_factor));
  std::string y = st.to_yaml();
  const auto nl = y.find('\n');
  return y.substr(0, nl + 1) + "# camera of the synthetic sequence '" + s.name +
         "' (written by make_sequence); other keys take their defaults\n" + y.substr(nl + 1);
}

// CPU time of the calling thread (ms): the rendering cost alone, whatever the writer threads do.
double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

std::string fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

SequenceSummary::Fraction fraction_of(const std::vector<double>& v) {
  SequenceSummary::Fraction f;
  if (v.empty()) return f;
  f.min = *std::min_element(v.begin(), v.end());
  f.max = *std::max_element(v.begin(), v.end());
  double sum = 0;
  for (double x : v) sum += x;
  f.mean = sum / v.size();
  return f;
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// The real frames of a background, each read once in a row (a still camera repeats one).
struct RealFrames {
  int index = -1;  // background frame held
  RgbdImage image;
  const RgbdImage& get(const Background& bg, int i) {
    if (bg.source_index(i) != index) image = bg.load(i), index = bg.source_index(i);
    return image;
  }
};

// Renders frame i (time t, camera T_wc) and, with a background, composites it into the real
// frame.
void make_frame(const World& world, Renderer& renderer, int i, double t, const SE3& T_wc,
                RealFrames& real_frames, RenderedFrame& frame) {
  const Scenario& s = world.scenario();
  if (s.sensor.motion_blur_samples > 1) {
    const SE3 T_start = world.camera_pose(t - s.sensor.exposure_s);
    renderer.render(world, t, T_wc, static_cast<uint64_t>(i), frame, &T_start);
  } else {
    renderer.render(world, t, T_wc, static_cast<uint64_t>(i), frame);
  }
  if (const Background* bg = world.background()) {
    const RgbdImage& real = real_frames.get(*bg, i);
    composite_over(real.color, real.depth_m, s.background.hole_fill_px, frame);
  }
}

// "tx ty tz qx qy qz qw" of a pose, full precision.
std::string pose_text(const SE3& T) {
  const std::string p = format_tum_pose(0.0, T);
  return p.substr(p.find(' ') + 1);
}

}  // namespace

std::string frame_timestamp_text(const Scenario& s, int i) {
  const long long t0_us = std::llround(s.t0 * 1e6);
  const long long us = t0_us + std::llround(i * 1e6 / s.fps);
  char buf[48];
  std::snprintf(buf, sizeof buf, "%lld.%06lld", us / 1000000, us % 1000000);
  return buf;
}

std::string SequenceSummary::to_json() const {
  std::ostringstream os;
  auto frac = [&](const Fraction& f) {
    return cat("{\"mean\": ", json_number(f.mean), ", \"min\": ", json_number(f.min),
               ", \"max\": ", json_number(f.max), "}");
  };
  os << "{\n"
     << "  \"scenario\": " << json_string(scenario) << ",\n"
     << "  \"frames\": " << frames << ",\n"
     << "  \"fps\": " << json_number(fps) << ",\n"
     << "  \"duration_s\": " << json_number(duration_s) << ",\n"
     << "  \"camera\": {\"path\": " << json_string(camera_path)
     << ", \"path_length_m\": " << json_number(camera_path_length_m)
     << ", \"max_rotation_deg\": " << json_number(camera_max_rotation_deg) << "},\n"
     << "  \"objects\": [";
  for (size_t i = 0; i < objects.size(); ++i) {
    const auto& o = objects[i];
    os << (i ? ",\n    " : "\n    ") << "{\"id\": " << o.id << ", \"kind\": " << json_string(o.kind)
       << ", \"class\": " << json_string(o.class_name)
       << ", \"mean_speed_mps\": " << json_number(o.mean_speed_mps)
       << ", \"max_speed_mps\": " << json_number(o.max_speed_mps)
       << ", \"visible_frame_fraction\": " << json_number(o.visible_frame_fraction)
       << ", \"mean_visible_pixels\": " << json_number(o.mean_visible_pixels) << "}";
  }
  os << (objects.empty() ? "],\n" : "\n  ],\n");
  if (!background.sequence.empty())
    os << "  \"background\": {\"sequence\": " << json_string(background.sequence)
       << ", \"first_index\": " << background.first_index
       << ", \"last_index\": " << background.last_index << ", \"T_bw\": \"" << background.T_bw
       << "\", \"camera_height_m\": " << json_number(background.camera_height_m)
       << ", \"up\": " << json_string(background.up)
       << ", \"floor\": " << json_string(background.floor) << "},\n";
  os << "  \"dynamic_pixel_fraction\": " << frac(dynamic_pixel_fraction) << ",\n"
     << "  \"person_pixel_fraction\": " << frac(person_pixel_fraction) << ",\n"
     << "  \"render_ms\": " << json_number(render_ms) << ",\n"
     << "  \"render_fps\": " << json_number(render_ms > 0 ? 1000.0 / render_ms : 0) << ",\n"
     << "  \"total_fps\": " << json_number(total_fps) << ",\n"
     << "  \"setup_ms\": " << json_number(setup_ms) << "\n"
     << "}\n";
  return os.str();
}

std::string SequenceSummary::to_text() const {
  std::ostringstream os;
  os << "sequence '" << scenario << "': " << frames << " frames at " << format_number(fps)
     << " fps, " << fixed(duration_s, 2) << " s\n"
     << "camera (" << camera_path << "): path " << fixed(camera_path_length_m, 3)
     << " m, max rotation " << fixed(camera_max_rotation_deg, 1) << " deg\n";
  if (!background.sequence.empty())
    os << "background " << background.sequence << ", frames " << background.first_index << ".."
       << background.last_index << "; up from " << background.up << ", floor "
       << fixed(background.camera_height_m, 2) << " m below the mean camera (" << background.floor
       << "); T_bw " << background.T_bw << "\n";
  for (const auto& o : objects)
    os << "object " << o.id << ": " << o.kind << " (" << o.class_name << "), mean speed "
       << fixed(o.mean_speed_mps, 3) << " m/s, max " << fixed(o.max_speed_mps, 3)
       << " m/s, visible in " << fixed(100 * o.visible_frame_fraction, 1) << " % of the frames ("
       << fixed(o.mean_visible_pixels, 0) << " pixels where visible)\n";
  os << "dynamic pixels: mean " << fixed(100 * dynamic_pixel_fraction.mean, 1) << " %, min "
     << fixed(100 * dynamic_pixel_fraction.min, 1) << " %, max "
     << fixed(100 * dynamic_pixel_fraction.max, 1) << " % (people: mean "
     << fixed(100 * person_pixel_fraction.mean, 1) << " %)\n"
     << "render " << fixed(render_ms, 2) << " ms/frame ("
     << fixed(render_ms > 0 ? 1000 / render_ms : 0, 1) << " frames/s), " << fixed(total_fps, 1)
     << " frames/s with file writes\n";
  return os.str();
}

SequenceSummary write_sequence(const Scenario& scenario_in, const std::string& out_dir,
                               const ProgressFn& progress) {
  Scenario scenario = scenario_in;
  scenario.validate();
  Stopwatch setup;
  const World world(scenario);
  const Scenario& s = world.scenario();
  Renderer renderer(world);
  const PerceptionSimulator perception(world);
  SequenceSummary sum;
  sum.setup_ms = setup.elapsed_ms();
  prepare_out_dir(out_dir);
  const Stopwatch frames_clock;  // frames/s counts from here: rendering, perception and files
  const fs::path out(out_dir);
  // Z_RLE: on these images as small as the default strategy and faster.
  const std::vector<int> png = {cv::IMWRITE_PNG_COMPRESSION, s.png_compression,
                                cv::IMWRITE_PNG_STRATEGY, cv::IMWRITE_PNG_STRATEGY_RLE};
  const int workers = static_cast<int>(std::clamp(std::thread::hardware_concurrency(), 1u, 8u));
  detail::AsyncImageWriter images(workers, 4 * static_cast<size_t>(workers) + 4);

  std::ostringstream rgb_txt, depth_txt, assoc_txt, gt_txt, boxes_txt, objects_txt, det_txt;
  const std::string list_header = cat("# synthetic sequence '", s.name, "' (make_sequence)\n");
  rgb_txt << "# color images\n" << list_header << "# timestamp filename\n";
  depth_txt << "# depth maps\n" << list_header << "# timestamp filename\n";
  assoc_txt << "# timestamp rgb timestamp depth\n";
  gt_txt << "# ground truth trajectory of the colour camera, T_wc\n"
         << list_header << "# timestamp tx ty tz qx qy qz qw\n";
  boxes_txt << "# timestamp id u0 v0 u1 v1 visible_pixels\n";
  objects_txt << "# timestamp id tx ty tz qx qy qz qw vx vy vz\n";
  det_txt << "# timestamp class confidence u0 v0 u1 v1\n";

  std::vector<bool> is_person(static_cast<size_t>(world.num_objects()) + 1, false);
  for (int id = 1; id <= world.num_objects(); ++id)
    is_person[id] = s.objects[id - 1].kind == "person" || s.objects[id - 1].kind == "cutout";
  std::vector<double> speed_sum(is_person.size(), 0), speed_max(is_person.size(), 0);
  std::vector<double> dyn, ppl;
  TimingStats render_ms;
  RenderedFrame frame;
  SE3 T_first, T_prev;
  const double pixels = static_cast<double>(s.camera.width) * s.camera.height;

  // With a background, every pose is written in its world frame (groundtruth.txt is its ground
  // truth); T_out maps the scenario's world there.
  const Background* bg = world.background();
  const SE3 T_out = bg ? bg->T_bw() : SE3();
  const Mat3 R_out = T_out.rotation_matrix();
  std::vector<int> visible_frames(is_person.size(), 0);
  std::vector<double> visible_px(is_person.size(), 0);
  RealFrames real_frames;
  for (int i = 0; i < s.frames; ++i) {
    const std::string ts = bg ? bg->stamp_text(i) : frame_timestamp_text(s, i);
    const double t = world.frame_time(i);
    const SE3 T_wc = world.camera_pose(t);
    frame = RenderedFrame();  // fresh images: the writer threads still hold the previous ones
    const double cpu0 = thread_cpu_ms();
    make_frame(world, renderer, i, t, T_wc, real_frames, frame);
    render_ms.add(thread_cpu_ms() - cpu0);

    const auto boxes = instance_boxes(frame.instances);
    const auto dets =
        perception.detect(boxes, s.camera.width, s.camera.height, static_cast<uint64_t>(i));
    const cv::Mat seg = perception.segment(frame.instances, boxes, static_cast<uint64_t>(i));

    images.submit((out / "rgb" / (ts + ".png")).string(), frame.color, png);
    images.submit((out / "depth" / (ts + ".png")).string(), frame.depth, png);
    images.submit((out / "gt" / "masks" / (ts + ".png")).string(), frame.instances, png);
    images.submit((out / "perception" / "segmentation" / (ts + ".png")).string(), seg, png);

    rgb_txt << ts << " rgb/" << ts << ".png\n";
    depth_txt << ts << " depth/" << ts << ".png\n";
    assoc_txt << ts << " rgb/" << ts << ".png " << ts << " depth/" << ts << ".png\n";
    gt_txt << ts << " " << pose_text(bg ? bg->T_bc(i) : T_wc) << "\n";
    double dyn_px = 0, ppl_px = 0;
    for (const auto& b : boxes) {
      boxes_txt << ts << " " << b.id << " " << b.u0 << " " << b.v0 << " " << b.u1 << " " << b.v1
                << " " << b.visible_pixels << "\n";
      dyn_px += b.visible_pixels;
      if (is_person[b.id]) ppl_px += b.visible_pixels;
      ++visible_frames[b.id];
      visible_px[b.id] += b.visible_pixels;
    }
    dyn.push_back(dyn_px / pixels);
    ppl.push_back(ppl_px / pixels);
    for (const auto& o : world.object_states(t)) {
      const SE3 T_o = T_out * o.T_wo;
      const auto& q = T_o.rotation();
      const auto& p = T_o.translation();
      const Vec3 vel = R_out * o.velocity_w;
      objects_txt << ts << " " << o.id;
      for (double v : {p.x(), p.y(), p.z(), q.x(), q.y(), q.z(), q.w(), vel.x(), vel.y(), vel.z()})
        objects_txt << " " << format_number(v);
      objects_txt << "\n";
      const double sp = o.velocity_w.norm();
      speed_sum[o.id] += sp;
      speed_max[o.id] = std::max(speed_max[o.id], sp);
    }
    for (const auto& d : dets)
      det_txt << ts << " " << d.class_name << " " << fixed(d.confidence, 4) << " " << d.u0 << " "
              << d.v0 << " " << d.u1 << " " << d.v1 << "\n";

    if (i == 0) T_first = T_wc;
    if (i > 0) sum.camera_path_length_m += (T_wc.translation() - T_prev.translation()).norm();
    sum.camera_max_rotation_deg =
        std::max(sum.camera_max_rotation_deg, (T_first.inverse() * T_wc).angle() * 180.0 / M_PI);
    T_prev = T_wc;
    if (progress) progress(i + 1, s.frames, frames_clock.elapsed_ms() / 1000.0);
  }

  images.finish();
  std::ostringstream inst, classes;
  inst << "# id class kind\n";
  for (int id = 1; id <= world.num_objects(); ++id)
    inst << id << " " << s.objects[id - 1].class_name << " " << s.objects[id - 1].kind << "\n";
  for (size_t k = 0; k < perception.classes().size(); ++k)
    classes << k << " " << perception.classes()[k] << "\n";

  write_text_atomically((out / "rgb.txt").string(), rgb_txt.str());
  write_text_atomically((out / "depth.txt").string(), depth_txt.str());
  write_text_atomically((out / "associations.txt").string(), assoc_txt.str());
  write_text_atomically((out / "groundtruth.txt").string(), gt_txt.str());
  write_text_atomically((out / "settings.yaml").string(), settings_yaml(s));
  write_text_atomically((out / "scenario.yaml").string(), scenario_to_yaml(s));
  write_text_atomically((out / "gt" / "instances.txt").string(), inst.str());
  write_text_atomically((out / "gt" / "boxes.txt").string(), boxes_txt.str());
  write_text_atomically((out / "gt" / "objects.txt").string(), objects_txt.str());
  write_text_atomically((out / "perception" / "classes.txt").string(), classes.str());
  write_text_atomically((out / "perception" / "detections.txt").string(), det_txt.str());

  sum.scenario = s.name;
  sum.frames = s.frames;
  sum.fps = s.fps;
  sum.duration_s = world.frame_time(s.frames - 1);
  sum.camera_path = s.camera_path.type;
  if (bg) {
    sum.camera_path = bg->source_index(0) == bg->source_index(s.frames - 1) && s.frames > 1
                          ? "background_still"
                          : "background";
    sum.background = {s.background.sequence, bg->source_index(0),   bg->source_index(s.frames - 1),
                      pose_text(bg->T_bw()), bg->camera_height_m(), bg->up_source(),
                      bg->floor_source()};
  }
  for (int id = 1; id <= world.num_objects(); ++id)
    sum.objects.push_back({id, s.objects[id - 1].kind, s.objects[id - 1].class_name,
                           speed_sum[id] / s.frames, speed_max[id],
                           static_cast<double>(visible_frames[id]) / s.frames,
                           visible_frames[id] ? visible_px[id] / visible_frames[id] : 0.0});
  sum.dynamic_pixel_fraction = fraction_of(dyn);
  sum.person_pixel_fraction = fraction_of(ppl);
  sum.render_ms = render_ms.mean();
  sum.total_fps = s.frames / (frames_clock.elapsed_ms() / 1000.0);
  write_text_atomically((out / "summary.json").string(), sum.to_json());
  return sum;
}

}  // namespace motionslam::sim
