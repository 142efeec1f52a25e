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

namespace {
void write_bytes_atomically(const std::string& path, const char* data, size_t size) {
  write_atomically(path, [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw Error::at(path, 0, cat("cannot open for writing: ", std::strerror(errno)));
    errno = 0;
    out.write(data, static_cast<std::streamsize>(size));
    out.flush();
    if (!out)
      throw Error::at(path, 0,
                      cat("write failed: ", errno ? std::strerror(errno) : "I/O error",
                          errno == ENOSPC || errno == 0 ? " (disk full?)" : ""));
    out.close();
    if (!out) throw Error::at(path, 0, cat("write failed on close: ", std::strerror(errno)));
  });
}
}  // namespace

void write_text_atomically(const std::string& path, const std::string& content) {
  write_bytes_atomically(path, content.data(), content.size());
}

void write_image_atomically(const std::string& path, const cv::Mat& image,
                            const std::vector<int>& params) {
  // Encoded in memory, then written as bytes: a full disk or a missing folder is reported as
  // such, not as an encoding failure (cv::imwrite says only false).
  const std::string ext = std::filesystem::path(path).extension().string();
  std::vector<uchar> bytes;
  bool ok = false;
  try {
    ok = cv::imencode(ext, image, bytes, params);
  } catch (const cv::Exception& e) {
    throw Error::at(path, 0, cat("cannot encode image: ", e.what()));
  }
  if (!ok) throw Error::at(path, 0, cat("cannot encode the image as '", ext, "'"));
  write_bytes_atomically(path, reinterpret_cast<const char*>(bytes.data()), bytes.size());
}

}  // namespace motionslam
