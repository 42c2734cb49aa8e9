// RANSAC line fit (vision/ransac_line_fit.h): recovers a line through outliers and
// look-alike candidates, its covariance matches the scatter of repeated fits, and too few
// rows give no fit rather than a made-up one.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "pole_quad/vision/ransac_line_fit.h"

using namespace pole_quad::vision;

namespace {
std::vector<SearchRow> makeRows(double beta, double tan_a, double v0, double sigma,
                                double outlier_fraction, std::mt19937& rng,
                                bool look_alike = true) {
  std::normal_distribution<double> noise(0.0, sigma);
  std::uniform_real_distribution<double> uni(0.0, 1.0), off(-12.0, 12.0);
  std::vector<SearchRow> rows;
  for (int k = 0; k < 60; ++k) {
    SearchRow r;
    r.v = 2 + (k + 0.5) * 236.0 / 60.0;
    const double u = beta + tan_a * (r.v - v0);
    if (uni(rng) < outlier_fraction) {
      r.u[r.count++] = u + off(rng);  // the true edge missed: only clutter in this row
    } else {
      r.u[r.count++] = u + noise(rng);
      if (look_alike) r.u[r.count++] = u + 6.0 + noise(rng);  // a parallel look-alike edge
    }
    rows.push_back(r);
  }
  return rows;
}
}  // namespace

TEST(RansacLineFit, RecoversLineThroughOutliers) {
  std::mt19937 rng(1);
  RansacSettings s;
  s.centre_beta = 100.0;
  s.preference = 0.3;
  const double v0 = 120.0;
  const auto rows = makeRows(100.3, 0.05, v0, 0.05, 0.3, rng);
  const LineFit fit = ransacLineFit(rows, v0, s, rng);
  ASSERT_TRUE(fit.ok);
  EXPECT_NEAR(fit.line.beta, 100.3, 0.03);
  EXPECT_NEAR(fit.line.alpha, std::atan(0.05), 5e-4);
  EXPECT_GE(fit.inliers, 30);
  EXPECT_LE(fit.inliers, 52);  // not the outlier rows
  EXPECT_LE(fit.iterations, 500);
}

TEST(RansacLineFit, CovarianceMatchesScatter) {
  std::mt19937 rng(2);
  RansacSettings s;
  s.centre_beta = 50.0;
  const double v0 = 120.0;
  double sb = 0, sa = 0, pb = 0, pa = 0;
  const int runs = 300;
  for (int r = 0; r < runs; ++r) {
    const auto rows = makeRows(50.0, -0.1, v0, 0.08, 0.0, rng, false);
    const LineFit fit = ransacLineFit(rows, v0, s, rng);
    ASSERT_TRUE(fit.ok);
    sb += std::pow(fit.line.beta - 50.0, 2);
    sa += std::pow(fit.line.alpha - std::atan(-0.1), 2);
    pb += fit.covariance(1, 1);
    pa += fit.covariance(0, 0);
  }
  // Predicted and observed variances agree within 30% (300 runs: +-8% one sigma; the
  // 0.3 px threshold trims the noise tails, so the prediction errs a little high).
  EXPECT_NEAR(sb / pb, 1.0, 0.3);
  EXPECT_NEAR(sa / pa, 1.0, 0.3);
}

TEST(RansacLineFit, TooFewRowsGiveNoFit) {
  std::mt19937 rng(3);
  std::vector<SearchRow> rows(1);
  rows[0].v = 10;
  rows[0].u[0] = 5;
  rows[0].count = 1;
  EXPECT_FALSE(ransacLineFit(rows, 120.0, RansacSettings(), rng).ok);
  EXPECT_FALSE(ransacLineFit({}, 120.0, RansacSettings(), rng).ok);
  // Rows without candidates (a black frame) do not count.
  std::vector<SearchRow> empty(60);
  EXPECT_FALSE(ransacLineFit(empty, 120.0, RansacSettings(), rng).ok);
}
