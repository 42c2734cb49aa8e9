#include "pole_quad/sim/time_series_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace pole_quad {
namespace sim {

namespace {

const int kFont = cv::FONT_HERSHEY_SIMPLEX;

// A "nice" tick step (1, 2 or 5 times a power of ten) for about `count` ticks.
double tickStep(double span, int count) {
  const double raw = span / std::max(count, 1);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double r = raw / mag;
  return (r < 1.5 ? 1.0 : r < 3.5 ? 2.0 : r < 7.5 ? 5.0 : 10.0) * mag;
}

std::string fmt(double v, double step) {
  char buf[32];
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, std::abs(v) < step * 1e-6 ? 0.0 : v);
  return buf;
}

void drawPanel(cv::Mat& img, const cv::Rect& area, const PlotPanel& p) {
  const int left = 62, right = 12, top = 26, bottom = 38;
  const cv::Rect box(area.x + left, area.y + top, area.width - left - right,
                     area.height - top - bottom);
  double t0 = std::numeric_limits<double>::infinity(), t1 = -t0, y0 = t0, y1 = -t0;
  auto extend = [&](const std::vector<double>& t, const std::vector<double>& y) {
    for (size_t i = 0; i < std::min(t.size(), y.size()); ++i) {
      if (!std::isfinite(t[i]) || !std::isfinite(y[i])) continue;
      t0 = std::min(t0, t[i]);
      t1 = std::max(t1, t[i]);
      y0 = std::min(y0, y[i]);
      y1 = std::max(y1, y[i]);
    }
  };
  for (const auto& s : p.series) extend(s.t, s.y);
  for (const auto& b : p.bands) {
    extend(b.t, b.low);
    extend(b.t, b.high);
  }
  if (!(t1 > t0)) t1 = t0 + 1.0;
  if (!std::isfinite(t0)) t0 = 0.0, t1 = 1.0;
  if (!std::isfinite(y0)) y0 = -1.0, y1 = 1.0;
  if (!(y1 > y0)) y0 -= 0.5, y1 += 0.5;
  const double pad = 0.05 * (y1 - y0);
  y0 -= pad;
  y1 += pad;
  auto px = [&](double t, double y) {
    return cv::Point(box.x + static_cast<int>((t - t0) / (t1 - t0) * box.width),
                     box.y + box.height - static_cast<int>((y - y0) / (y1 - y0) * box.height));
  };

  cv::putText(img, p.title, cv::Point(area.x + left, area.y + 18), kFont, 0.5, cv::Scalar(0, 0, 0),
              1, cv::LINE_AA);
  for (const auto& b : p.bands) {
    std::vector<cv::Point> poly;
    for (size_t i = 0; i < b.t.size(); ++i) poly.push_back(px(b.t[i], b.high[i]));
    for (size_t i = b.t.size(); i-- > 0;) poly.push_back(px(b.t[i], b.low[i]));
    if (poly.size() >= 3) cv::fillPoly(img, std::vector<std::vector<cv::Point>>{poly}, b.color);
  }
  // Grid and tick labels.
  const double ts = tickStep(t1 - t0, 6), ys = tickStep(y1 - y0, 5);
  for (double t = std::ceil(t0 / ts) * ts; t <= t1 + 1e-9; t += ts) {
    const cv::Point a = px(t, y0);
    cv::line(img, a, cv::Point(a.x, box.y), cv::Scalar(225, 225, 225), 1);
    cv::putText(img, fmt(t, ts), cv::Point(a.x - 10, box.y + box.height + 15), kFont, 0.38,
                cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
  }
  for (double y = std::ceil(y0 / ys) * ys; y <= y1 + 1e-12; y += ys) {
    const cv::Point a = px(t0, y);
    cv::line(img, a, cv::Point(box.x + box.width, a.y), cv::Scalar(225, 225, 225), 1);
    cv::putText(img, fmt(y, ys), cv::Point(area.x + 4, a.y + 4), kFont, 0.38,
                cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
  }
  for (const auto& s : p.series) {
    std::vector<cv::Point> pts;
    for (size_t i = 0; i < std::min(s.t.size(), s.y.size()); ++i) {
      if (std::isfinite(s.y[i])) pts.push_back(px(s.t[i], s.y[i]));
    }
    if (pts.size() >= 2) cv::polylines(img, pts, false, s.color, s.thickness, cv::LINE_AA);
  }
  cv::rectangle(img, box, cv::Scalar(0, 0, 0), 1);
  cv::putText(img, p.x_label, cv::Point(box.x + box.width / 2 - 20, area.y + area.height - 6),
              kFont, 0.4, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  // Legend, top right inside the box.
  int ly = box.y + 14;
  for (const auto& s : p.series) {
    const int lx = box.x + box.width - 150;
    cv::line(img, cv::Point(lx, ly - 4), cv::Point(lx + 18, ly - 4), s.color, 2);
    cv::putText(img, s.label, cv::Point(lx + 24, ly), kFont, 0.38, cv::Scalar(0, 0, 0), 1,
                cv::LINE_AA);
    ly += 14;
  }
  for (const auto& b : p.bands) {
    const int lx = box.x + box.width - 150;
    cv::rectangle(img, cv::Rect(lx, ly - 9, 18, 8), b.color, cv::FILLED);
    cv::putText(img, b.label, cv::Point(lx + 24, ly), kFont, 0.38, cv::Scalar(0, 0, 0), 1,
                cv::LINE_AA);
    ly += 14;
  }
  if (!p.y_label.empty()) {
    cv::putText(img, p.y_label, cv::Point(box.x + 4, box.y + 12), kFont, 0.38,
                cv::Scalar(80, 80, 80), 1, cv::LINE_AA);
  }
}

}  // namespace

cv::Mat renderPlot(const std::string& title, const std::vector<PlotPanel>& panels, int columns,
                   int panel_width, int panel_height) {
  columns = std::max(1, columns);
  const int rows = std::max(1, static_cast<int>((panels.size() + columns - 1) / columns));
  const int header = 34;
  cv::Mat img(header + rows * panel_height, columns * panel_width, CV_8UC3,
              cv::Scalar(255, 255, 255));
  cv::putText(img, title, cv::Point(12, 24), kFont, 0.6, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  for (size_t i = 0; i < panels.size(); ++i) {
    const int r = static_cast<int>(i) / columns, c = static_cast<int>(i) % columns;
    drawPanel(img, cv::Rect(c * panel_width, header + r * panel_height, panel_width, panel_height),
              panels[i]);
  }
  return img;
}

bool writePlot(const std::string& path, const std::string& title,
               const std::vector<PlotPanel>& panels, int columns) {
  try {
    return cv::imwrite(path, renderPlot(title, panels, columns));
  } catch (const cv::Exception&) {
    return false;
  }
}

}  // namespace sim
}  // namespace pole_quad
