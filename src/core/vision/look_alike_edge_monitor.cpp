#include "pole_quad/vision/look_alike_edge_monitor.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace pole_quad {
namespace vision {
namespace {

// cv::Sobel's ksize 3 dx at (v, u); the caller keeps 1 <= v < rows - 1, 1 <= u < cols - 1.
int sobelX(const cv::Mat& image, int v, int u) {
  const std::uint8_t* a = image.ptr<std::uint8_t>(v - 1);
  const std::uint8_t* b = image.ptr<std::uint8_t>(v);
  const std::uint8_t* c = image.ptr<std::uint8_t>(v + 1);
  return (a[u + 1] - a[u - 1]) + 2 * (b[u + 1] - b[u - 1]) + (c[u + 1] - c[u - 1]);
}

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

}  // namespace

LookAlikeEdge LookAlikeEdgeMonitor::check(const cv::Mat& image,
                                          const std::array<geometry::ImageLine, 2>& lines,
                                          const std::array<int, 2>& signs, double v0) const {
  if (params_.window_px <= 0 || image.empty() || image.type() != CV_8UC1 || image.rows < 5 ||
      image.cols < 5) {
    return LookAlikeEdge();
  }
  const int left = lines[0].beta <= lines[1].beta ? 0 : 1;
  LookAlikeEdge best;
  for (int i = 0; i < 2; ++i) {
    if (signs[i] == 0) continue;
    // Away from the pole: leftwards beside the left edge, rightwards beside the right.
    LookAlikeEdge e = checkEdge(image, lines[i], signs[i], i == left ? -1 : 1, v0);
    e.edge = i == left ? 0 : 1;
    if (e.found && (!best.found || e.rows_agreeing > best.rows_agreeing)) best = e;
  }
  return best;
}

LookAlikeEdge LookAlikeEdgeMonitor::update(const cv::Mat& image,
                                           const std::array<geometry::ImageLine, 2>& lines,
                                           const std::array<int, 2>& signs, double v0) {
  const LookAlikeEdge e = check(image, lines, signs, v0);
  ++counters_.frames_checked;
  if (e.found) {
    ++counters_.frames_found;
    if (!found_before_) ++counters_.onsets;
  }
  found_before_ = e.found;
  return e;
}

LookAlikeEdge LookAlikeEdgeMonitor::checkEdge(const cv::Mat& image, const geometry::ImageLine& line,
                                              int sign, int outward, double v0) const {
  LookAlikeEdge out;
  const LookAlikeParams& p = params_;
  const int h = image.rows, w = image.cols;
  const int n = std::max(1, p.rows);
  std::vector<double> offsets, ratios;
  std::vector<int> profile;
  profile.reserve(p.window_px + 3);
  offsets.reserve(n);
  ratios.reserve(n);
  for (int k = 0; k < n; ++k) {
    const int v = static_cast<int>(std::lround(2.0 + (k + 0.5) * (h - 4.0) / n));
    const double c = line.columnAt(v, v0);
    if (!std::isfinite(c)) return out;
    const int uc = static_cast<int>(std::lround(c));
    if (uc < 2 || uc > w - 3) continue;
    // The edge's own response: the best of the three columns about the line (sub-pixel).
    int edge = 0;
    for (int u = uc - 1; u <= uc + 1; ++u) edge = std::max(edge, sign * sobelX(image, v, u));
    if (edge < p.min_edge_gradient) continue;
    ++out.rows_measured;
    // The strongest same-sign local maximum outwards (the response profile computed once per
    // row, one column either side for the maximum test); the window stops at the image border.
    const int d_lo = p.exclude_px - 1, d_hi = p.exclude_px + p.window_px + 1;
    profile.clear();
    for (int d = d_lo; d <= d_hi; ++d) {
      const int u = uc + outward * d;
      if (u < 1 || u > w - 2) break;
      profile.push_back(sign * sobelX(image, v, u));
    }
    int best_k = -1, best_g = 0;
    for (int j = 1; j + 1 < static_cast<int>(profile.size()); ++j) {
      const int g = profile[j];
      if (g <= best_g || g < profile[j - 1] || g < profile[j + 1]) continue;
      best_g = g;
      best_k = d_lo + j;
    }
    if (best_k < 0 || best_g < p.min_strength_ratio * edge) continue;
    offsets.push_back(best_k);
    ratios.push_back(static_cast<double>(best_g) / edge);
  }
  if (offsets.empty() || out.rows_measured == 0) return out;
  // The offset most rows agree on (within agree_px): a straight edge parallel to the pole's.
  int agree = 0;
  double at = 0.0;
  for (double o : offsets) {
    int c = 0;
    for (double q : offsets) c += std::abs(q - o) <= p.agree_px;
    if (c > agree) {
      agree = c;
      at = o;
    }
  }
  std::vector<double> agreeing, agreeing_ratios;
  for (std::size_t j = 0; j < offsets.size(); ++j) {
    if (std::abs(offsets[j] - at) > p.agree_px) continue;
    agreeing.push_back(offsets[j]);
    agreeing_ratios.push_back(ratios[j]);
  }
  out.rows_agreeing = agree;
  out.found = agree >= p.min_row_fraction * out.rows_measured;
  out.offset_px = median(agreeing);
  out.strength_ratio = median(agreeing_ratios);
  return out;
}

}  // namespace vision
}  // namespace pole_quad
