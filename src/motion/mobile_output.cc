// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/motion/mobile_output.h"

#include <cmath>
#include <cstdio>

#include <opencv2/imgproc.hpp>

#include "motionslam/core/error.h"

namespace motionslam {

const char* mobile_objects_csv_header() {
  return "timestamp,id,x,y,z,vx,vy,vz,n_points,u0,v0,u1,v1,state,sigmas\n";
}

void append_mobile_objects_csv(std::string& out, double timestamp,
                               const std::vector<MobileObject>& objects) {
  char buf[512];
  for (const MobileObject& o : objects) {
    std::snprintf(buf, sizeof buf,
                  "%.6f,%llu,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%d,%.1f,%.1f,%.1f,%.1f,%s,%.2f\n",
                  timestamp, static_cast<unsigned long long>(o.id), o.position_w.x(),
                  o.position_w.y(), o.position_w.z(), o.velocity_w.x(), o.velocity_w.y(),
                  o.velocity_w.z(), o.n_points, o.box.x, o.box.y, o.box.x + o.box.width,
                  o.box.y + o.box.height, mobile_object_state_name(o.state), o.sigmas);
    out += buf;
  }
}

namespace {
bool project(const MobileOverlayInput& in, const Vec3& p_w, cv::Point2f& px) {
  const Vec3 p_c = in.T_wc.inverse() * p_w;
  if (p_c.z() < 0.05) return false;
  const Eigen::Vector2d uv = in.camera->project(p_c);
  if (!std::isfinite(uv.x()) || !std::isfinite(uv.y()) || std::abs(uv.x()) > 1e5 ||
      std::abs(uv.y()) > 1e5)
    return false;
  px = cv::Point2f(static_cast<float>(uv.x()), static_cast<float>(uv.y()));
  return true;
}
}  // namespace

cv::Mat draw_mobile_overlay(const MobileOverlayInput& in) {
  if (!in.bgr || in.bgr->empty() || in.bgr->depth() != CV_8U)
    throw Error("mobile overlay: needs an 8-bit frame");
  cv::Mat img;
  if (in.bgr->channels() == 1)
    cv::cvtColor(*in.bgr, img, cv::COLOR_GRAY2BGR);
  else
    img = in.bgr->clone();
  const cv::Scalar green(0, 220, 0), tan(140, 180, 210), black(0, 0, 0), grey(160, 160, 160),
      blue(255, 90, 0), white(255, 255, 255);
  for (const auto& p : in.map_points) cv::circle(img, p, 2, green, cv::FILLED, cv::LINE_AA);
  for (const auto& m : in.mobile_points) {
    if (m.trail.empty()) continue;
    if (!m.valid) {
      if (m.seen_now) cv::circle(img, m.trail.back(), 1, grey, cv::FILLED);
      continue;
    }
    for (size_t i = 1; i < m.trail.size(); ++i)
      cv::line(img, m.trail[i - 1], m.trail[i], i % 2 ? tan : black, 2, cv::LINE_AA);
    cv::circle(img, m.trail.back(), 3, tan, cv::FILLED, cv::LINE_AA);
  }
  for (const auto& o : in.objects) {
    if (o.box.width > 0 || o.box.height > 0) cv::rectangle(img, o.box, blue, 1, cv::LINE_AA);
    cv::Point2f c, e;
    if (!in.camera || !project(in, o.position_w, c)) continue;
    cv::circle(img, c, 7, blue, cv::FILLED, cv::LINE_AA);
    if (project(in, o.position_w + o.velocity_w * in.arrow_s, e))
      cv::arrowedLine(img, c, e, blue, 2, cv::LINE_AA, 0, 0.25);
    char label[96];
    std::snprintf(label, sizeof label, "#%llu %.2f m/s (%d)", static_cast<unsigned long long>(o.id),
                  o.velocity_w.norm(), o.n_points);
    cv::putText(img, label, c + cv::Point2f(9, -9), cv::FONT_HERSHEY_SIMPLEX, 0.5, white, 3,
                cv::LINE_AA);
    cv::putText(img, label, c + cv::Point2f(9, -9), cv::FONT_HERSHEY_SIMPLEX, 0.5, blue, 1,
                cv::LINE_AA);
  }
  if (!in.caption.empty()) {
    cv::putText(img, in.caption, {8, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.55, black, 3, cv::LINE_AA);
    cv::putText(img, in.caption, {8, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.55, white, 1, cv::LINE_AA);
  }
  return img;
}

cv::Mat contact_sheet(const std::vector<cv::Mat>& images, int cols, double scale) {
  if (images.empty()) throw Error("contact sheet: no images");
  if (cols < 1 || !(scale > 0)) throw Error("contact sheet: cols >= 1 and scale > 0 needed");
  const cv::Size tile(std::max(1, static_cast<int>(images[0].cols * scale)),
                      std::max(1, static_cast<int>(images[0].rows * scale)));
  const int n = static_cast<int>(images.size());
  cols = std::min(cols, n);
  const int rows = (n + cols - 1) / cols;
  cv::Mat sheet(rows * tile.height, cols * tile.width, CV_8UC3, cv::Scalar(40, 40, 40));
  for (int i = 0; i < n; ++i) {
    if (images[i].size() != images[0].size() || images[i].type() != CV_8UC3)
      throw Error("contact sheet: images must be BGR of one size");
    cv::Mat small;
    cv::resize(images[i], small, tile, 0, 0, cv::INTER_AREA);
    small.copyTo(sheet(
        cv::Rect((i % cols) * tile.width, (i / cols) * tile.height, tile.width, tile.height)));
  }
  return sheet;
}

}  // namespace motionslam
