#include "pole_quad/geometry/camera_model.h"

#include <cmath>

namespace pole_quad {
namespace geometry {

Eigen::Matrix3d CameraIntrinsics::K() const {
  Eigen::Matrix3d k;
  k << fx, 0, u0, 0, fy, v0, 0, 0, 1;
  return k;
}

bool CameraIntrinsics::valid() const {
  return std::isfinite(fx) && std::isfinite(fy) && fx > 0 && fy > 0 && width > 0 && height > 0 &&
         u0 >= 0 && u0 <= width && v0 >= 0 && v0 <= height &&
         std::isfinite(distortion.k1 + distortion.k2 + distortion.p1 + distortion.p2 +
                       distortion.k3);
}

CameraIntrinsics CameraIntrinsics::scaled(int new_width, int new_height) const {
  CameraIntrinsics c = *this;
  const double sx = static_cast<double>(new_width) / width;
  const double sy = static_cast<double>(new_height) / height;
  c.fx *= sx;
  c.u0 *= sx;
  c.fy *= sy;
  c.v0 *= sy;
  c.width = new_width;
  c.height = new_height;
  return c;
}

Eigen::Matrix<double, 3, 4> cameraMatrix(const CameraIntrinsics& intrinsics,
                                         const CameraPose& pose) {
  // xi_C^-1 = [R^T, -R^T c; 0 1]; P0 = [I | 0] keeps its top three rows.
  Eigen::Matrix<double, 3, 4> extrinsic;
  const Eigen::Matrix3d rt = pose.world_from_camera.transpose();
  extrinsic.leftCols<3>() = rt;
  extrinsic.col(3) = -rt * pose.position_m;
  return intrinsics.K() * extrinsic;
}

bool projectPoint(const CameraIntrinsics& intrinsics, const CameraPose& pose,
                  const Eigen::Vector3d& world_point_m, Eigen::Vector2d* pixel) {
  const Eigen::Vector3d pc = pose.world_from_camera.transpose() * (world_point_m - pose.position_m);
  if (pc.z() <= 1e-9) return false;
  *pixel << intrinsics.fx * pc.x() / pc.z() + intrinsics.u0,
      intrinsics.fy * pc.y() / pc.z() + intrinsics.v0;
  return true;
}

}  // namespace geometry
}  // namespace pole_quad
