#include "pole_quad/vision/ransac_line_fit.h"

#include <algorithm>
#include <cmath>

namespace pole_quad {
namespace vision {
namespace {

// Closest candidate of a row to the line u = a + b (v - v0); returns |residual|.
inline double closest(const SearchRow& row, double a, double b, double v0, double* u_out) {
  const double pred = a + b * (row.v - v0);
  double best = 1e300;
  for (int k = 0; k < row.count; ++k) {
    const double r = std::abs(row.u[k] - pred);
    if (r < best) {
      best = r;
      *u_out = row.u[k];
    }
  }
  return best;
}

}  // namespace

bool leastSquaresLine(const std::vector<Eigen::Vector2d>& pts, double v0, double min_sigma,
                      LineFit* fit) {
  const int n = static_cast<int>(pts.size());
  if (n < 2) return false;
  // Centred normal equations of u = a + b y, y = v - v0.
  double sy = 0, su = 0;
  for (const auto& p : pts) {
    sy += p.y() - v0;
    su += p.x();
  }
  const double my = sy / n, mu = su / n;
  double syy = 0, syu = 0;
  for (const auto& p : pts) {
    const double dy = p.y() - v0 - my;
    syy += dy * dy;
    syu += dy * (p.x() - mu);
  }
  if (!(syy > 1e-9)) return false;
  const double b = syu / syy;
  const double a = mu - b * my;
  double rss = 0;
  for (const auto& p : pts) {
    const double r = p.x() - (a + b * (p.y() - v0));
    rss += r * r;
  }
  const double sigma2 = std::max(n > 2 ? rss / (n - 2) : 0.0, min_sigma * min_sigma);
  // cov(a, b) = sigma^2 (X^T X)^-1 for X = [1, y]; in centred form.
  const double var_b = sigma2 / syy;
  const double var_a = sigma2 / n + my * my * var_b;
  const double cov_ab = -my * var_b;
  const double dalpha_db = 1.0 / (1.0 + b * b);
  fit->line.alpha = std::atan(b);
  fit->line.beta = a;
  fit->covariance << dalpha_db * dalpha_db * var_b, dalpha_db * cov_ab, dalpha_db * cov_ab, var_a;
  fit->residual_rms_px = std::sqrt(rss / n);
  fit->inliers = n;
  fit->ok = std::isfinite(a) && std::isfinite(b);
  return fit->ok;
}

LineFit ransacLineFit(const std::vector<SearchRow>& rows_in, double v0, const RansacSettings& s,
                      std::mt19937& rng) {
  LineFit fit;
  std::vector<const SearchRow*> rows;
  rows.reserve(rows_in.size());
  int total_candidates = 0;
  for (const auto& r : rows_in)
    if (r.count > 0) {
      rows.push_back(&r);
      total_candidates += r.count;
    }
  const int n = static_cast<int>(rows.size());
  fit.rows_with_candidates = n;
  if (n < 2) return fit;

  std::uniform_int_distribution<int> pick_row(0, n - 1);
  double best_score = -1.0, best_a = 0.0, best_b = 0.0;
  int best_inliers = 0;
  int needed = s.max_iterations;
  const double log_fail = std::log(1.0 - s.confidence);
  auto evaluate = [&](double a, double b) {
    int inliers = 0;
    double dummy;
    for (const SearchRow* r : rows)
      if (closest(*r, a, b, v0, &dummy) <= s.threshold_px) ++inliers;
    const double off = std::min(1.0, std::abs(a - s.centre_beta) / s.preference_scale_px);
    const double score = inliers * (1.0 - s.preference * off);
    if (score > best_score) {
      best_score = score;
      best_a = a;
      best_b = b;
      best_inliers = inliers;
      // Probability that a random draw picks two inliers, counting the look-alike
      // candidates that share the rows.
      const double w = std::min(0.999, static_cast<double>(inliers) / total_candidates);
      const double p_clean = w * w;
      needed = p_clean > 0.0 ? static_cast<int>(std::ceil(log_fail / std::log(1.0 - p_clean)))
                             : s.max_iterations;
    }
  };
  // First hypothesis, not random: the line through each row's candidate nearest to the
  // search centre. When a parallel look-alike shares the rows, random pairs find the
  // tracked edge only with probability (1/candidates)^2 each; this one usually is it.
  {
    std::vector<Eigen::Vector2d> near;
    near.reserve(n);
    for (const SearchRow* r : rows) {
      double u = 0;
      closest(*r, s.centre_beta, s.centre_tan, v0, &u);
      near.emplace_back(u, r->v);
    }
    LineFit centre_fit;
    if (leastSquaresLine(near, v0, s.min_sigma_px, &centre_fit))
      evaluate(centre_fit.line.beta, std::tan(centre_fit.line.alpha));
  }
  int it = 0;
  for (; it < std::min(needed, s.max_iterations); ++it) {
    const int i = pick_row(rng);
    int j = pick_row(rng);
    if (j == i) j = (j + 1) % n;
    const SearchRow& r1 = *rows[i];
    const SearchRow& r2 = *rows[j];
    const double u1 = r1.u[std::uniform_int_distribution<int>(0, r1.count - 1)(rng)];
    const double u2 = r2.u[std::uniform_int_distribution<int>(0, r2.count - 1)(rng)];
    if (std::abs(r2.v - r1.v) < 1.0) continue;
    const double b = (u2 - u1) / (r2.v - r1.v);
    evaluate(u1 + b * (v0 - r1.v), b);
  }
  fit.iterations = it;
  if (best_inliers < 2) return fit;

  // Least squares on the inliers, then once more with the inliers of the refined line
  // (the two-sample hypothesis is noisier than the threshold).
  std::vector<Eigen::Vector2d> pts;
  pts.reserve(n);
  double a = best_a, b = best_b;
  for (int pass = 0; pass < 2; ++pass) {
    pts.clear();
    for (const SearchRow* r : rows) {
      double u = 0;
      if (closest(*r, a, b, v0, &u) <= s.threshold_px) pts.emplace_back(u, r->v);
    }
    LineFit refined;
    if (!leastSquaresLine(pts, v0, s.min_sigma_px, &refined)) break;
    refined.rows_with_candidates = n;
    refined.iterations = it;
    fit = refined;
    a = fit.line.beta;
    b = std::tan(fit.line.alpha);
  }
  return fit;
}

}  // namespace vision
}  // namespace pole_quad
