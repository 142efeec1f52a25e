// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/io/tum_sequence.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <tuple>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "motionslam/core/error.h"
#include "motionslam/core/image_file.h"
#include "motionslam/core/text.h"
#include "text_lines.h"

namespace motionslam {
namespace fs = std::filesystem;

void TumSequenceOptions::validate() const {
  if (!(max_time_diff > 0 && std::isfinite(max_time_diff)))
    throw Error(cat("sequence max_time_diff must be > 0 s, got ", max_time_diff));
  if (!(depth_factor > 0 && std::isfinite(depth_factor)))
    throw Error(cat("DepthMapFactor must be > 0, got ", depth_factor));
  if (expected_width < 0 || expected_height < 0)
    throw Error("expected image size must be >= 0 (0 = any)");
}

namespace {

double stamp_field(const std::string& file, const io_detail::TextLine& l, size_t i) {
  double t = 0;
  if (!parse_number(l.fields[i], t))
    throw Error::at(file, l.number, cat("'", l.fields[i], "' is not a timestamp"));
  return t;
}

void check_increasing(const std::string& file, double prev, int prev_line, double t, int line) {
  if (t == prev)
    throw Error::at(
        file, line,
        cat("duplicate timestamp ", format_number(t), " (also on line ", prev_line, ")"));
  if (t < prev)
    throw Error::at(file, line,
                    cat("timestamp ", format_number(t), " is earlier than the one on line ",
                        prev_line, " (timestamps must increase)"));
}

std::string resolve(const std::string& dir, const std::string& rel) {
  const fs::path p(rel);
  return p.is_absolute() ? rel : (fs::path(dir) / p).lexically_normal().string();
}

void require_file(const std::string& list, int line, const std::string& path) {
  if (!fs::is_regular_file(path))
    throw Error::at(list, line, cat("image file ", path, " does not exist"));
}

}  // namespace

ImageList read_image_list(const std::string& path) {
  ImageList list;
  for (const auto& l : io_detail::read_text_lines(path)) {
    if (l.fields.size() != 2)
      throw Error::at(path, l.number,
                      cat("expected 'timestamp filename', found ", l.fields.size(), " fields"));
    const double t = stamp_field(path, l, 0);
    if (!list.stamps.empty())
      check_increasing(path, list.stamps.back(), list.lines.back(), t, l.number);
    list.stamps.push_back(t);
    list.paths.push_back(l.fields[1]);
    list.lines.push_back(l.number);
  }
  if (list.stamps.empty()) throw Error::at(path, 0, "lists no images");
  return list;
}

std::vector<std::pair<size_t, size_t>> associate_unique(const std::vector<double>& a,
                                                        const std::vector<double>& b,
                                                        double max_diff) {
  // Candidate pairs within max_diff: both lists are sorted, so a sliding window over b suffices.
  std::vector<std::tuple<double, size_t, size_t>> candidates;
  size_t lo = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    while (lo < b.size() && b[lo] <= a[i] - max_diff) ++lo;
    for (size_t j = lo; j < b.size() && b[j] < a[i] + max_diff; ++j) {
      const double d = std::abs(a[i] - b[j]);
      if (d < max_diff) candidates.emplace_back(d, i, j);
    }
  }
  std::sort(candidates.begin(), candidates.end());
  std::vector<char> used_a(a.size(), 0), used_b(b.size(), 0);
  std::vector<std::pair<size_t, size_t>> pairs;
  for (const auto& [d, i, j] : candidates) {
    if (used_a[i] || used_b[j]) continue;
    used_a[i] = used_b[j] = 1;
    pairs.emplace_back(i, j);
  }
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

cv::Mat read_color_image(const std::string& path) {
  cv::Mat img = read_image_file(path, cv::IMREAD_UNCHANGED, "colour image");
  if (img.depth() == CV_16U) img.convertTo(img, CV_8U, 1.0 / 257.0);
  if (img.depth() != CV_8U)
    throw Error::at(path, 0, "colour image must have 8 (or 16) bits per channel");
  if (img.channels() == 1) {
    cv::cvtColor(img, img, cv::COLOR_GRAY2BGR);
  } else if (img.channels() == 4) {
    cv::cvtColor(img, img, cv::COLOR_BGRA2BGR);
  } else if (img.channels() != 3) {
    throw Error::at(path, 0, cat("colour image has ", img.channels(), " channels"));
  }
  return img;
}

cv::Mat read_depth_image(const std::string& path, double depth_factor) {
  cv::Mat raw = read_image_file(path, cv::IMREAD_ANYDEPTH | cv::IMREAD_ANYCOLOR, "depth image");
  if (raw.channels() != 1)
    throw Error::at(
        path, 0,
        cat("depth image has ", raw.channels(), " channels; expected a single-channel 16-bit PNG"));
  if (raw.depth() == CV_8U)
    throw Error::at(path, 0,
                    "depth image is 8-bit; expected 16-bit (uint16, DepthMapFactor units per "
                    "metre). Was it saved through an 8-bit viewer?");
  if (raw.depth() != CV_16U)
    throw Error::at(path, 0, "depth image must be 16-bit unsigned (uint16)");
  cv::Mat depth_m;
  raw.convertTo(depth_m, CV_32F, 1.0 / depth_factor);
  // 65535 is a sensor's "no reading" (raw 7-Scenes, some Kinect drivers), never a depth.
  depth_m.setTo(0.0f, raw == 65535);
  return depth_m;
}

TumSequence TumSequence::open(const std::string& dir, const TumSequenceOptions& opt) {
  opt.validate();
  if (!fs::is_directory(dir)) throw Error::at(dir, 0, "sequence folder does not exist");
  TumSequence seq;
  seq.dir_ = dir;
  seq.opt_ = opt;

  std::string assoc;
  if (opt.associations.empty()) {
    if (fs::is_regular_file(fs::path(dir) / "associations.txt"))
      assoc = (fs::path(dir) / "associations.txt").string();
  } else if (opt.associations != "none") {
    assoc =
        fs::is_regular_file(opt.associations) ? opt.associations : resolve(dir, opt.associations);
    if (!fs::is_regular_file(assoc))
      throw Error::at(opt.associations, 0, "associations file does not exist");
  }

  if (!assoc.empty()) {
    seq.association_source_ = assoc;
    for (const auto& l : io_detail::read_text_lines(assoc)) {
      if (l.fields.size() != 4)
        throw Error::at(assoc, l.number,
                        cat("expected 't_rgb rgb_file t_depth depth_file', found ", l.fields.size(),
                            " fields"));
      SequenceEntry e;
      e.t_rgb = stamp_field(assoc, l, 0);
      e.t_depth = stamp_field(assoc, l, 2);
      e.rgb_path = resolve(dir, l.fields[1]);
      e.depth_path = resolve(dir, l.fields[3]);
      e.list_file = assoc;
      e.line = l.number;
      if (!seq.entries_.empty())
        check_increasing(assoc, seq.entries_.back().t_rgb, seq.entries_.back().line, e.t_rgb,
                         l.number);
      seq.entries_.push_back(e);
    }
    if (seq.entries_.empty()) throw Error::at(assoc, 0, "lists no frames");
  } else {
    const std::string rgb_list = (fs::path(dir) / "rgb.txt").string();
    const std::string depth_list = (fs::path(dir) / "depth.txt").string();
    const ImageList rgb = read_image_list(rgb_list);
    const ImageList depth = read_image_list(depth_list);
    seq.association_source_ = "timestamps";
    for (const auto& [i, j] : associate_unique(rgb.stamps, depth.stamps, opt.max_time_diff)) {
      SequenceEntry e;
      e.t_rgb = rgb.stamps[i];
      e.t_depth = depth.stamps[j];
      e.rgb_path = resolve(dir, rgb.paths[i]);
      e.depth_path = resolve(dir, depth.paths[j]);
      e.list_file = rgb_list;
      e.line = rgb.lines[i];
      seq.entries_.push_back(e);
    }
    if (seq.entries_.empty())
      throw Error::at(
          rgb_list, 0,
          cat("no colour image has a depth image within ", opt.max_time_diff, " s (depth.txt)"));
  }
  if (opt.check_files_exist) {
    for (const auto& e : seq.entries_) {
      require_file(e.list_file, e.line, e.rgb_path);
      require_file(e.list_file, e.line, e.depth_path);
    }
  }
  const fs::path gt = fs::path(dir) / "groundtruth.txt";
  if (fs::is_regular_file(gt)) seq.groundtruth_ = read_tum_trajectory(gt.string());
  return seq;
}

RgbdImage TumSequence::load(size_t i) const {
  if (i >= entries_.size())
    throw Error(cat("frame ", i, " is beyond the sequence (", size(), " frames)"));
  const SequenceEntry& e = entries_[i];
  RgbdImage img;
  img.timestamp = e.t_rgb;
  img.color = read_color_image(e.rgb_path);
  img.depth_m = read_depth_image(e.depth_path, opt_.depth_factor);
  if (img.color.size() != img.depth_m.size())
    throw Error::at(
        e.depth_path, 0,
        cat("depth image is ", img.depth_m.cols, "x", img.depth_m.rows, " but its colour image ",
            e.rgb_path, " is ", img.color.cols, "x", img.color.rows));
  if (opt_.expected_width > 0 &&
      (img.color.cols != opt_.expected_width || img.color.rows != opt_.expected_height))
    throw Error::at(
        e.rgb_path, 0,
        cat("image is ", img.color.cols, "x", img.color.rows, " but the settings say ",
            opt_.expected_width, "x", opt_.expected_height, " (Camera.width/Camera.height)"));
  return img;
}

}  // namespace motionslam
