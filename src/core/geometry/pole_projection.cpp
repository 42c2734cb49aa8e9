#include "pole_quad/geometry/pole_projection.h"

#include <cmath>

#include "pole_quad/geometry/rotations.h"

namespace pole_quad {
namespace geometry {

bool projectPoleEdges(const CameraIntrinsics& camera, const PoleParams& pole, double x, double y,
                      double roll, double pitch, double yaw, PoleView* view) {
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(roll) || !std::isfinite(pitch) ||
      !std::isfinite(yaw)) {
    return false;
  }
  std::array<EdgePlane, 2> planes;
  if (!poleEdgePlanes(pole, x, y, &planes)) return false;

  // WRC^T = BRC^T Rz^T Ry^T Rx^T and its derivatives in roll and pitch.
  const Eigen::Matrix3d rz_brc = rotZ(yaw) * bodyFromCamera();
  const Eigen::Matrix3d rx = rotX(roll), ry = rotY(pitch);
  const Eigen::Matrix3d rt = (rx * ry * rz_brc).transpose();
  const Eigen::Matrix3d drt_droll = (rotXDerivative(roll) * ry * rz_brc).transpose();
  const Eigen::Matrix3d drt_dpitch = (rx * rotYDerivative(pitch) * rz_brc).transpose();
  const double k = camera.fx / camera.fy;

  for (int i = 0; i < 2; ++i) {
    const EdgePlane& p = planes[i];
    // The viewing ray to the edge, (-w_y, w_x, 0), must point out of the front of the camera.
    if ((rt * Eigen::Vector3d(-p.w.y(), p.w.x(), 0.0)).z() <= 0.0) return false;
    const Eigen::Vector3d n = rt * p.w;
    // A vertical edge in front of the camera has n1 ~ |w|; n1 -> 0 means the edge lies
    // along the image rows or the pole is beside or behind the camera.
    if (std::abs(n.x()) < 1e-6 * n.norm()) return false;
    Eigen::Matrix<double, 3, 4> dn;
    dn.col(0) = rt * p.dw_dx;
    dn.col(1) = rt * p.dw_dy;
    dn.col(2) = drt_droll * p.w;
    dn.col(3) = drt_dpitch * p.w;

    const double ratio = -k * n.y() / n.x();
    view->lines[i].alpha = std::atan(ratio);
    view->lines[i].beta = camera.u0 - camera.fx * n.z() / n.x();

    const double dalpha_dratio = 1.0 / (1.0 + ratio * ratio);
    const Eigen::RowVector3d dalpha_dn =
        dalpha_dratio * Eigen::RowVector3d(k * n.y() / (n.x() * n.x()), -k / n.x(), 0.0);
    const Eigen::RowVector3d dbeta_dn(camera.fx * n.z() / (n.x() * n.x()), 0.0, -camera.fx / n.x());
    view->jacobian.row(2 * i) = dalpha_dn * dn;
    view->jacobian.row(2 * i + 1) = dbeta_dn * dn;
  }
  return true;
}

}  // namespace geometry
}  // namespace pole_quad
