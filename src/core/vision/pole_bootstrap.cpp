#include "pole_quad/vision/pole_bootstrap.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace pole_quad {
namespace vision {
namespace {
constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
}

PoleBootstrap::PoleBootstrap(const BootstrapParams& params,
                             const geometry::CameraIntrinsics& camera, double pole_diameter_m)
    : params_(params), camera_(camera), pole_diameter_m_(pole_diameter_m) {
  const double step = std::max(0.1, params_.tilt_step_deg);
  // At least one bin either side of vertical: the vote spreading and the bin width below need
  // two neighbours (a max_tilt_deg below tilt_step_deg read past the table; found by fuzzing,
  // test/fuzz/findings/config_tracker_max_tilt_zero_overflow.bin). vision::validate refuses
  // such a configuration; the core still must not overrun on it.
  const double max_tilt = std::isfinite(params_.max_tilt_deg) ? params_.max_tilt_deg : 0.0;
  const int half = std::max(1, static_cast<int>(std::floor(std::min(max_tilt, 89.0) / step)));
  for (int k = -half; k <= half; ++k) tilts_tan_.push_back(std::tan(k * step * kDegToRad));
}

void PoleBootstrap::findPeaks(int si, std::vector<Peak>* peaks) const {
  // Local maxima over a 3 (tilt) x 5 (beta) neighbourhood above the vote threshold.
  const int nt = static_cast<int>(tilts_tan_.size()), nb = beta_bins_;
  const std::vector<int>& a = acc_[si];
  const int min_votes =
      std::max(10, static_cast<int>(std::lround(params_.min_votes_fraction * camera_.height)));
  std::vector<Peak> found;
  for (int t = 0; t < nt; ++t)
    for (int b = 0; b < nb; ++b) {
      const int c = a[t * nb + b];
      if (c < min_votes) continue;
      bool is_max = true;
      for (int dt = -1; dt <= 1 && is_max; ++dt)
        for (int db = -2; db <= 2; ++db) {
          const int tt = t + dt, bb = b + db;
          if ((dt == 0 && db == 0) || tt < 0 || tt >= nt || bb < 0 || bb >= nb) continue;
          const int o = a[tt * nb + bb];
          // Ties broken towards the lower index so that a plateau gives one peak.
          if (o > c || (o == c && (tt * nb + bb) < (t * nb + b))) {
            is_max = false;
            break;
          }
        }
      if (!is_max) continue;
      // Sub-bin beta from the votes of the neighbouring bins.
      const double l = b > 0 ? a[t * nb + b - 1] : 0, r = b + 1 < nb ? a[t * nb + b + 1] : 0;
      const double off = (r - l) / std::max(1.0, l + c + r);
      Peak p;
      p.beta = b - beta_offset_ + off;
      p.alpha = std::atan(tilts_tan_[t]);
      p.votes = c;
      p.sign = si == 0 ? -1 : 1;
      found.push_back(p);
    }
  std::sort(found.begin(), found.end(),
            [](const Peak& x, const Peak& y) { return x.votes > y.votes; });
  if (static_cast<int>(found.size()) > params_.max_peaks_per_sign)
    found.resize(params_.max_peaks_per_sign);
  peaks->insert(peaks->end(), found.begin(), found.end());
}

BootstrapResult PoleBootstrap::detect(const cv::Mat& full, cv::Range cols,
                                      const std::array<int, 2>* signs) {
  BootstrapResult result;
  if (full.empty() || full.type() != CV_8UC1 || full.rows < 16 || full.cols < 16) return result;
  int x0 = 0, x1 = full.cols;
  if (cols != cv::Range::all()) {
    x0 = std::max(0, cols.start);
    x1 = std::min(full.cols, cols.end);
  }
  if (x1 - x0 < 16) return result;
  // A column band is a view: the gradients at its inner borders still see the pixels beyond.
  const cv::Mat image = full.colRange(x0, x1);
  const int w = image.cols, h = image.rows;
  const double v0 = camera_.v0;
  cv::Sobel(image, dx_, CV_16S, 1, 0, 3);
  cv::Sobel(image, dy_, CV_16S, 0, 1, 3);
  cv::Canny(dx_, dy_, edges_, params_.canny_low, params_.canny_high);

  // Signed Hough over near-vertical lines u = beta + tan(alpha) (v - v0). Hand-written
  // rather than cv::HoughLines because the pole's two edges must be told apart by the sign
  // of their gradient, and only +-max_tilt around vertical is of interest: each edge pixel
  // votes only for the tilts its own gradient direction allows (+-3 bins), which is both
  // faster and cleaner than a full 180-degree transform.
  const int nt = static_cast<int>(tilts_tan_.size());
  const double max_tan = tilts_tan_.back();
  beta_offset_ = static_cast<int>(std::ceil(max_tan * h)) + 2;
  beta_bins_ = w + 2 * beta_offset_;
  for (auto& a : acc_) a.assign(static_cast<size_t>(nt) * beta_bins_, 0);
  const double step = std::atan(tilts_tan_[1]) - std::atan(tilts_tan_[0]);
  const int half = (nt - 1) / 2;
  for (int v = 1; v < h - 1; ++v) {
    const std::uint8_t* e = edges_.ptr<std::uint8_t>(v);
    const std::int16_t* gx = dx_.ptr<std::int16_t>(v);
    const std::int16_t* gy = dy_.ptr<std::int16_t>(v);
    const double dv = v - v0;
    for (int u = 1; u < w - 1; ++u) {
      if (!e[u]) continue;
      const int ax = std::abs(gx[u]), ay = std::abs(gy[u]);
      if (ax <= ay) continue;  // gradient not mostly horizontal: not a near-vertical edge
      // Line direction from the gradient: tan(alpha) = -gy / gx.
      const double alpha = std::atan(-static_cast<double>(gy[u]) / gx[u]);
      const int tc = static_cast<int>(std::lround(alpha / step)) + half;
      std::vector<int>& a = acc_[gx[u] > 0 ? 1 : 0];
      for (int t = std::max(0, tc - 3); t <= std::min(nt - 1, tc + 3); ++t) {
        const int b = static_cast<int>(std::lround(u - tilts_tan_[t] * dv)) + beta_offset_;
        if (b >= 0 && b < beta_bins_) ++a[t * beta_bins_ + b];
      }
    }
  }
  // An edge whose tilt falls between two bins spreads its votes over neighbouring beta
  // bins: smooth along beta (window of 3) so that such an edge still forms one peak.
  for (auto& a : acc_)
    for (int t = 0; t < nt; ++t) {
      int* row = &a[static_cast<size_t>(t) * beta_bins_];
      int prev = 0;
      for (int b = 0; b < beta_bins_; ++b) {
        const int cur = row[b];
        row[b] = prev + cur + (b + 1 < beta_bins_ ? row[b + 1] : 0);
        prev = cur;
      }
    }
  std::vector<Peak> peaks;
  findPeaks(0, &peaks);
  findPeaks(1, &peaks);
  result.edge_peaks = static_cast<int>(peaks.size());

  // Width window at the principal-point row.
  double min_w = params_.min_width_px, max_w = params_.max_width_fraction * full.cols;
  if (pole_diameter_m_ > 0.0 && camera_.fx > 0.0 && params_.max_range_m > 0.0 &&
      params_.min_range_m > 0.0) {
    min_w = std::max(min_w, camera_.fx * pole_diameter_m_ / params_.max_range_m);
    max_w = std::min(max_w, camera_.fx * pole_diameter_m_ / params_.min_range_m);
  }

  struct Pair {
    int left, right;
    double score;
  };
  std::vector<Pair> valid;
  const int band_rows = 16;
  for (int i = 0; i < static_cast<int>(peaks.size()); ++i)
    for (int j = 0; j < static_cast<int>(peaks.size()); ++j) {
      const Peak& L = peaks[i];
      const Peak& R = peaks[j];
      if (L.sign == R.sign || !(L.beta < R.beta)) continue;
      // Pole darker: left edge bright->dark (sign -1), right dark->bright (+1).
      const bool darker = L.sign < 0;
      if (params_.polarity == PolePolarity::kDarker && !darker) continue;
      if (params_.polarity == PolePolarity::kBrighter && darker) continue;
      if (signs != nullptr && (L.sign != (*signs)[0] || R.sign != (*signs)[1])) continue;
      ++result.pairs_considered;
      if (std::abs(L.alpha - R.alpha) > params_.max_parallel_deg * kDegToRad) continue;
      const double width = R.beta - L.beta;
      if (width < min_w || width > max_w) continue;
      // Band consistency on a few rows.
      const double tl = std::tan(L.alpha), tr = std::tan(R.alpha);
      int rows_ok = 0, rows_used = 0;
      double contrast_sum = 0.0;
      for (int k = 0; k < band_rows; ++k) {
        const int v = static_cast<int>((k + 0.5) * h / band_rows);
        const double ul = L.beta + tl * (v - v0), ur = R.beta + tr * (v - v0);
        const int m = std::max(2, std::min(8, static_cast<int>(width / 3)));
        const int in_lo = static_cast<int>(std::ceil(ul)) + 2,
                  in_hi = static_cast<int>(std::floor(ur)) - 2;
        const int ol_lo = static_cast<int>(std::floor(ul)) - 2 - m,
                  or_hi = static_cast<int>(std::ceil(ur)) + 2 + m;
        if (ol_lo < 1 || or_hi > w - 2 || in_hi <= in_lo) continue;
        ++rows_used;
        const std::uint8_t* p = image.ptr<std::uint8_t>(v);
        const std::int16_t* gx = dx_.ptr<std::int16_t>(v);
        double in = 0, outl = 0, outr = 0;
        for (int u = in_lo; u <= in_hi; ++u) in += p[u];
        in /= (in_hi - in_lo + 1);
        for (int u = ol_lo; u < ol_lo + m; ++u) outl += p[u];
        for (int u = or_hi - m + 1; u <= or_hi; ++u) outr += p[u];
        outl /= m;
        outr /= m;
        const double cl = darker ? outl - in : in - outl;
        const double cr = darker ? outr - in : in - outr;
        // Strength of the pair's edges on this row, and the strongest edge inside the band.
        int el = 0, er = 0, inner = 0;
        for (int u = static_cast<int>(ul) - 2; u <= static_cast<int>(ul) + 2; ++u)
          el = std::max(el, L.sign * gx[u]);
        for (int u = static_cast<int>(ur) - 2; u <= static_cast<int>(ur) + 2; ++u)
          er = std::max(er, R.sign * gx[u]);
        for (int u = in_lo + 1; u <= in_hi - 1; ++u) inner = std::max(inner, std::abs(gx[u]));
        const bool ok = cl >= params_.min_band_contrast_grey &&
                        cr >= params_.min_band_contrast_grey &&
                        inner <= params_.max_inner_edge_fraction * std::min(el, er);
        if (ok) {
          ++rows_ok;
          contrast_sum += std::min(cl, cr);
        }
      }
      if (rows_used < band_rows / 2 || rows_ok < 0.75 * rows_used) continue;
      ++result.pairs_valid;
      // Score: support of the weaker edge x its contrast x sqrt(width) (the nearest, widest
      // pole is the inspected one).
      const double support = std::min(L.votes, R.votes) / static_cast<double>(h);
      valid.push_back({i, j, support * (contrast_sum / rows_ok) * std::sqrt(width)});
    }
  if (valid.empty()) return result;
  std::sort(valid.begin(), valid.end(),
            [](const Pair& a, const Pair& b) { return a.score > b.score; });
  const Pair& best = valid[0];
  double runner_up = 0.0;
  for (size_t k = 1; k < valid.size(); ++k) {
    // Pairs sharing an edge with the best one (within 3 px) are the same pole.
    const bool same = std::abs(peaks[valid[k].left].beta - peaks[best.left].beta) < 3.0 ||
                      std::abs(peaks[valid[k].right].beta - peaks[best.right].beta) < 3.0;
    if (!same) {
      runner_up = valid[k].score;
      break;
    }
  }
  result.confidence = 1.0 - runner_up / best.score;
  const Peak& L = peaks[best.left];
  const Peak& R = peaks[best.right];
  result.lines[0].alpha = L.alpha;
  result.lines[0].beta = L.beta + x0;
  result.lines[1].alpha = R.alpha;
  result.lines[1].beta = R.beta + x0;
  result.signs = {{L.sign, R.sign}};
  result.width_px = R.beta - L.beta;
  result.found = result.confidence >= params_.min_confidence;
  return result;
}

}  // namespace vision
}  // namespace pole_quad
