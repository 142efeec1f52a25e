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

}  // namespace motionslam::testing
