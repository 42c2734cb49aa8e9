#include "pole_quad/geometry/plucker_line.h"

namespace pole_quad {
namespace geometry {

PluckerLine PluckerLine::fromPoints(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  PluckerLine l;
  l.direction = b - a;
  l.moment = a.cross(l.direction);
  return l;
}

Eigen::Matrix4d PluckerLine::matrixFromPoints(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  Eigen::Vector4d ah, bh;
  ah << a, 1.0;
  bh << b, 1.0;
  return ah * bh.transpose() - bh * ah.transpose();
}

Eigen::Vector3d projectPluckerMatrix(const Eigen::Matrix<double, 3, 4>& c,
                                     const Eigen::Matrix4d& plucker) {
  const Eigen::Matrix3d s = c * plucker * c.transpose();
  // [l]x = [[0, -l3, l2], [l3, 0, -l1], [-l2, l1, 0]]
  return Eigen::Vector3d(s(2, 1), s(0, 2), s(1, 0));
}

Eigen::Vector3d projectPluckerLine(const CameraIntrinsics& intrinsics, const CameraPose& pose,
                                   const PluckerLine& line) {
  // Normal of the plane through the camera centre and the line, in camera coordinates;
  // the image line in pixels is K^-T times it.
  const Eigen::Vector3d n =
      pose.world_from_camera.transpose() * (line.moment - pose.position_m.cross(line.direction));
  return intrinsics.K().transpose().inverse() * n;
}

}  // namespace geometry
}  // namespace pole_quad
