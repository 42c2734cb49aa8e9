#include "pole_quad/geometry/image_line.h"

#include <cmath>

namespace pole_quad {
namespace geometry {

double ImageLine::columnAt(double v, double v0) const { return beta + std::tan(alpha) * (v - v0); }

Eigen::Vector3d ImageLine::homogeneous(double v0) const {
  // u - tan(a) v + (tan(a) v0 - beta) = 0, multiplied by cos(a) to stay bounded.
  const double c = std::cos(alpha), s = std::sin(alpha);
  return Eigen::Vector3d(c, -s, s * v0 - c * beta);
}

bool imageLineFromHomogeneous(const Eigen::Vector3d& l, double v0, ImageLine* out) {
  if (!l.allFinite()) return false;
  const double scale = l.head<2>().norm();
  if (scale <= 0.0 || std::abs(l[0]) < 1e-9 * scale) return false;
  out->alpha = std::atan(-l[1] / l[0]);
  out->beta = -(l[1] * v0 + l[2]) / l[0];
  return std::isfinite(out->beta);
}

}  // namespace geometry
}  // namespace pole_quad
