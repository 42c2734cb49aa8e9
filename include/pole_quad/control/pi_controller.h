// A PI(D-on-measurement) element with dt-based integration, output and integral limits,
// anti-windup by conditional integration and bumpless start (the discipline of
// hector_quadrotor's loops). Non-finite inputs leave the state untouched and return the last
// output.
#pragma once

namespace pole_quad {
namespace control {

struct PiGains {
  double kp = 0.0;
  double ki = 0.0;
  double kd = 0.0;              // on the measured rate, not on the error
  double output_limit = 1e9;    // |output| <= limit
  double integral_limit = 1e9;  // |ki * integral| <= limit
};

class PiController {
 public:
  using Gains = PiGains;

  explicit PiController(const Gains& gains = Gains()) : gains_(gains) {}
  void setGains(const Gains& gains) { gains_ = gains; }
  const Gains& gains() const { return gains_; }

  // Starts with the integral chosen so that the first output equals `output` for a zero
  // error (bumpless hand-over from another controller or from the pilot).
  void reset(double output = 0.0);

  // error: set-point minus measurement; rate: measured rate of the controlled quantity
  // (for the derivative term); dt > 0 [s]; feedforward: added to the output before the limit,
  // so the integral stops winding up when the sum saturates. Returns the limited output.
  double update(double error, double rate, double dt, double feedforward = 0.0);

  double integralTerm() const { return integral_term_; }
  double lastOutput() const { return last_output_; }

 private:
  Gains gains_;
  double integral_term_ = 0.0;  // ki * integral, kept in output units so gain changes don't jump
  double last_output_ = 0.0;
};

}  // namespace control
}  // namespace pole_quad
