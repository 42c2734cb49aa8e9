// The estimator's line model h_cam (eq. 15-16) and its analytic Jacobian H_x (eq. 18):
// the two pole edges projected into the image, in (alpha, beta) form, as functions of
// the horizontal state (x, y, roll, pitch) with yaw given. Derivation: l ~ K^-T n with
// n = WRC^T w (pole_model.h), hence alpha = atan(-(fx/fy) n2/n1), beta = u0 - fx n3/n1;
// the chain rule through n gives H in closed form (tested against central differences).
#pragma once

#include <Eigen/Dense>
#include <array>

#include "pole_quad/geometry/camera_model.h"
#include "pole_quad/geometry/image_line.h"
#include "pole_quad/geometry/pole_model.h"

namespace pole_quad {
namespace geometry {

struct PoleView {
  std::array<ImageLine, 2> lines;  // left, right
  // d(alpha1, beta1, alpha2, beta2) / d(x, y, roll, pitch)
  Eigen::Matrix4d jacobian = Eigen::Matrix4d::Zero();
};

// Returns false when there is no valid view: camera inside the pole, pole behind the
// camera (n1 ~ 0 means an edge plane parallel to the image columns), non-finite input.
bool projectPoleEdges(const CameraIntrinsics& camera, const PoleParams& pole, double x_m,
                      double y_m, double roll_rad, double pitch_rad, double yaw_rad,
                      PoleView* view);

}  // namespace geometry
}  // namespace pole_quad
