// The pole: a vertical cylinder of known diameter whose axis is the W z-axis.
// Its two image edges are either the exact silhouette (the two generators tangent to
// the viewing rays from the camera centre) or the paper's approximation (two fixed
// vertical lines on the pole's sides at +-radius along W y, Fig. 5).
// At 1.2 m stand-off with a 0.15 m pole and fx = 270 px the two differ by 0.033 px per
// edge (asin vs atan of r/d: 1.22e-4 rad), below the tracker's noise; off-axis the
// fixed-line model also shifts the edges as the camera moves round the pole.
#pragma once

#include <Eigen/Dense>
#include <array>

#include "pole_quad/geometry/plucker_line.h"

namespace pole_quad {
namespace geometry {

enum class EdgeModel {
  kExactSilhouette,  // tangent generators, depend on the camera position
  kFixedSideLines,   // the paper's fixed lines at (0, -r) and (0, +r)
};

struct PoleParams {
  double diameter_m = 0.15;  // pole diameter [m]; must be > 0
  EdgeModel edge_model = EdgeModel::kExactSilhouette;
};

// For one edge, the horizontal vector w = (P - c) x z of the plane through the camera
// centre c and the edge (up to a positive scale), and its derivatives with respect to the
// camera's x and y. The image line is l ~ K^-T WRC^T w; z does not enter, which is why
// the camera cannot observe altitude from the two edges.
struct EdgePlane {
  Eigen::Vector3d w = Eigen::Vector3d::Zero();
  Eigen::Vector3d dw_dx = Eigen::Vector3d::Zero();
  Eigen::Vector3d dw_dy = Eigen::Vector3d::Zero();
};

// Edge planes for the left (index 0, smaller image column when facing the pole) and
// right edge, seen from a camera at horizontal position (x, y). Returns false when the
// camera is inside or on the cylinder, where no silhouette exists.
bool poleEdgePlanes(const PoleParams& pole, double camera_x_m, double camera_y_m,
                    std::array<EdgePlane, 2>* planes);

// The edges as Plucker lines, for rendering and for checking against eq. 7.
bool poleEdgeLines(const PoleParams& pole, double camera_x_m, double camera_y_m,
                   std::array<PluckerLine, 2>* lines);

}  // namespace geometry
}  // namespace pole_quad
