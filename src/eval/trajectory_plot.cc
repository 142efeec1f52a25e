// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/eval/trajectory_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <opencv2/imgproc.hpp>

#include "motionslam/core/atomic_file.h"
#include "motionslam/core/error.h"

namespace motionslam {
namespace {

const cv::Scalar kGt(60, 60, 60);     // dark grey (BGR)
const cv::Scalar kEst(200, 110, 20);  // blue
const cv::Scalar kAxis(0, 0, 0);
const cv::Scalar kGrid(225, 225, 225);

double nice_step(double range, int target_ticks) {
  const double raw = range / std::max(1, target_ticks);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (raw <= m * mag) return m * mag;
  return 10 * mag;
}

std::string tick_label(double v, double step) {
  char buf[32];
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

struct Panel {
  cv::Rect area;  // plot area in pixels
  double x0, x1, y0, y1;
  cv::Point to_px(double x, double y) const {
    const double fx = (x - x0) / (x1 - x0), fy = (y - y0) / (y1 - y0);
    return {area.x + static_cast<int>(std::lround(fx * area.width)),
            area.y + area.height - static_cast<int>(std::lround(fy * area.height))};
  }
};

Panel make_panel(cv::Mat& img, const cv::Rect& area, double x0, double x1, double y0, double y1,
                 const std::string& xlabel, const std::string& ylabel, bool equal_aspect) {
  if (!(x1 > x0)) x0 -= 0.5, x1 += 0.5;
  if (!(y1 > y0)) y0 -= 0.5, y1 += 0.5;
  const double mx = 0.05 * (x1 - x0), my = 0.05 * (y1 - y0);
  x0 -= mx, x1 += mx, y0 -= my, y1 += my;
  if (equal_aspect) {  // same metres per pixel on both axes
    const double sx = (x1 - x0) / area.width, sy = (y1 - y0) / area.height;
    if (sx > sy) {
      const double c = 0.5 * (y0 + y1), h = sx * area.height;
      y0 = c - 0.5 * h, y1 = c + 0.5 * h;
    } else {
      const double c = 0.5 * (x0 + x1), w = sy * area.width;
      x0 = c - 0.5 * w, x1 = c + 0.5 * w;
    }
  }
  Panel p{area, x0, x1, y0, y1};
  const auto font = cv::FONT_HERSHEY_SIMPLEX;
  const double sx = nice_step(x1 - x0, 6), sy = nice_step(y1 - y0, 5);
  for (double v = std::ceil(x0 / sx) * sx; v <= x1; v += sx) {
    const cv::Point a = p.to_px(v, y0), b = p.to_px(v, y1);
    cv::line(img, a, b, kGrid, 1);
    cv::putText(img, tick_label(v, sx), a + cv::Point(-14, 18), font, 0.4, kAxis, 1, cv::LINE_AA);
  }
  for (double v = std::ceil(y0 / sy) * sy; v <= y1; v += sy) {
    const cv::Point a = p.to_px(x0, v), b = p.to_px(x1, v);
    cv::line(img, a, b, kGrid, 1);
    cv::putText(img, tick_label(v, sy), a + cv::Point(-48, 4), font, 0.4, kAxis, 1, cv::LINE_AA);
  }
  cv::rectangle(img, area, kAxis, 1);
  cv::putText(img, xlabel, {area.x + area.width / 2 - 20, area.y + area.height + 36}, font, 0.5,
              kAxis, 1, cv::LINE_AA);
  cv::putText(img, ylabel, {area.x - 56, area.y - 8}, font, 0.5, kAxis, 1, cv::LINE_AA);
  return p;
}

void draw_series(cv::Mat& img, const Panel& p, const std::vector<double>& xs,
                 const std::vector<double>& ys, const cv::Scalar& colour) {
  std::vector<cv::Point> pts;
  for (size_t i = 0; i < xs.size(); ++i) pts.push_back(p.to_px(xs[i], ys[i]));
  if (pts.size() >= 2) cv::polylines(img, pts, false, colour, 2, cv::LINE_AA);
}

}  // namespace

void write_trajectory_plot(const std::string& png_path, const Trajectory& gt, const Trajectory& est,
                           const TrajectoryEvaluation& ev, const std::string& title) {
  const size_t n = ev.pairs.size();
  if (n == 0) throw Error::at(png_path, 0, "nothing to plot (no associated poses)");
  std::vector<double> t(n), gx(n), gy(n), gz(n), ex(n), ey(n), ez(n);
  const double t0 = gt.stamps[ev.pairs.front().first];
  for (size_t k = 0; k < n; ++k) {
    const auto& [g, e] = ev.pairs[k];
    const Vec3 pg = gt.poses[g].translation();
    const Vec3 pe = ev.alignment.apply(est.poses[e].translation());
    t[k] = gt.stamps[g] - t0;
    gx[k] = pg.x(), gy[k] = pg.y(), gz[k] = pg.z();
    ex[k] = pe.x(), ey[k] = pe.y(), ez[k] = pe.z();
  }
  auto lo = [](const std::vector<double>& a, const std::vector<double>& b) {
    return std::min(*std::min_element(a.begin(), a.end()), *std::min_element(b.begin(), b.end()));
  };
  auto hi = [](const std::vector<double>& a, const std::vector<double>& b) {
    return std::max(*std::max_element(a.begin(), a.end()), *std::max_element(b.begin(), b.end()));
  };

  cv::Mat img(900, 1500, CV_8UC3, cv::Scalar(255, 255, 255));
  const auto font = cv::FONT_HERSHEY_SIMPLEX;
  char head[256];
  std::snprintf(
      head, sizeof head, "%s  ATE RMSE %.4f m (%s, %zu poses)  RPE %.4f m, %.3f deg per %g %s",
      title.c_str(), ev.ate.trans.rmse, to_string(ev.options.alignment), n, ev.rpe.trans.rmse,
      ev.rpe.rot_deg.rmse, ev.options.delta, to_string(ev.options.delta_unit));
  cv::putText(img, head, {20, 30}, font, 0.6, kAxis, 1, cv::LINE_AA);
  cv::line(img, {20, 52}, {50, 52}, kGt, 2);
  cv::putText(img, "ground truth", {56, 57}, font, 0.5, kAxis, 1, cv::LINE_AA);
  cv::line(img, {180, 52}, {210, 52}, kEst, 2);
  cv::putText(img, "estimate (aligned)", {216, 57}, font, 0.5, kAxis, 1, cv::LINE_AA);

  const Panel top = make_panel(img, {80, 100, 720, 720}, lo(gx, ex), hi(gx, ex), lo(gy, ey),
                               hi(gy, ey), "x [m]", "y [m]", true);
  draw_series(img, top, gx, gy, kGt);
  draw_series(img, top, ex, ey, kEst);

  const std::vector<double>* gs[3] = {&gx, &gy, &gz};
  const std::vector<double>* es[3] = {&ex, &ey, &ez};
  const char* names[3] = {"x [m]", "y [m]", "z [m]"};
  for (int a = 0; a < 3; ++a) {
    const cv::Rect area(930, 100 + a * 265, 540, 195);
    const Panel p = make_panel(img, area, t.front(), t.back(), lo(*gs[a], *es[a]),
                               hi(*gs[a], *es[a]), a == 2 ? "t [s]" : "", names[a], false);
    draw_series(img, p, t, *gs[a], kGt);
    draw_series(img, p, t, *es[a], kEst);
  }
  write_image_atomically(png_path, img);
}

}  // namespace motionslam
