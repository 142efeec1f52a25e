// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/core/atomic_file.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <opencv2/imgcodecs.hpp>

#include "motionslam/core/error.h"

namespace motionslam {
namespace fs = std::filesystem;

namespace {
std::string temp_name_for(const std::string& path) {
  static std::atomic<unsigned> counter{0};
  const fs::path p(path);
  const std::string stem = p.stem().string();
  const std::string ext = p.extension().string();
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  return (dir / cat(".", stem, ".tmp", ::getpid(), "_", counter.fetch_add(1), ext)).string();
}
}  // namespace

void write_atomically(const std::string& path,
                      const std::function<void(const std::string& tmp_path)>& write) {
  const std::string tmp = temp_name_for(path);
  try {
    write(tmp);
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    std::error_code ec;
    fs::remove(tmp, ec);
    throw Error::at(path, 0, cat("cannot write (rename from temporary file failed: ", reason, ")"));
  }
}

void write_text_atomically(const std::string& path, const std::string& content) {
  write_atomically(path, [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw Error::at(path, 0, cat("cannot open for writing: ", std::strerror(errno)));
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) throw Error::at(path, 0, "write failed (disk full?)");
  });
}

void write_image_atomically(const std::string& path, const cv::Mat& image,
                            const std::vector<int>& params) {
  write_atomically(path, [&](const std::string& tmp) {
    bool ok = false;
    try {
      ok = cv::imwrite(tmp, image, params);
    } catch (const cv::Exception& e) {
      throw Error::at(path, 0, cat("cannot write image: ", e.what()));
    }
    if (!ok) throw Error::at(path, 0, "cannot write image (unsupported format or folder missing)");
  });
}

}  // namespace motionslam
