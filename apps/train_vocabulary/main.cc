// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// train_vocabulary: trains an ORB vocabulary (hierarchical k-majority clustering of binary
// descriptors) over the images of one or more folders, for place recognition and loop closing.
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "motionslam/core/cli.h"
#include "motionslam/core/error.h"
#include "motionslam/core/settings.h"
#include "motionslam/feature/orb_extractor.h"
#include "motionslam/loop/vocabulary.h"

namespace {
using namespace motionslam;
namespace fs = std::filesystem;

const char* const kDescription =
    R"(Trains an ORB vocabulary for loop closing and relocalisation (Loop.Vocabulary) from the
images (.png, .jpg, .jpeg, .ppm, .bmp) found below each FOLDER (recursively, in name order).
Every STEP-th image is read as grey, ORB features are extracted with the settings' ORB
options (ORBextractor.*), and the descriptors are clustered into a tree of BRANCHING children
over DEPTH levels (k-majority, k-means++ seeding); word weights are the images' idf.
Depth images (16-bit) are skipped. The output is written atomically.)";

bool is_image(const fs::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e == ".png" || e == ".jpg" || e == ".jpeg" || e == ".ppm" || e == ".bmp";
}

int run(int argc, char** argv) {
  ArgParser args("train_vocabulary", "train_vocabulary [options] --out FILE FOLDER...",
                 kDescription);
  args.option("out", "FILE", "vocabulary file to write (required)");
  args.option("settings", "FILE", "settings for the ORB options (default: ORB defaults)");
  args.option("branching", "K", "children per node [2, 64]", "10");
  args.option("depth", "L", "levels [1, 8]", "4");
  args.option("step", "N", "use every N-th image", "1");
  args.option("max-images", "N", "stop after N images (0: all)", "0");
  args.option("seed", "S", "seed of the clustering", "0");
  args.positionals(1000);
  if (!args.parse(argc, argv)) return 0;
  const std::string out = args.require("out");
  if (args.positional().empty()) throw UsageError("give at least one image FOLDER");
  VocabularyTrainOptions vo;
  vo.branching = static_cast<int>(args.get_int("branching", 2, 64));
  vo.depth = static_cast<int>(args.get_int("depth", 1, 8));
  vo.seed = static_cast<uint64_t>(args.get_int("seed", 0));
  const long long step = args.get_int("step", 1);
  const long long max_images = args.get_int("max-images", 0);
  const Settings s = args.has("settings") ? Settings::load(args.get("settings")) : Settings();
  const OrbExtractor orb(OrbOptions::from_settings(s));

  std::vector<fs::path> files;
  for (const std::string& dir : args.positional()) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) throw Error(cat(dir, ": not a folder"));
    for (const auto& e : fs::recursive_directory_iterator(dir))
      if (e.is_regular_file() && is_image(e.path())) files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  std::vector<cv::Mat> descriptors;
  size_t n_desc = 0;
  for (size_t i = 0; i < files.size(); i += static_cast<size_t>(step)) {
    const cv::Mat img = cv::imread(files[i].string(), cv::IMREAD_UNCHANGED);
    if (img.empty() || img.depth() != CV_8U) continue;  // unreadable, or a depth image
    const cv::Mat gray =
        img.channels() == 1 ? img : cv::imread(files[i].string(), cv::IMREAD_GRAYSCALE);
    OrbFeatures f = orb.extract(gray);
    if (f.descriptors.rows == 0) continue;
    n_desc += static_cast<size_t>(f.descriptors.rows);
    descriptors.push_back(f.descriptors);
    if (max_images > 0 && static_cast<long long>(descriptors.size()) >= max_images) break;
  }
  if (descriptors.empty()) throw Error("no usable images (8-bit colour or grey) were found");
  std::cout << "train_vocabulary: " << descriptors.size() << " images, " << n_desc
            << " descriptors, branching " << vo.branching << ", depth " << vo.depth << "\n";
  const Vocabulary v = Vocabulary::train(descriptors, vo);
  v.save(out);
  std::cout << "train_vocabulary: " << v.n_words() << " words written to " << out << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return motionslam::run_main(
      "train_vocabulary", [&] { return run(argc, argv); }, 2);
}
