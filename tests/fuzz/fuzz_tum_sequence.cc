// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// TUM sequence lists: the input is rgb.txt, depth.txt, groundtruth.txt and associations.txt
// (parts joined by "\n---\n"; absent parts are absent files). Opening the folder parses and
// associates them; every failure must be a motionslam::Error.
#include <filesystem>

#include "fuzz_support.h"
#include "motionslam/core/error.h"
#include "motionslam/io/tum_sequence.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace motionslam;
  namespace fs = std::filesystem;
  const std::string dir = fuzz::scratch() + "/seq";
  std::error_code ec;
  fs::remove_all(dir, ec);
  fs::create_directories(dir);
  static const char* kNames[] = {"rgb.txt", "depth.txt", "groundtruth.txt", "associations.txt"};
  const std::vector<std::string> parts = fuzz::split(data, size, 4);
  for (size_t i = 0; i < parts.size(); ++i)
    fuzz::write(std::string("seq/") + kNames[i], reinterpret_cast<const uint8_t*>(parts[i].data()),
                parts[i].size());
  try {
    const TumSequence seq = TumSequence::open(dir);
    for (size_t i = 0; i < seq.size(); ++i) (void)seq.entry(i);
  } catch (const Error&) {
  }
  try {
    (void)read_image_list(dir + "/rgb.txt");
  } catch (const Error&) {
  }
  return 0;
}
