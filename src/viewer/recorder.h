// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
// Writes a replay folder: the page (index.html, viewer.js, viewer.css, three/) and stream.js,
// the recorded updates one per line as base64 strings in a JavaScript array, so that the page
// replays them opened straight from the file system (a file:// page may load scripts but not
// fetch files) or served by `viewer --replay DIR`. Everything goes into DIR.tmp first; finish()
// renames it to DIR, so the folder is complete or absent.
#include <fstream>
#include <string>

namespace motionslam {
namespace viewer {

class Recorder {
 public:
  /// Starts DIR.tmp with the page from `page_dir` and three.js from `three_dir`. Throws Error.
  Recorder(const std::string& dir, const std::string& page_dir,
           const std::string& three_dir = "/usr/share/javascript/three");
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;
  /// Throws Error (naming stream.js and the reason, e.g. a full disk) when the write fails.
  void append(const std::string& update);
  /// Closes stream.js and moves the folder into place. Throws Error on an I/O failure.
  void finish();

 private:
  void put(const std::string& text);  ///< to stream.js; throws Error naming it on failure
  std::string dir_, tmp_, stream_path_;
  std::ofstream stream_;
  bool finished_ = false;
};

/// Standard base64 (RFC 4648, with padding).
std::string base64(const std::string& bytes);

}  // namespace viewer
}  // namespace motionslam
