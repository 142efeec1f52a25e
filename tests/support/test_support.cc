// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "test_support.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>

#include "motionslam/core/error.h"

namespace motionslam::testing {
namespace fs = std::filesystem;

namespace {
std::string env_or(const char* name, const std::string& fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::string(v) : fallback;
}
}  // namespace

std::string source_dir() {
  return env_or("MOTIONSLAM_SOURCE_DIR", MOTIONSLAM_TEST_SOURCE_DIR);
}
std::string binary_dir() {
  return env_or("MOTIONSLAM_BINARY_DIR", MOTIONSLAM_TEST_BINARY_DIR);
}

std::string shared_dir() {
  const std::string dir = env_or("MOTIONSLAM_SHARED_DIR", MOTIONSLAM_TEST_SHARED_DIR);
  return fs::is_directory(dir + "/data") ? dir : std::string();
}

std::string scratch_dir(const std::string& name) {
  const fs::path p = fs::path(binary_dir()) / "test_scratch" / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write_file(const std::string& path, const std::string& content) {
  const fs::path p(path);
  if (p.has_parent_path()) fs::create_directories(p.parent_path());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << content;
  if (!out) throw std::runtime_error("cannot write " + path);
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

std::string unshare_net_cmd() {
  return getuid() == 0 ? "unshare -n" : "unshare -rn";
}

double last_number_after(const std::string& text, const std::string& before, double none) {
  const std::regex re(before + "(-?[0-9.]+)");
  std::string last;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), re); it != std::sregex_iterator();
       ++it)
    last = (*it)[it->size() - 1];
  return last.empty() ? none : std::atof(last.c_str());
}

bool in_ci() {
  const char* ci = std::getenv("CI");
  return ci && (std::string(ci) == "true" || std::string(ci) == "1");
}

std::vector<uint8_t> png_header_only(uint32_t w, uint32_t h, uint8_t bits, uint8_t type) {
  std::vector<uint8_t> b = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A,
                            0,    0,   0,   13,  'I',  'H',  'D',  'R'};
  for (uint32_t v : {w, h})
    for (int s = 24; s >= 0; s -= 8) b.push_back(uint8_t(v >> s));
  b.push_back(bits);
  b.push_back(type);
  b.insert(b.end(), 7, 0);  // compression, filter, interlace; CRC
  return b;
}

std::vector<uint8_t> jpeg_header_only(int w, int h, int components) {
  std::vector<uint8_t> b = {0xFF,       0xD8,
                            0xFF,       0xC0,
                            0,          uint8_t(8 + 3 * components),
                            8,          uint8_t(h >> 8),
                            uint8_t(h), uint8_t(w >> 8),
                            uint8_t(w), uint8_t(components)};
  for (int c = 1; c <= components; ++c) b.insert(b.end(), {uint8_t(c), 0x11, 0});
  b.insert(b.end(), {0xFF, 0xD9});
  return b;
}

}  // namespace motionslam::testing
