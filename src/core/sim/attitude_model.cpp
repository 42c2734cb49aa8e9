#include "pole_quad/sim/attitude_model.h"

#include <cmath>
#include <stdexcept>

#include <unsupported/Eigen/MatrixFunctions>

namespace pole_quad {
namespace sim {

AttitudeModel::AttitudeModel(const AttitudeModelParams& p) : params_(p) {
  if (!(p.sample_s > 0.0)) throw std::invalid_argument("AttitudeModel: sample_s must be > 0");
  // Controllable canonical form of b0 z / (z^2 + a1 z + a2): y[k] = b0 x1[k].
  Eigen::Matrix2d ad;
  ad << -p.a1, -p.a2, 1.0, 0.0;
  const Eigen::Vector2d bd(1.0, 0.0);
  c_ << p.b0, 0.0;
  // A real logarithm exists for poles off the closed negative real axis; a pole at 1 would
  // make (Ad - I) singular.
  const Eigen::Vector2cd poles = ad.eigenvalues();
  for (int i = 0; i < 2; ++i) {
    const std::complex<double> z = poles(i);
    if (std::abs(z - 1.0) < 1e-12 || (std::abs(z.imag()) < 1e-12 && z.real() <= 0.0)) {
      throw std::invalid_argument("AttitudeModel: pole at z = 1 or on the negative real axis");
    }
  }
  ac_ = ad.log() / p.sample_s;
  // ZOH: Bd = Ac^-1 (Ad - I) Bc, and Ac commutes with Ad.
  bc_ = (ad - Eigen::Matrix2d::Identity()).partialPivLu().solve(ac_ * bd);
  reset(0.0);
}

double AttitudeModel::dcGain() const { return params_.b0 / (1.0 + params_.a1 + params_.a2); }

void AttitudeModel::reset(double angle_rad) {
  const double g = dcGain();
  last_input_ = (std::isfinite(angle_rad) && g != 0.0) ? angle_rad / g : 0.0;
  // Equilibrium of the continuous system: 0 = Ac x + Bc u.
  x_ = -ac_.partialPivLu().solve(bc_ * last_input_);
}

void AttitudeModel::discretise(double dt) {
  if (dt == cached_dt_) return;
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  m.topLeftCorner<2, 2>() = ac_ * dt;
  m.topRightCorner<2, 1>() = bc_ * dt;
  const Eigen::Matrix3d e = m.exp();
  ad_ = e.topLeftCorner<2, 2>();
  bd_ = e.topRightCorner<2, 1>();
  cached_dt_ = dt;
}

AttitudeOutput AttitudeModel::step(double dt, double input) {
  if (!(dt > 0.0) || !std::isfinite(dt) || !std::isfinite(input)) return output();
  discretise(dt);
  x_ = ad_ * x_ + bd_ * input;
  last_input_ = input;
  return output();
}

AttitudeOutput AttitudeModel::output() const {
  AttitudeOutput o;
  o.angle_rad = c_ * x_;
  o.rate_radps = c_ * (ac_ * x_ + bc_ * last_input_);
  return o;
}

}  // namespace sim
}  // namespace pole_quad
