#include "pole_quad/geometry/frame_conventions.h"

#include "pole_quad/geometry/rotations.h"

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

Eigen::Vector3d tiltAndHeadingFromWorldFromBody(const Eigen::Matrix3d& r) {
  // Rz(h) Rx(r) Ry(p) has third row (-cos r sin p, sin r, cos r cos p) and second column
  // (-sin h cos r, cos h cos r, sin r).
  const double cos_roll = std::hypot(r(2, 0), r(2, 2));
  const double roll = std::atan2(r(2, 1), cos_roll);
  const double pitch = std::atan2(-r(2, 0), r(2, 2));
  const double heading = cos_roll < 1e-8 ? 0.0 : std::atan2(-r(0, 1), r(1, 1));
  return Eigen::Vector3d(roll, pitch, heading);
}

Eigen::Matrix3d worldFromTiltAndHeading(double roll_rad, double pitch_rad, double heading_rad) {
  return rotZ(heading_rad) * rotX(roll_rad) * rotY(pitch_rad);
}

}  // namespace geometry
}  // namespace pole_quad
