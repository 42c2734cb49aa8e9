// Chi-square quantiles for innovation gating and for the NEES consistency band.
// Hand-written because the core links only Eigen and OpenCV: exact for 1 and 2 degrees of
// freedom (the gates), the Wilson-Hilferty cube-root approximation above that, within
// 0.5% of the exact quantile for dof >= 3 at p in [0.01, 0.999] (the NEES band).
#pragma once

namespace pole_quad {
namespace estimation {

// Inverse of the standard normal CDF, |error| < 1e-9 for p in (1e-12, 1 - 1e-12).
double normalQuantile(double p);

// x such that P(chi2_dof <= x) = p; p in (0, 1), dof >= 1.
double chiSquareQuantile(double p, int dof);

}  // namespace estimation
}  // namespace pole_quad
