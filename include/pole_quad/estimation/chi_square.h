// Chi-square quantiles for innovation gating and for the NEES consistency band.
// Hand-written (Wilson-Hilferty cube-root approximation, exact for 2 degrees of freedom)
// because the core links only Eigen and OpenCV; WH is within 0.6% of the exact quantile
// for dof >= 1 at p in [0.01, 0.999], far finer than any gate needs.
#pragma once

namespace pole_quad {
namespace estimation {

// Inverse of the standard normal CDF, |error| < 1e-9 for p in (1e-12, 1 - 1e-12).
double normalQuantile(double p);

// x such that P(chi2_dof <= x) = p; p in (0, 1), dof >= 1.
double chiSquareQuantile(double p, int dof);

}  // namespace estimation
}  // namespace pole_quad
