#include "pole_quad/vision/ransac_line_tracker.h"

#include <algorithm>
#include <cmath>

#include "pole_quad/geometry/lens_model.h"

namespace pole_quad {
namespace vision {
namespace {

// The candidates of a row searched at distorted row v_searched, in the ideal image: each is
// undistorted and slid along the search line's direction to the row's ideal row v_row, so that
// the fit (one row, one v) sees the ideal point's horizontal offset from the line. The slide is
// a few px at most (the lens bends a row by that much over the search window), so a search line
// tilted 1 deg from the edge moves a sample by under 0.05 px. Samples the lens model cannot
// invert (beyond its fold) are dropped.
void undistortSearchRow(const geometry::CameraIntrinsics& camera, int v_searched, double v_row,
                        double tan_a, SearchRow* row) {
  int kept = 0;
  for (int q = 0; q < row->count; ++q) {
    Eigen::Vector2d p;
    if (!geometry::undistortPixel(camera, Eigen::Vector2d(row->u[q], v_searched), &p)) continue;
    row->u[kept++] = p.x() - tan_a * (p.y() - v_row);
  }
  row->count = kept;
  row->v = v_row;
}

}  // namespace

RansacLineTracker::RansacLineTracker(const TrackerParams& params,
                                     const geometry::CameraIntrinsics& camera)
    : params_(params),
      camera_(camera),
      rng_(params.ransac_seed),
      half_(params.search_half_length_px) {}

void RansacLineTracker::start(const cv::Mat& /*image*/,
                              const std::array<geometry::ImageLine, 2>& /*seeds*/,
                              const std::array<int, 2>& signs) {
  signs_ = signs;
  rng_.seed(params_.ransac_seed);
}

int RansacLineTracker::searchEdge(const cv::Mat& image, const geometry::ImageLine& centre, int sign,
                                  std::vector<SearchRow>* rows) const {
  rows->clear();
  const int w = image.cols, h = image.rows;
  const int n = params_.samples_per_line;
  const int half = std::max(1, half_);
  const int kmax = std::max(
      1, std::min(params_.max_candidates_per_sample, static_cast<int>(SearchRow::kMaxCandidates)));
  const double v0 = camera_.v0;
  const double tan_a = std::tan(centre.alpha);
  if (n <= 0 || h < 5 || w < 5 || !std::isfinite(tan_a) || !std::isfinite(centre.beta)) return 0;
  const bool lens = camera_.distortion.any();
  // The horizontal Sobel response is computed only on the search lines (2 x 60 x 27
  // pixels) rather than with cv::Sobel on the whole frame: that is what keeps the tracker
  // well under 100 us, and the response is identical to cv::Sobel's ksize=3 dx.
  std::vector<float> g(2 * half + 3);
  int in_image = 0;
  for (int k = 0; k < n; ++k) {
    const int v_ideal = static_cast<int>(std::lround(2.0 + (k + 0.5) * (h - 4.0) / n));
    int v = v_ideal;
    double c = centre.beta + tan_a * (v - v0);
    if (lens) {
      // The centre line is the ideal image's: search where the lens puts it in this image.
      const Eigen::Vector2d d = geometry::distortPixel(camera_, Eigen::Vector2d(c, v));
      v = static_cast<int>(std::lround(d.y()));
      c = d.x();
      if (v < 2 || v > h - 3) continue;
    }
    if (!(c > -half && c < w + half)) continue;
    const int uc = static_cast<int>(std::lround(c));
    const int lo = std::max(2, uc - half), hi = std::min(w - 3, uc + half);
    if (lo > hi) continue;
    ++in_image;
    const std::uint8_t* pm = image.ptr<std::uint8_t>(v - 1);
    const std::uint8_t* p0 = image.ptr<std::uint8_t>(v);
    const std::uint8_t* pp = image.ptr<std::uint8_t>(v + 1);
    for (int u = lo - 1; u <= hi + 1; ++u) {
      const int gx =
          (pm[u + 1] - pm[u - 1]) + 2 * (p0[u + 1] - p0[u - 1]) + (pp[u + 1] - pp[u - 1]);
      g[u - lo + 1] = static_cast<float>(sign * gx);
    }
    SearchRow row;
    row.v = v;
    float strength[SearchRow::kMaxCandidates];
    for (int u = lo; u <= hi; ++u) {
      const float gm = g[u - lo], gc = g[u - lo + 1], gp = g[u - lo + 2];
      if (gc < params_.min_gradient || gc <= gm || gc < gp) continue;
      // Sub-pixel peak: vertex of the parabola through the maximum and its neighbours.
      const float den = gm - 2.0f * gc + gp;
      double delta = den < 0.0f ? 0.5 * (gm - gp) / den : 0.0;
      delta = std::max(-0.5, std::min(0.5, delta));
      // Insert, strongest first, keeping at most kmax.
      int pos = row.count;
      while (pos > 0 && strength[pos - 1] < gc) --pos;
      if (pos >= kmax) continue;
      for (int q = std::min(row.count, kmax - 1); q > pos; --q) {
        row.u[q] = row.u[q - 1];
        strength[q] = strength[q - 1];
      }
      row.u[pos] = u + delta;
      strength[pos] = gc;
      row.count = std::min(row.count + 1, kmax);
    }
    if (lens) undistortSearchRow(camera_, v, v_ideal, tan_a, &row);
    rows->push_back(row);
  }
  return in_image;
}

void RansacLineTracker::track(const cv::Mat& image,
                              const std::array<geometry::ImageLine, 2>& centres,
                              std::array<EdgeEstimate, 2>* out) {
  RansacSettings s;
  s.threshold_px = params_.ransac_threshold_px;
  s.max_iterations = params_.ransac_max_iterations;
  s.confidence = params_.ransac_confidence;
  s.preference = params_.centre_preference;
  s.preference_scale_px = std::max(1, half_);
  for (int i = 0; i < 2; ++i) {
    EdgeEstimate& e = (*out)[i];
    e = EdgeEstimate();
    const int in_image = searchEdge(image, centres[i], signs_[i], &rows_);
    s.centre_beta = centres[i].beta;
    s.centre_tan = std::tan(centres[i].alpha);
    const LineFit fit = ransacLineFit(rows_, camera_.v0, s, rng_);
    e.measurement.samples = in_image;
    e.measurement.sign = signs_[i];
    if (!fit.ok) continue;
    e.measurement.line = fit.line;
    e.measurement.covariance = fit.covariance;
    e.measurement.inliers = fit.inliers;
    e.measurement.inlier_ratio = in_image > 0 ? static_cast<double>(fit.inliers) / in_image : 0.0;
    e.ok = fit.inliers >= std::max(2, params_.min_inliers) &&
           e.measurement.inlier_ratio >= params_.min_inlier_ratio;
  }
}

}  // namespace vision
}  // namespace pole_quad
