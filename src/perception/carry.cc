// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/perception/carry.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "motionslam/core/error.h"
#include "motionslam/core/stats.h"

namespace motionslam {

cv::Mat carry_labels(const cv::Mat& labels, const cv::Mat& flow) {
  if (labels.type() != CV_8UC1 || flow.type() != CV_32FC2 || labels.size() != flow.size())
    throw Error("carry_labels: labels must be CV_8UC1 and flow CV_32FC2 of the same size");
  cv::Mat map(flow.size(), CV_32FC2);
  for (int v = 0; v < flow.rows; ++v) {
    const cv::Vec2f* f = flow.ptr<cv::Vec2f>(v);
    cv::Vec2f* m = map.ptr<cv::Vec2f>(v);
    for (int u = 0; u < flow.cols; ++u)
      m[u] = cv::Vec2f(static_cast<float>(u) + f[u][0], static_cast<float>(v) + f[u][1]);
  }
  cv::Mat out;
  cv::remap(labels, out, map, cv::noArray(), cv::INTER_NEAREST, cv::BORDER_CONSTANT, cv::Scalar(0));
  return out;
}

std::vector<Detection2D> carry_detections(const std::vector<Detection2D>& detections,
                                          const cv::Mat& flow) {
  if (flow.type() != CV_32FC2) throw Error("carry_detections: flow must be CV_32FC2");
  const cv::Rect image(0, 0, flow.cols, flow.rows);
  std::vector<Detection2D> out;
  std::vector<float> fu, fv;
  for (const Detection2D& d : detections) {
    const cv::Rect b = d.box & image;
    if (b.area() <= 0) continue;
    fu.clear(), fv.clear();
    for (int v = b.y; v < b.y + b.height; v += 4)
      for (int u = b.x; u < b.x + b.width; u += 4) {
        const cv::Vec2f f = flow.at<cv::Vec2f>(v, u);
        fu.push_back(f[0]), fv.push_back(f[1]);
      }
    // The object was at box + flow in the earlier frame, so it is at box - flow now.
    const int du = static_cast<int>(std::lround(-median_upper(fu))),
              dv = static_cast<int>(std::lround(-median_upper(fv)));
    Detection2D c = d;
    c.box = (d.box + cv::Point(du, dv)) & image;
    if (c.box.area() > 0) out.push_back(c);
  }
  return out;
}

}  // namespace motionslam
