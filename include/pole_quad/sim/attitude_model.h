// The FlightCtrl's closed attitude loop as identified in the paper, eq. 23: stick command
// (units, range about -700..700) -> pitch angle [rad], G(z) = 8.75e-5 z / (z^2 - 1.784 z + 0.804)
// at Ts = 0.0135 s (roll is the same by symmetry). Converted once to the continuous-time
// system whose zero-order-hold discretisation at Ts is exactly eq. 23, so it can be stepped at
// any dt (discretised exactly for each dt used).
//
// Eq. 23 is used AS PRINTED. Its step response has a 10-90% rise time of about 0.20 s, first
// reaches the final value at about 0.31 s and settles (2%) at about 0.53 s, not the 0.461 s
// rise and 0.8 s settling the paper's text states (its coefficients are rounded; the poles
// 0.892 +- 0.091j lie close to the unit circle). See DESIGN.md, "Known discrepancies".
#pragma once

#include <Eigen/Dense>

namespace pole_quad {
namespace sim {

struct AttitudeModelParams {
  double b0 = 8.75e-5;       // numerator gain [rad / stick unit]
  double a1 = -1.784;        // denominator z^1 coefficient [-]
  double a2 = 0.804;         // denominator z^0 coefficient [-]
  double sample_s = 0.0135;  // sample time of the identified model [s]
};

struct AttitudeOutput {
  double angle_rad = 0.0;
  double rate_radps = 0.0;  // d(angle)/dt of the continuous equivalent at the step's end
};

class AttitudeModel {
 public:
  // Throws std::invalid_argument if the model has a pole at z = 1 or on the negative real
  // axis (no real continuous equivalent) or sample_s <= 0.
  explicit AttitudeModel(const AttitudeModelParams& params = AttitudeModelParams());

  // At rest at angle_rad: the equilibrium held by the input angle_rad / dcGain().
  void reset(double angle_rad = 0.0);
  // Advances by dt_s with the input held constant over the step (zero-order hold). dt_s <= 0
  // or a non-finite input leaves the state unchanged and returns the current output.
  AttitudeOutput step(double dt_s, double input);

  AttitudeOutput output() const;
  double dcGain() const;  // [rad / stick unit], b0 / (1 + a1 + a2)
  const Eigen::Matrix2d& continuousA() const { return ac_; }
  const Eigen::Vector2d& continuousB() const { return bc_; }
  const AttitudeModelParams& params() const { return params_; }

 private:
  void discretise(double dt_s);

  AttitudeModelParams params_;
  Eigen::Matrix2d ac_;
  Eigen::Vector2d bc_;
  Eigen::RowVector2d c_;
  Eigen::Vector2d x_ = Eigen::Vector2d::Zero();
  double last_input_ = 0.0;
  double cached_dt_ = -1.0;
  Eigen::Matrix2d ad_;
  Eigen::Vector2d bd_;
};

}  // namespace sim
}  // namespace pole_quad
