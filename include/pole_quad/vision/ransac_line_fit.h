// Robust fit of one near-vertical image line u(v) = beta + tan(alpha) (v - v0) to edge
// samples, the line-model step of the paper's tracker (section III-C): RANSAC over
// two-sample hypotheses with an inlier threshold in pixels, then least squares on the
// inliers, with the 2x2 covariance of (alpha, beta) from the fit's residuals.
#pragma once

#include <Eigen/Dense>
#include <random>
#include <vector>

#include "pole_quad/geometry/image_line.h"

namespace pole_quad {
namespace vision {

// All edge candidates found on one horizontal search line (row v): up to a few local
// gradient maxima, strongest first. A row contributes at most one inlier.
struct SearchRow {
  static constexpr int kMaxCandidates = 4;
  double v = 0.0;                 // row [px]
  double u[kMaxCandidates] = {};  // sub-pixel columns [px]
  int count = 0;                  // candidates found (0 = none)
};

struct RansacSettings {
  double threshold_px = 0.3;  // horizontal inlier distance [px]
  int max_iterations = 500;
  double confidence = 0.99999;  // early-stop probability of having drawn a clean pair
  // Preference for hypotheses near the search centre: score = inliers * (1 - preference *
  // min(1, |beta - centre_beta| / preference_scale_px)).
  double centre_beta = 0.0;  // the search centre line u = centre_beta + centre_tan (v - v0)
  double centre_tan = 0.0;
  double preference = 0.0;
  double preference_scale_px = 12.0;
  double min_sigma_px = 0.02;  // floor of the residual sigma used in the covariance [px]
};

struct LineFit {
  bool ok = false;
  geometry::ImageLine line;
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();  // of (alpha [rad], beta [px])
  int inliers = 0;
  int rows_with_candidates = 0;
  int iterations = 0;
  double residual_rms_px = 0.0;
};

// Least squares u = a + b (v - v0) on the given points; false with fewer than 2 distinct
// rows. Covariance as above (sigma from the residuals, floored at min_sigma_px).
bool leastSquaresLine(const std::vector<Eigen::Vector2d>& points_uv, double v0, double min_sigma_px,
                      LineFit* fit);

LineFit ransacLineFit(const std::vector<SearchRow>& rows, double v0, const RansacSettings& settings,
                      std::mt19937& rng);

}  // namespace vision
}  // namespace pole_quad
