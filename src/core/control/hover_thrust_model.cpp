#include "pole_quad/control/hover_thrust_model.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <set>

namespace pole_quad {
namespace control {

double hoverThrust(const HoverThrustParams& p, double v) {
  if (!std::isfinite(v)) v = p.min_voltage_v;  // a lost voltage reading: assume the worst
  v = std::max(p.min_voltage_v, std::min(p.max_voltage_v, v));
  return p.c0 + v * (p.c1 + v * (p.c2 + v * p.c3));
}

bool fitHoverThrust(const std::vector<double>& voltage, const std::vector<double>& thrust,
                    HoverThrustParams* out) {
  if (voltage.size() != thrust.size()) return false;
  std::set<double> distinct(voltage.begin(), voltage.end());
  if (distinct.size() < 4) return false;
  Eigen::MatrixXd A(voltage.size(), 4);
  Eigen::VectorXd b(voltage.size());
  for (size_t i = 0; i < voltage.size(); ++i) {
    const double v = voltage[i];
    A.row(i) << 1.0, v, v * v, v * v * v;
    b[i] = thrust[i];
  }
  // QR: the Vandermonde columns at 10-13 V are badly conditioned for normal equations.
  const Eigen::Vector4d c = A.colPivHouseholderQr().solve(b);
  if (!c.allFinite()) return false;
  out->c0 = c[0];
  out->c1 = c[1];
  out->c2 = c[2];
  out->c3 = c[3];
  out->min_voltage_v = *distinct.begin();
  out->max_voltage_v = *distinct.rbegin();
  return true;
}

}  // namespace control
}  // namespace pole_quad
