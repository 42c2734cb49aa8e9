#include "pole_quad/geometry/frame_conventions.h"

#include <cmath>

namespace pole_quad {
namespace geometry {

Eigen::Matrix3d paperToRep() { return Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal(); }

Eigen::Vector3d vectorToRep(const Eigen::Vector3d& v) { return paperToRep() * v; }
Eigen::Vector3d vectorToPaper(const Eigen::Vector3d& v) { return paperToRep() * v; }

Eigen::Matrix3d rotationToRep(const Eigen::Matrix3d& r) { return paperToRep() * r * paperToRep(); }
Eigen::Matrix3d rotationToPaper(const Eigen::Matrix3d& r) { return rotationToRep(r); }

Eigen::Matrix3d covarianceToRep(const Eigen::Matrix3d& p) {
  return paperToRep() * p * paperToRep();
}
Eigen::Matrix3d covarianceToPaper(const Eigen::Matrix3d& p) { return covarianceToRep(p); }

Eigen::Vector3d eulerFromWorldFromBody(const Eigen::Matrix3d& r) {
  const double cos_pitch = std::hypot(r(1, 2), r(2, 2));
  const double pitch = std::atan2(r(0, 2), cos_pitch);
  if (cos_pitch < 1e-8) return Eigen::Vector3d(std::atan2(r(2, 1), r(1, 1)), pitch, 0.0);
  return Eigen::Vector3d(std::atan2(-r(1, 2), r(2, 2)), pitch, std::atan2(-r(0, 1), r(0, 0)));
}

}  // namespace geometry
}  // namespace pole_quad
