// Image line in the non-singular (alpha, beta) form of DESIGN.md, eq. 9's intent:
// u(v) = beta + tan(alpha) (v - v0), alpha the angle from the image vertical [rad],
// beta the column at the principal-point row v0 [px]. Singular only for horizontal lines.
#pragma once

#include <Eigen/Dense>

namespace pole_quad {
namespace geometry {

struct ImageLine {
  double alpha = 0.0;  // [rad], in (-pi/2, pi/2)
  double beta = 0.0;   // [px]

  // Column of the line at image row v [px].
  double columnAt(double v, double v0) const;
  // Homogeneous line (l1, l2, l3), l1 u + l2 v + l3 = 0, scaled so that l1 = cos(alpha).
  Eigen::Vector3d homogeneous(double v0) const;
};

// From a homogeneous line (any scale or sign). Returns false for a horizontal line
// (|l1| tiny relative to |l2|) or non-finite input.
bool imageLineFromHomogeneous(const Eigen::Vector3d& l, double v0, ImageLine* out);

}  // namespace geometry
}  // namespace pole_quad
