#include "pole_quad/geometry/pole_model.h"

#include <cmath>

namespace pole_quad {
namespace geometry {

bool poleEdgePlanes(const PoleParams& pole, double x, double y, std::array<EdgePlane, 2>* planes) {
  const double r = 0.5 * pole.diameter_m;
  const double d2 = x * x + y * y;
  if (!(r > 0.0) || !std::isfinite(d2) || d2 <= r * r * (1.0 + 1e-9)) return false;
  if (pole.edge_model == EdgeModel::kFixedSideLines) {
    // w = (P - c) x z with P = (0, -+r): w = (Py - y, x - Px, 0).
    for (int i = 0; i < 2; ++i) {
      const double py = (i == 0) ? -r : r;
      (*planes)[i].w = Eigen::Vector3d(py - y, x, 0.0);
      (*planes)[i].dw_dx = Eigen::Vector3d(0.0, 1.0, 0.0);
      (*planes)[i].dw_dy = Eigen::Vector3d(-1.0, 0.0, 0.0);
    }
    return true;
  }
  // Tangent rays leave the camera at gamma0 -+ delta, gamma0 the bearing of the axis and
  // delta = asin(r/d) the half-angle the pole subtends; w = (sin g, -cos g, 0) is the
  // ray direction rotated by -90 deg (unit scale: only its direction matters).
  const double d = std::sqrt(d2);
  const double gamma0 = std::atan2(-y, -x);
  const double delta = std::asin(r / d);
  const double dg0_dx = -y / d2, dg0_dy = x / d2;
  const double ddelta_dd = -r / (d * std::sqrt(d2 - r * r));
  const double ddelta_dx = ddelta_dd * x / d, ddelta_dy = ddelta_dd * y / d;
  for (int i = 0; i < 2; ++i) {
    const double sign = (i == 0) ? -1.0 : 1.0;
    const double g = gamma0 + sign * delta;
    const Eigen::Vector3d dw_dg(std::cos(g), std::sin(g), 0.0);
    (*planes)[i].w = Eigen::Vector3d(std::sin(g), -std::cos(g), 0.0);
    (*planes)[i].dw_dx = dw_dg * (dg0_dx + sign * ddelta_dx);
    (*planes)[i].dw_dy = dw_dg * (dg0_dy + sign * ddelta_dy);
  }
  return true;
}

bool poleEdgeLines(const PoleParams& pole, double x, double y, std::array<PluckerLine, 2>* lines) {
  const double r = 0.5 * pole.diameter_m;
  std::array<EdgePlane, 2> planes;
  if (!poleEdgePlanes(pole, x, y, &planes)) return false;
  for (int i = 0; i < 2; ++i) {
    Eigen::Vector3d point;
    if (pole.edge_model == EdgeModel::kFixedSideLines) {
      point = Eigen::Vector3d(0.0, i == 0 ? -r : r, 0.0);
    } else {
      // The tangent point is the foot of the perpendicular from the axis onto the plane.
      const Eigen::Vector3d nrm = planes[i].w.normalized();
      const double offset = nrm.dot(Eigen::Vector3d(x, y, 0.0));
      point = nrm * offset;
    }
    (*lines)[i] = PluckerLine::fromPoints(point, point + Eigen::Vector3d::UnitZ());
  }
  return true;
}

}  // namespace geometry
}  // namespace pole_quad
