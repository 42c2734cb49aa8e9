// Plucker lines (eq. 5) and their projection into the image (eq. 7).
// The 4x4 Plucker matrix L = A B^T - B A^T is the paper's form; the equivalent vector
// form (direction d, moment m = A x d) is what the estimator evaluates, because its
// projection l ~ K^-T WRC^T (m - c x d) costs a handful of multiplications.
#pragma once

#include <Eigen/Dense>

#include "pole_quad/geometry/camera_model.h"

namespace pole_quad {
namespace geometry {

struct PluckerLine {
  Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();  // d, not necessarily unit
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();      // m = point x d

  static PluckerLine fromPoints(const Eigen::Vector3d& a, const Eigen::Vector3d& b);
  // Eq. 5 with homogeneous points A~ = (a, 1), B~ = (b, 1).
  static Eigen::Matrix4d matrixFromPoints(const Eigen::Vector3d& a, const Eigen::Vector3d& b);
};

// Eq. 7: [l]x = C L C^T; returns l = (l1, l2, l3) with l1 u + l2 v + l3 = 0 (eq. 8).
Eigen::Vector3d projectPluckerMatrix(const Eigen::Matrix<double, 3, 4>& camera_matrix,
                                     const Eigen::Matrix4d& plucker_matrix);

// The same projection from the vector form; equal to eq. 7 up to scale and sign.
Eigen::Vector3d projectPluckerLine(const CameraIntrinsics& intrinsics, const CameraPose& pose,
                                   const PluckerLine& line);

}  // namespace geometry
}  // namespace pole_quad
