// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// The filters by Filters.Type, the chain, and the options.
#include "motionslam/filter/keypoint_filter.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "filter_detail.h"
#include "motionslam/core/error.h"
#include "motionslam/core/stats.h"
#include "motionslam/core/text.h"

namespace motionslam {
using filter_detail::pixel_of;

const char* to_string(FilterId id) {
  switch (id) {
    case FilterId::None:
      return "none";
    case FilterId::Semantic:
      return "semantic";
    case FilterId::Bbox:
      return "bbox";
    case FilterId::BboxReduction:
      return "bbox_reduction";
    case FilterId::FlowMedian:
      return "flow_median";
    case FilterId::FlowRigid:
      return "flow_rigid";
    case FilterId::Epipolar:
      return "epipolar";
    case FilterId::ObjectVote:
      return "object_vote";
    case FilterId::Oracle:
      return "oracle";
  }
  return "?";
}

FilterOptions FilterOptions::from_settings(const Settings& s) {
  FilterOptions o;
  o.types = s.get_strings("Filters.Type");
  o.bbox_threshold_px = s.get_int("Filters.BboxReduction.ThresholdPx");
  o.flow_median_delta_px = s.get_real("Filters.FlowMedian.DeltaPx");
  o.rigid_threshold_px = s.get_real("Filters.FlowRigid.ThresholdPx");
  o.rigid_depth_sigmas = s.get_real("Filters.FlowRigid.DepthSigmas");
  o.rigid_depth_noise = s.get_real("Filters.FlowRigid.DepthNoise");
  o.rigid_refine = s.get_bool("Filters.FlowRigid.Refine");
  o.rigid_relative = s.get_real("Filters.FlowRigid.RelativeError");
  o.epi_threshold_px = s.get_real("Filters.Epipolar.ThresholdPx");
  o.epi_ransac_px = s.get_real("Filters.Epipolar.RansacPx");
  o.lk_window = s.get_int("Filters.Epipolar.LkWindow");
  o.lk_levels = s.get_int("Filters.Epipolar.LkLevels");
  o.lk_iterations = s.get_int("Filters.Epipolar.LkIterations");
  o.vote_fraction = s.get_real("Filters.Epipolar.VoteFraction");
  o.vote_min_points = s.get_int("Filters.Epipolar.VoteMinPoints");
  o.combined_geometric = s.get_string("Filters.Combined.Geometric");
  o.cluster_radius_px = s.get_real("Filters.Combined.ClusterRadiusPx");
  o.cluster_min_points = s.get_int("Filters.Combined.ClusterMinPoints");
  o.combined_depth_margin_m = s.get_real("Filters.Combined.DepthMarginM");
  o.combined_occlusion_px = s.get_real("Filters.Combined.OcclusionPx");
  o.seed = static_cast<uint32_t>(s.get_real("System.Seed"));  // [0, 2^32 - 1]
  o.validate();
  return o;
}

void FilterOptions::validate() const {
  if (types.empty()) throw Error("Filters.Type is empty (none, or one or more filter names)");
  static const std::vector<std::string> known = {"none",           "semantic",    "bbox",
                                                 "bbox_reduction", "flow_median", "flow_rigid",
                                                 "epipolar",       "combined",    "oracle"};
  for (const auto& t : types)
    if (std::find(known.begin(), known.end(), t) == known.end())
      throw Error(cat("Filters.Type: unknown filter '", t, "'", did_you_mean(t, known)));
  if (types.size() > 1 && std::find(types.begin(), types.end(), "none") != types.end())
    throw Error("Filters.Type: 'none' cannot be part of a chain");
  if (lk_window % 2 == 0) throw Error("Filters.Epipolar.LkWindow must be odd");
  if (!(rigid_relative >= 0)) throw Error("Filters.FlowRigid.RelativeError must be >= 0");
  if (combined_geometric != "flow_rigid" && combined_geometric != "epipolar")
    throw Error("Filters.Combined.Geometric must be flow_rigid or epipolar");
}

namespace filter_detail {

std::vector<uint8_t> reduced_box_hits(const FilterInput& in, int thr, std::vector<int>* box_of) {
  const auto& kps = *in.keypoints;
  const PerceptionResult& seen = *in.seen;
  std::vector<uint8_t> hit(kps.size(), 0);
  if (box_of) box_of->assign(kps.size(), -1);
  const cv::Mat& seg = seen.segmentation;
  if (seg.empty()) return hit;
  const cv::Rect image(0, 0, seg.cols, seg.rows);
  for (size_t d = 0; d < seen.detections.size(); ++d) {
    const Detection2D& det = seen.detections[d];
    if (!det.dynamic) continue;
    std::vector<size_t> inside;
    for (size_t i = 0; i < kps.size(); ++i)
      if (det.box.contains(kps[i].pt)) inside.push_back(i);
    if (inside.empty()) continue;
    // Segment classes that count as this box's class: the same name, else every dynamic class.
    uint8_t lut[256] = {};
    bool named = false;
    for (size_t c = 0; c < seen.segment_classes.size() && c < 256; ++c)
      if (seen.segment_classes[c] == det.class_name) lut[c] = 1, named = true;
    if (!named)
      for (size_t c = 0; c < seen.segment_dynamic.size() && c < 256; ++c)
        lut[c] = seen.segment_dynamic[c];
    // L1 distance transform over the box grown by thr (class pixels just outside count too).
    const cv::Rect roi = (det.box + cv::Size(2 * thr, 2 * thr) - cv::Point(thr, thr)) & image;
    cv::Mat not_class(roi.size(), CV_8UC1);
    for (int y = 0; y < roi.height; ++y) {
      const uint8_t* s = seg.ptr<uint8_t>(roi.y + y) + roi.x;
      uint8_t* m = not_class.ptr<uint8_t>(y);
      for (int x = 0; x < roi.width; ++x) m[x] = lut[s[x]] ? 0 : 255;
    }
    cv::Mat dist;
    cv::distanceTransform(not_class, dist, cv::DIST_L1, 3, CV_32F);
    for (size_t i : inside) {
      const cv::Point p = pixel_of(kps[i], seg.size()) - roi.tl();
      if (p.x < 0 || p.y < 0 || p.x >= roi.width || p.y >= roi.height) continue;
      if (dist.at<float>(p) <= static_cast<float>(thr) + 1e-3f) {
        hit[i] = 1;
        if (box_of && (*box_of)[i] < 0) (*box_of)[i] = static_cast<int>(d);
      }
    }
  }
  return hit;
}

}  // namespace filter_detail

cv::Mat bbox_reduction_mask(const PerceptionResult& seen, const cv::Size& size, int thr) {
  // Every pixel as a keypoint: the same code path as the filter.
  std::vector<cv::KeyPoint> px;
  px.reserve(static_cast<size_t>(size.area()));
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x)
      px.emplace_back(static_cast<float>(x), static_cast<float>(y), 1.f);
  FilterInput in;
  in.keypoints = &px;
  in.seen = &seen;
  const std::vector<uint8_t> hit = filter_detail::reduced_box_hits(in, thr);
  cv::Mat m(size, CV_8UC1);
  for (size_t i = 0; i < hit.size(); ++i) m.data[i] = hit[i] ? 255 : 0;
  return m;
}

namespace {

class SemanticFilter : public KeypointFilter {
 public:
  std::string name() const override { return "semantic"; }
  PerceptionNeeds needs() const override { return {false, true, false, false}; }
  void apply(const FilterInput& in, FilterVerdicts& out) override {
    const cv::Mat& seg = in.seen->segmentation;
    if (seg.empty()) return;
    for (size_t i = 0; i < in.keypoints->size(); ++i) {
      const uint8_t c = seg.at<uint8_t>(pixel_of((*in.keypoints)[i], seg.size()));
      if (c < in.seen->segment_dynamic.size() && in.seen->segment_dynamic[c])
        out.mark(i, FilterId::Semantic);
    }
  }
};

class BboxFilter : public KeypointFilter {
 public:
  std::string name() const override { return "bbox"; }
  PerceptionNeeds needs() const override { return {true, false, false, false}; }
  void apply(const FilterInput& in, FilterVerdicts& out) override {
    for (const auto& d : in.seen->detections) {
      if (!d.dynamic) continue;
      for (size_t i = 0; i < in.keypoints->size(); ++i)
        if (d.box.contains((*in.keypoints)[i].pt)) out.mark(i, FilterId::Bbox);
    }
  }
};

class BboxReductionFilter : public KeypointFilter {
 public:
  explicit BboxReductionFilter(int thr) : thr_(thr) {}
  std::string name() const override { return "bbox_reduction"; }
  PerceptionNeeds needs() const override { return {true, true, false, false}; }
  void apply(const FilterInput& in, FilterVerdicts& out) override {
    const std::vector<uint8_t> hit = filter_detail::reduced_box_hits(in, thr_);
    for (size_t i = 0; i < hit.size(); ++i)
      if (hit[i]) out.mark(i, FilterId::BboxReduction);
  }

 private:
  int thr_;
};

class FlowMedianFilter : public KeypointFilter {
 public:
  explicit FlowMedianFilter(double delta) : delta_(delta) {}
  std::string name() const override { return "flow_median"; }
  PerceptionNeeds needs() const override { return {true, false, true, false}; }
  void apply(const FilterInput& in, FilterVerdicts& out) override {
    const cv::Mat& flow = in.seen->flow;
    if (flow.empty()) return;
    // Median of u and of v over the pixels (every second row and column).
    std::vector<float> u, v;
    u.reserve(static_cast<size_t>(flow.total() / 4));
    v.reserve(u.capacity());
    for (int y = 0; y < flow.rows; y += 2) {
      const cv::Vec2f* f = flow.ptr<cv::Vec2f>(y);
      for (int x = 0; x < flow.cols; x += 2)
        if (std::isfinite(f[x][0]) && std::isfinite(f[x][1]))
          u.push_back(f[x][0]), v.push_back(f[x][1]);
    }
    if (u.empty()) return;
    const float mu = median_upper(u), mv = median_upper(v);
    for (const auto& d : in.seen->detections) {
      if (!d.dynamic) continue;
      for (size_t i = 0; i < in.keypoints->size(); ++i) {
        if (!d.box.contains((*in.keypoints)[i].pt)) continue;
        const cv::Vec2f f = flow.at<cv::Vec2f>(pixel_of((*in.keypoints)[i], flow.size()));
        const double off = std::max(std::abs(f[0] - mu), std::abs(f[1] - mv));
        if (off > delta_)
          out.mark(i, FilterId::FlowMedian, static_cast<float>(off / std::max(delta_, 1e-9)));
      }
    }
  }

 private:
  double delta_;
};

class FlowRigidFilter : public KeypointFilter {
 public:
  explicit FlowRigidFilter(const FilterOptions& o) : test_(o), o_(o) {}
  std::string name() const override { return "flow_rigid"; }
  PerceptionNeeds needs() const override { return {false, false, true, false}; }
  void apply(const FilterInput& in, FilterVerdicts& out) override {
    const auto g = test_.run(in);
    for (size_t i = 0; i < g.moves.size(); ++i)
      if (g.moves[i] == 1) out.mark(i, FilterId::FlowRigid, g.score[i]);
  }

 private:
  filter_detail::RigidFlowTest test_;
  FilterOptions o_;
};

class EpipolarFilter : public KeypointFilter {
 public:
  explicit EpipolarFilter(const FilterOptions& o) : test_(o), o_(o) {}
  std::string name() const override { return "epipolar"; }
  // Boxes and segments are used for the object vote when configured; not required.
  PerceptionNeeds needs() const override { return {false, false, false, false}; }
  void apply(const FilterInput& in, FilterVerdicts& out) override {
    const auto g = test_.run(in);
    for (size_t i = 0; i < g.moves.size(); ++i)
      if (g.moves[i] == 1) out.mark(i, FilterId::Epipolar, g.score[i]);
    filter_detail::object_vote(in, g, o_, out);
  }

 private:
  filter_detail::EpipolarTest test_;
  FilterOptions o_;
};

// combined: (1) bbox_reduction marks the segmented people (the report's method); (2) the
// geometric test (flow_rigid or epipolar) runs on every keypoint; its evidence counts (a) through
// the object vote: a dynamic box's reduced region or a segment of any class (e.g. a chair) whose
// keypoints move becomes dynamic as a whole; (b) alone inside a dynamic box at the depth of the
// box's object (DepthMarginM; what the segmentation's contour misses, not the background the
// flow smears); (c) alone elsewhere where at least ClusterMinPoints moving keypoints lie within
// ClusterRadiusPx (coherent motion of something neither detected nor segmented, or a missed
// detection), unless a nearer dynamic keypoint lies within OcclusionPx (the occluder's flow
// bleeding over the occlusion edge). Isolated geometric outliers outside boxes stay static.
class CombinedFilter : public KeypointFilter {
 public:
  explicit CombinedFilter(const FilterOptions& o) : o_(o), rigid_(o), epi_(o) {}
  std::string name() const override { return "combined"; }
  PerceptionNeeds needs() const override {
    return {true, true, o_.combined_geometric == "flow_rigid", false};
  }
  void apply(const FilterInput& in, FilterVerdicts& out) override {
    std::vector<int> box_of;
    const std::vector<uint8_t> hit =
        filter_detail::reduced_box_hits(in, o_.bbox_threshold_px, &box_of);
    for (size_t i = 0; i < hit.size(); ++i)
      if (hit[i]) out.mark(i, FilterId::BboxReduction);
    const bool rigid = o_.combined_geometric == "flow_rigid";
    const auto g = rigid ? rigid_.run(in) : epi_.run(in);
    const FilterId by = rigid ? FilterId::FlowRigid : FilterId::Epipolar;
    filter_detail::object_vote(in, g, o_, out);
    const auto& kps = *in.keypoints;
    const auto& depth = *in.depth;
    const auto& dets = in.seen->detections;
    std::vector<size_t> moving;
    for (size_t i = 0; i < g.moves.size(); ++i)
      if (g.moves[i] == 1) moving.push_back(i);
    // Depth of each dynamic box's object: the median depth of its bbox_reduction keypoints, or,
    // when the segmentation missed it (fewer than 3 such keypoints), of its moving keypoints.
    std::vector<float> object_z(dets.size(), 0.f);
    {
      std::vector<std::vector<float>> zs(dets.size()), zm(dets.size());
      for (size_t i = 0; i < kps.size(); ++i)
        if (box_of[i] >= 0 && depth[i] > 0) zs[static_cast<size_t>(box_of[i])].push_back(depth[i]);
      for (size_t i : moving)
        for (size_t d = 0; d < dets.size(); ++d)
          if (dets[d].dynamic && depth[i] > 0 && dets[d].box.contains(kps[i].pt))
            zm[d].push_back(depth[i]);
      for (size_t d = 0; d < dets.size(); ++d) {
        std::vector<float>& z = zs[d].size() >= 3 ? zs[d] : zm[d];
        if (z.empty()) continue;
        object_z[d] = median_upper(z);
      }
    }
    const double margin = o_.combined_depth_margin_m;
    const double r2 = o_.cluster_radius_px * o_.cluster_radius_px;
    const double b2 = o_.combined_occlusion_px * o_.combined_occlusion_px;
    for (size_t i : moving) {
      if (!out.is_static[i]) continue;
      const float z = depth[i];
      // Inside a dynamic box the detector vouches for motion nearby: the geometric verdict
      // alone counts when the keypoint is at the object's depth (the contour pixels the
      // segmentation missed); background seen past the object inside the box, which dense
      // flow smears with the object's motion, is farther and stays static.
      bool in_box = false, at_object = false;
      for (size_t d = 0; d < dets.size(); ++d) {
        if (!dets[d].dynamic || !dets[d].box.contains(kps[i].pt)) continue;
        in_box = true;
        at_object |=
            margin <= 0 || (z > 0 && object_z[d] > 0 && std::abs(z - object_z[d]) <= margin);
      }
      if (in_box) {
        if (at_object) out.mark(i, by, g.score[i]);
        continue;
      }
      // Elsewhere: coherent support from other moving keypoints, and no nearer dynamic object
      // right next to it (the flow of an occluder bleeds across the occlusion boundary).
      if (b2 > 0) {
        bool occluded_edge = false;
        for (size_t j = 0; j < kps.size() && !occluded_edge; ++j) {
          if (out.is_static[j] || depth[j] <= 0) continue;
          const double dx = kps[i].pt.x - kps[j].pt.x, dy = kps[i].pt.y - kps[j].pt.y;
          occluded_edge = dx * dx + dy * dy <= b2 && (z <= 0 || depth[j] < z - margin);
        }
        if (occluded_edge) continue;
      }
      int support = 0;
      for (size_t j : moving) {
        const double dx = kps[i].pt.x - kps[j].pt.x, dy = kps[i].pt.y - kps[j].pt.y;
        support += dx * dx + dy * dy <= r2;
      }
      if (support >= o_.cluster_min_points) out.mark(i, by, g.score[i]);
    }
  }

 private:
  FilterOptions o_;
  filter_detail::RigidFlowTest rigid_;
  filter_detail::EpipolarTest epi_;
};

class OracleFilter : public KeypointFilter {
 public:
  std::string name() const override { return "oracle"; }
  PerceptionNeeds needs() const override { return {false, false, false, true}; }
  void apply(const FilterInput& in, FilterVerdicts& out) override {
    const cv::Mat& m = in.seen->gt_moving;
    if (m.empty()) return;
    for (size_t i = 0; i < in.keypoints->size(); ++i)
      if (m.at<uint8_t>(pixel_of((*in.keypoints)[i], m.size()))) out.mark(i, FilterId::Oracle);
  }
};

class ChainFilter : public KeypointFilter {
 public:
  explicit ChainFilter(std::vector<std::unique_ptr<KeypointFilter>> f) : f_(std::move(f)) {}
  std::string name() const override {
    std::string n;
    for (const auto& f : f_) n += (n.empty() ? "" : ",") + f->name();
    return n;
  }
  PerceptionNeeds needs() const override {
    PerceptionNeeds n;
    for (const auto& f : f_) {
      const PerceptionNeeds m = f->needs();
      n.detector |= m.detector, n.segmenter |= m.segmenter, n.flow |= m.flow;
      n.ground_truth |= m.ground_truth;
    }
    return n;
  }
  void apply(const FilterInput& in, FilterVerdicts& out) override {
    for (const auto& f : f_) f->apply(in, out);
  }

 private:
  std::vector<std::unique_ptr<KeypointFilter>> f_;
};

std::unique_ptr<KeypointFilter> make_one(const std::string& t, const FilterOptions& o) {
  if (t == "semantic") return std::make_unique<SemanticFilter>();
  if (t == "bbox") return std::make_unique<BboxFilter>();
  if (t == "bbox_reduction") return std::make_unique<BboxReductionFilter>(o.bbox_threshold_px);
  if (t == "flow_median") return std::make_unique<FlowMedianFilter>(o.flow_median_delta_px);
  if (t == "flow_rigid") return std::make_unique<FlowRigidFilter>(o);
  if (t == "epipolar") return std::make_unique<EpipolarFilter>(o);
  if (t == "combined") return std::make_unique<CombinedFilter>(o);
  if (t == "oracle") return std::make_unique<OracleFilter>();
  throw Error(cat("Filters.Type: unknown filter '", t, "'"));
}

}  // namespace

std::unique_ptr<KeypointFilter> make_keypoint_filter(const FilterOptions& o) {
  o.validate();
  if (o.types.size() == 1 && o.types[0] == "none") return nullptr;
  if (o.types.size() == 1) return make_one(o.types[0], o);
  std::vector<std::unique_ptr<KeypointFilter>> f;
  for (const auto& t : o.types) f.push_back(make_one(t, o));
  return std::make_unique<ChainFilter>(std::move(f));
}

std::unique_ptr<KeypointFilter> make_keypoint_filter(const Settings& s) {
  return make_keypoint_filter(FilterOptions::from_settings(s));
}

void KeypointScore::add(const std::vector<cv::KeyPoint>& kps, const std::vector<uint8_t>& is_static,
                        const cv::Mat& gt, int band_px, std::vector<int8_t>* truth) {
  if (kps.size() != is_static.size()) throw Error("KeypointScore: one verdict per keypoint needed");
  if (gt.empty() || gt.type() != CV_8UC1)
    throw Error("KeypointScore: ground truth must be CV_8UC1");
  cv::Mat not_moving = gt == 0, dist;
  cv::distanceTransform(not_moving, dist, cv::DIST_L1, 3, CV_32F);
  if (truth) truth->assign(kps.size(), -1);
  for (size_t i = 0; i < kps.size(); ++i) {
    const cv::Point p = pixel_of(kps[i], gt.size());
    const bool dyn = !is_static[i];
    if (gt.at<uint8_t>(p)) {
      dyn ? ++tp : ++fn;
      if (truth) (*truth)[i] = 1;
    } else if (dist.at<float>(p) <= static_cast<float>(band_px) + 1e-3f) {
      ++ambiguous;
    } else {
      dyn ? ++fp : ++tn;
      if (truth) (*truth)[i] = 0;
    }
  }
}

}  // namespace motionslam
