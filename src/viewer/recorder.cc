// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "recorder.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "motionslam/core/atomic_file.h"
#include "motionslam/core/error.h"
#include "motionslam/core/text.h"

namespace motionslam {
namespace viewer {
namespace fs = std::filesystem;

std::string base64(const std::string& bytes) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  size_t i = 0;
  const auto* b = reinterpret_cast<const unsigned char*>(bytes.data());
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (b[i] << 16) | (b[i + 1] << 8) | b[i + 2];
    out += k[v >> 18];
    out += k[(v >> 12) & 63];
    out += k[(v >> 6) & 63];
    out += k[v & 63];
  }
  if (i + 1 == bytes.size()) {
    const unsigned v = b[i] << 16;
    out += k[v >> 18];
    out += k[(v >> 12) & 63];
    out += "==";
  } else if (i + 2 == bytes.size()) {
    const unsigned v = (b[i] << 16) | (b[i + 1] << 8);
    out += k[v >> 18];
    out += k[(v >> 12) & 63];
    out += k[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

Recorder::Recorder(const std::string& dir, const std::string& page_dir,
                   const std::string& three_dir)
    : dir_(dir), tmp_(dir + ".tmp") {
  std::error_code ec;
  fs::remove_all(tmp_, ec);
  try {
    fs::create_directories(fs::path(tmp_) / "three", ec);
    if (ec) throw Error(cat("viewer recording: cannot create ", tmp_, ": ", ec.message()));
    // Copied through write_text_atomically: a full disk is reported as such, naming the file.
    auto copy = [&](const fs::path& from, const fs::path& to) {
      std::ifstream in(from, std::ios::binary);
      std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      if (!in.good() && !in.eof())
        throw Error(cat("viewer recording: cannot read ", from.string()));
      write_text_atomically((fs::path(tmp_) / to).string(), bytes);
    };
    for (const char* f : {"index.html", "viewer.js", "viewer.css"}) copy(fs::path(page_dir) / f, f);
    copy(fs::path(three_dir) / "build/three.min.js", "three/three.min.js");
    copy(fs::path(three_dir) / "examples/js/controls/OrbitControls.js", "three/OrbitControls.js");
    stream_path_ = (fs::path(tmp_) / "stream.js").string();
    stream_.open(stream_path_, std::ios::binary);
    if (!stream_)
      throw Error::at(stream_path_, 0, cat("cannot open for writing: ", std::strerror(errno)));
    put("// motionslam viewer replay: one update per line, base64 (docs/viewer/README.md)\n"
        "window.MSV_REPLAY = [\n");
  } catch (...) {
    stream_.close();
    fs::remove_all(tmp_, ec);  // nothing half-written is left behind
    throw;
  }
}

void Recorder::put(const std::string& text) {
  errno = 0;
  stream_ << text;
  stream_.flush();
  if (!stream_)
    throw Error::at(stream_path_, 0,
                    cat("write failed: ", errno ? std::strerror(errno) : "I/O error",
                        errno == ENOSPC || errno == 0 ? " (disk full?)" : ""));
}

Recorder::~Recorder() {
  if (finished_) return;
  stream_.close();
  std::error_code ec;
  fs::remove_all(tmp_, ec);  // an unfinished recording leaves nothing behind
}

void Recorder::append(const std::string& update) {
  put('"' + base64(update) + "\",\n");
}

void Recorder::finish() {
  if (finished_) return;
  put("];\n");
  stream_.close();
  if (!stream_)
    throw Error::at(stream_path_, 0, cat("write failed on close: ", std::strerror(errno)));
  std::error_code ec;
  fs::remove_all(dir_, ec);
  fs::rename(tmp_, dir_, ec);
  if (ec)
    throw Error(cat("viewer recording: cannot rename ", tmp_, " to ", dir_, ": ", ec.message()));
  finished_ = true;
}

}  // namespace viewer
}  // namespace motionslam
