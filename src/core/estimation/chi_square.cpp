#include "pole_quad/estimation/chi_square.h"

#include <algorithm>
#include <cmath>

namespace pole_quad {
namespace estimation {

double normalQuantile(double p) {
  p = std::min(std::max(p, 1e-300), 1.0 - 1e-16);
  // Start from a logistic-style guess, then Newton on Phi(x) - p = 0 (Phi via erfc,
  // which stays accurate in both tails).
  double x = std::sqrt(2.0) * (p < 0.5 ? -1.0 : 1.0) *
             std::sqrt(-std::log(4.0 * std::min(p, 1.0 - p) * (1.0 - std::min(p, 1.0 - p))));
  for (int i = 0; i < 60; ++i) {
    const double cdf = 0.5 * std::erfc(-x / std::sqrt(2.0));
    const double pdf = std::exp(-0.5 * x * x) / std::sqrt(2.0 * M_PI);
    if (pdf <= 0.0) break;
    const double step = (cdf - p) / pdf;
    x -= step;
    if (std::abs(step) < 1e-13) break;
  }
  return x;
}

double chiSquareQuantile(double p, int dof) {
  if (!(p > 0.0 && p < 1.0) || dof < 1) return std::nan("");
  if (dof == 1) {  // square of a standard normal, exact
    const double z = normalQuantile(0.5 * (1.0 + p));
    return z * z;
  }
  if (dof == 2) return -2.0 * std::log(1.0 - p);  // exponential distribution, exact
  const double k = dof;
  const double z = normalQuantile(p);
  const double c = 1.0 - 2.0 / (9.0 * k) + z * std::sqrt(2.0 / (9.0 * k));
  return k * c * c * c;
}

}  // namespace estimation
}  // namespace pole_quad
