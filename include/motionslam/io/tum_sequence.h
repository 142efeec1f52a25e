// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// A TUM RGB-D sequence on disk: rgb.txt and depth.txt ("timestamp path", '#' comments), an
/// optional associations file in the ORB-SLAM form ("t_rgb rgb/x.png t_depth depth/y.png"), and
/// an optional groundtruth.txt (TUM trajectory, T_wc). Colour may be any format OpenCV reads;
/// depth must be a single-channel uint16 image in DepthMapFactor units per metre, 0 = no reading.
///
/// Every problem is an Error naming the file (and line): missing list or image files, bad lines,
/// unsorted or duplicate timestamps, unreadable or corrupt images, 8-bit depth, colour/depth size
/// mismatch, an image size other than the expected one.

#include <string>
#include <vector>

#include "motionslam/core/rgbd_image.h"
#include "motionslam/io/trajectory.h"

namespace motionslam {

struct TumSequenceOptions {
  /// "" (default): use DIR/associations.txt when it exists, else associate rgb.txt and
  /// depth.txt by timestamp; "none": always associate by timestamp; otherwise the path of an
  /// associations file (relative to the current folder, or to the sequence folder DIR when not
  /// found there).
  std::string associations;
  /// Colour and depth are associated one-to-one by nearest timestamp when closer than this (s),
  /// greedily by smallest difference, as the TUM tools' associate.py does.
  double max_time_diff = 0.02;
  /// Raw depth units per metre (TUM 5000, 7-Scenes 1000).
  double depth_factor = 5000.0;
  /// Expected image size (e.g. Camera.width/height); 0 accepts any size.
  int expected_width = 0;
  int expected_height = 0;
  /// Check at open() that every listed image file exists (cheap: a stat per file).
  bool check_files_exist = true;

  /// Throws Error for a non-positive factor or time difference, or a negative size.
  void validate() const;
};

/// One associated colour/depth pair.
struct SequenceEntry {
  double t_rgb = 0.0;      ///< seconds
  double t_depth = 0.0;    ///< seconds
  std::string rgb_path;    ///< full path
  std::string depth_path;  ///< full path
  std::string list_file;   ///< file the entry came from (associations.txt or rgb.txt)
  int line = 0;            ///< its line there
};

class TumSequence {
 public:
  /// Reads the lists of a sequence folder. Throws Error (file and line) on any problem.
  static TumSequence open(const std::string& dir, const TumSequenceOptions& opt = {});

  const std::string& dir() const { return dir_; }
  size_t size() const { return entries_.size(); }
  const SequenceEntry& entry(size_t i) const { return entries_.at(i); }
  const std::vector<SequenceEntry>& entries() const { return entries_; }
  /// Loads frame i: colour BGR 8UC3, depth in metres (CV_32F). Throws Error naming the file.
  RgbdImage load(size_t i) const;

  bool has_groundtruth() const { return !groundtruth_.empty(); }
  /// The ground truth (empty when the folder has no groundtruth.txt).
  const Trajectory& groundtruth() const { return groundtruth_; }
  /// How colour and depth were paired: the associations file used, or "timestamps".
  const std::string& association_source() const { return association_source_; }

 private:
  std::string dir_;
  TumSequenceOptions opt_;
  std::vector<SequenceEntry> entries_;
  Trajectory groundtruth_;
  std::string association_source_;
};

/// A "timestamp path" list (rgb.txt / depth.txt). Throws Error on a bad line or an unsorted or
/// duplicate timestamp. Paths are returned as written (relative to the list's folder).
struct ImageList {
  std::vector<double> stamps;
  std::vector<std::string> paths;
  std::vector<int> lines;
};
ImageList read_image_list(const std::string& path);

/// One-to-one association of two sorted timestamp lists, as associate.py of the TUM tools:
/// candidate pairs with |a - b| < max_diff, taken greedily by increasing difference; the result
/// is sorted by a. Returns index pairs (into a, into b).
std::vector<std::pair<size_t, size_t>> associate_unique(const std::vector<double>& a,
                                                        const std::vector<double>& b,
                                                        double max_diff);

/// Reads a depth image file: uint16 single channel, converted to metres with `depth_factor`;
/// the raw value 65535 (a sensor's "no reading") becomes 0.
/// Throws Error naming the file for a missing/corrupt file or a wrong type (e.g. 8-bit).
cv::Mat read_depth_image(const std::string& path, double depth_factor);
/// Reads a colour image file (any format OpenCV reads) as BGR 8UC3. Throws Error naming the file.
cv::Mat read_color_image(const std::string& path);

}  // namespace motionslam
