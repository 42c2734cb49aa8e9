#include "pole_quad/geometry/rotations.h"

#include <cmath>

namespace pole_quad {
namespace geometry {

Eigen::Matrix3d rotX(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d r;
  r << 1, 0, 0, 0, c, -s, 0, s, c;
  return r;
}

Eigen::Matrix3d rotY(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d r;
  r << c, 0, s, 0, 1, 0, -s, 0, c;
  return r;
}

Eigen::Matrix3d rotZ(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d r;
  r << c, -s, 0, s, c, 0, 0, 0, 1;
  return r;
}

Eigen::Matrix3d rotXDerivative(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d r;
  r << 0, 0, 0, 0, -s, -c, 0, c, -s;
  return r;
}

Eigen::Matrix3d rotYDerivative(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d r;
  r << -s, 0, c, 0, 0, 0, -c, 0, -s;
  return r;
}

Eigen::Matrix3d worldFromBody(double roll, double pitch, double yaw) {
  return rotX(roll) * rotY(pitch) * rotZ(yaw);
}

Eigen::Matrix3d bodyFromCamera() {
  // Exact entries rather than products of cos(pi/2) ~ 6e-17.
  Eigen::Matrix3d r;
  r << 0, 0, 1, 1, 0, 0, 0, 1, 0;
  return r;
}

Eigen::Matrix3d worldFromCamera(double roll, double pitch, double yaw) {
  return worldFromBody(roll, pitch, yaw) * bodyFromCamera();
}

Eigen::Matrix3d eulerRateMatrix(double roll, double pitch) {
  const double sr = std::sin(roll), cr = std::cos(roll);
  const double tp = std::tan(pitch), cp = std::cos(pitch);
  Eigen::Matrix3d m;
  m << 1, sr * tp, cr * tp, 0, cr, -sr, 0, sr / cp, cr / cp;
  return m;
}

Eigen::Vector3d eulerRatesFromBodyRates(double roll, double pitch, const Eigen::Vector3d& w) {
  return eulerRateMatrix(roll, pitch) * w;
}

Eigen::Vector3d bodyRatesFromEulerRates(double roll, double pitch, const Eigen::Vector3d& rates) {
  return eulerRateMatrix(roll, pitch).inverse() * rates;
}

}  // namespace geometry
}  // namespace pole_quad
