// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// place_eval: the two place-recognition indexes of the keyframe database (Loop.Database bow and
// lsh) on the same frames of one sequence: database keyframes from one frame range, queries from
// another; every query's raw scores (no covisibility groups: the frames are not a map) go to a
// CSV that scripts/loop_bench.py retrieval scores against the ground-truth view overlap.
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "motionslam/core/cli.h"
#include "motionslam/core/error.h"
#include "motionslam/core/settings.h"
#include "motionslam/core/text.h"
#include "motionslam/core/timing.h"
#include "motionslam/feature/orb_extractor.h"
#include "motionslam/io/tum_sequence.h"
#include "motionslam/loop/keyframe_database.h"
#include "motionslam/loop/vocabulary.h"
#include "motionslam/map/map.h"

namespace {
using namespace motionslam;

const char* const kDescription =
    R"(Compares the keyframe database's two indexes (bow: the vocabulary's inverted index; lsh:
FLANN LSH over the keyframes' descriptors with descriptor voting) on one sequence. Frames
FIRST:LAST:STEP of --db become database keyframes (ORB with the settings' options, every
keypoint static), frames of --queries are queried. The CSV (--out) has one row per query and
index for each of its TOP best database frames: index,query,rank,frame,score; the summary
gives each index's total time to add the keyframes and to answer the queries (a ratio is
meaningful within one run only).)";

struct Range {
  long long first = 0, last = 0, step = 1;
};

Range parse_range(const std::string& s, const char* what) {
  Range r;
  char c1 = 0, c2 = 0;
  std::istringstream in(s);
  if (!(in >> r.first >> c1 >> r.last >> c2 >> r.step) || c1 != ':' || c2 != ':' || r.step < 1 ||
      r.first < 0 || r.last < r.first)
    throw UsageError(cat("--", what, " must be FIRST:LAST:STEP (0 <= FIRST <= LAST, STEP >= 1)"));
  return r;
}

int run(int argc, char** argv) {
  ArgParser args("place_eval", "place_eval [options] --sequence DIR --out FILE", kDescription);
  args.option("settings", "FILE",
              "settings (camera, ORB, Loop.Vocabulary); default DIR/settings.yaml");
  args.option("sequence", "DIR", "TUM-format sequence folder (required)");
  args.option("vocabulary", "FILE", "vocabulary file", "config/orb_vocabulary.msv");
  args.option("db", "FIRST:LAST:STEP", "database frames", "0:299:10");
  args.option("queries", "FIRST:LAST:STEP", "query frames", "0:299:10");
  args.option("top", "N", "best database frames written per query", "10");
  args.option("lsh-probes", "LIST", "multi-probe levels of the lsh indexes compared (e.g. 0,2)",
              "0");
  args.option("out", "FILE", "CSV to write (required)");
  if (!args.parse(argc, argv)) return 0;
  const std::string dir = args.require("sequence");
  const std::string out_path = args.require("out");
  const Settings s =
      Settings::load(args.has("settings") ? args.get("settings") : dir + "/settings.yaml");
  const std::string voc_path = args.get("vocabulary");
  const Range db_r = parse_range(args.get("db"), "db"),
              q_r = parse_range(args.get("queries"), "queries");
  const long long top = args.get_int("top", 1);

  TumSequenceOptions so;
  so.depth_factor = s.get_real("DepthMapFactor");
  so.expected_width = s.get_int("Camera.width");
  so.expected_height = s.get_int("Camera.height");
  const TumSequence seq = TumSequence::open(dir, so);
  if (db_r.last >= static_cast<long long>(seq.size()) ||
      q_r.last >= static_cast<long long>(seq.size()))
    throw UsageError(cat("the sequence has ", seq.size(), " frames"));
  const Vocabulary voc = Vocabulary::load(voc_path);
  const PinholeRgbd cam = PinholeRgbd::from_settings(s);
  const OrbExtractor orb(OrbOptions::from_settings(s));
  Map map;

  std::vector<KeyFramePtr> kfs;
  for (long long i = db_r.first; i <= db_r.last; i += db_r.step) {
    Frame f(seq.load(static_cast<size_t>(i)), cam, orb, static_cast<uint64_t>(i));
    f.set_pose(SE3());  // retrieval uses no pose
    kfs.push_back(std::make_shared<KeyFrame>(f, map.new_keyframe_id()));
  }
  std::vector<std::unique_ptr<Frame>> queries;
  for (long long i = q_r.first; i <= q_r.last; i += q_r.step)
    queries.push_back(std::make_unique<Frame>(seq.load(static_cast<size_t>(i)), cam, orb,
                                              static_cast<uint64_t>(i)));

  std::ofstream out(out_path);
  if (!out) throw Error(cat(out_path, ": cannot write"));
  out << "index,query,rank,frame,score\n";
  std::vector<std::pair<PlaceIndex, int>> indexes = {{PlaceIndex::Bow, 0}};
  {
    std::istringstream probes(args.get("lsh-probes"));
    for (std::string p; std::getline(probes, p, ',');) {
      double v = 0;
      if (!parse_number(p, v) || v < 0 || v > 3 || v != static_cast<int>(v))
        throw UsageError("--lsh-probes: a comma-separated list of levels 0..3");
      indexes.push_back({PlaceIndex::Lsh, static_cast<int>(v)});
    }
  }
  for (const auto& [kind, probe] : indexes) {
    LshParams lp;
    lp.probe_level = probe;
    KeyFrameDatabase db(voc, kind, lp);
    const std::string name = kind == PlaceIndex::Bow ? std::string("bow") : cat("lsh-p", probe);
    Stopwatch add;
    for (const auto& kf : kfs)
      db.add(kf, kind == PlaceIndex::Bow ? keyframe_bow(voc, *kf) : BowVector{});
    const double add_ms = add.elapsed_ms();
    Stopwatch query;
    for (const auto& f : queries) {
      BowVector bow;
      if (kind == PlaceIndex::Bow) bow = voc.transform(f->descriptors(), &f->is_static());
      const auto sc = db.scores(PlaceQuery{&f->descriptors(), &f->is_static(), &bow});
      for (size_t r = 0; r < sc.size() && static_cast<long long>(r) < top; ++r)
        out << name << ',' << f->id() << ',' << r + 1 << ',' << sc[r].first->frame_id() << ','
            << format_number(sc[r].second) << '\n';
    }
    const double query_ms = query.elapsed_ms();
    std::cout << "place_eval: " << name << ": " << kfs.size() << " keyframes added in "
              << format_number(add_ms) << " ms, " << queries.size() << " queries in "
              << format_number(query_ms) << " ms (vectors included)\n";
  }
  if (!out) throw Error(cat(out_path, ": write failed"));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return motionslam::run_main(
      "place_eval", [&] { return run(argc, argv); }, 2);
}
