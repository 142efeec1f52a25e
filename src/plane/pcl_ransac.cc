// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
// PCL's models draw their samples from a boost::mt19937 that PCL seeds with a constant (or the
// clock); the subclasses below seed it with ours, so that every run is reproducible and seeds
// differ between rounds.
#include "pcl_ransac.h"

#include <pcl/console/print.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/ransac.h>
#include <pcl/sample_consensus/sac_model_parallel_plane.h>
#include <pcl/sample_consensus/sac_model_perpendicular_plane.h>
#include <pcl/sample_consensus/sac_model_plane.h>
#include <pcl/search/kdtree.h>

#include <cmath>
#include <memory>
#include <mutex>

namespace motionslam::plane_detail {
namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

// PCL's models with our seed, and with a faster countWithinDistance (PCL 1.13's takes ~16 ns a
// point through the index vector; this one runs over a contiguous copy, in the same order, with
// the same validity check and the same float arithmetic of the distance).
template <class Base>
class Seeded : public Base {
 public:
  Seeded(const Cloud::ConstPtr& cloud, uint32_t seed) : Base(cloud, false) {
    this->rng_alg_.seed(seed);
    x_.reserve(cloud->size());
    y_.reserve(cloud->size());
    z_.reserve(cloud->size());
    for (const auto& p : *cloud) {
      x_.push_back(p.x);
      y_.push_back(p.y);
      z_.push_back(p.z);
    }
  }

  std::size_t countWithinDistance(const Eigen::VectorXf& c, const double threshold) const override {
    if (!this->isModelValid(c)) return 0;
    const float a = c[0], b = c[1], cz = c[2], d = c[3], t = static_cast<float>(threshold);
    std::size_t n = 0;
    for (std::size_t i = 0; i < x_.size(); ++i)
      n += std::abs(a * x_[i] + b * y_[i] + cz * z_[i] + d) <= t;
    return n;
  }

 private:
  std::vector<float> x_, y_, z_;
};

template <class Model>
RansacPlane run(const Cloud::ConstPtr& cloud, std::shared_ptr<Model> model, const RansacParams& p) {
  RansacPlane out;
  if (p.sample_radius_m > 0) {
    pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>(false));
    tree->setInputCloud(cloud);
    model->setSamplesMaxDist(p.sample_radius_m, tree);
  }
  pcl::RandomSampleConsensus<pcl::PointXYZ> ransac(model, p.threshold_m);
  ransac.setMaxIterations(p.max_iterations);
  ransac.setProbability(p.probability);
  ransac.setNumberOfThreads(-1);  // sequential: the sample order is the seed's alone
  if (!ransac.computeModel()) return out;
  Eigen::VectorXf c;
  ransac.getModelCoefficients(c);
  if (c.size() != 4 || !c.allFinite()) return out;
  const float norm = c.head<3>().norm();
  if (!(norm > 0)) return out;
  pcl::Indices inl;
  ransac.getInliers(inl);
  out.found = true;
  out.normal = c.head<3>() / norm;
  out.d = c[3] / norm;
  out.inliers = inl.size();
  return out;
}

}  // namespace

void quiet_pcl() {
  static std::once_flag once;
  std::call_once(once, [] { pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS); });
}

RansacPlane ransac_plane(const std::vector<Eigen::Vector3f>& points, const std::vector<int>& idx,
                         const RansacParams& p) {
  if (idx.size() < 3) return {};
  Cloud::Ptr cloud(new Cloud);
  cloud->resize(idx.size());
  for (size_t i = 0; i < idx.size(); ++i) {
    const Eigen::Vector3f& q = points[idx[i]];
    (*cloud)[i] = pcl::PointXYZ(q.x(), q.y(), q.z());
  }
  switch (p.model) {
    case RansacModel::Plane:
      return run(
          cloud,
          std::make_shared<Seeded<pcl::SampleConsensusModelPlane<pcl::PointXYZ>>>(cloud, p.seed),
          p);
    case RansacModel::Horizontal: {
      // The plane is perpendicular to the axis: its normal is parallel to up.
      auto m = std::make_shared<Seeded<pcl::SampleConsensusModelPerpendicularPlane<pcl::PointXYZ>>>(
          cloud, p.seed);
      m->setAxis(p.axis);
      m->setEpsAngle(p.eps_angle_rad);
      return run(cloud, m, p);
    }
    case RansacModel::Vertical: {
      // The plane is parallel to the axis: its normal is perpendicular to up.
      auto m = std::make_shared<Seeded<pcl::SampleConsensusModelParallelPlane<pcl::PointXYZ>>>(
          cloud, p.seed);
      m->setAxis(p.axis);
      m->setEpsAngle(p.eps_angle_rad);
      return run(cloud, m, p);
    }
  }
  return {};
}

}  // namespace motionslam::plane_detail
