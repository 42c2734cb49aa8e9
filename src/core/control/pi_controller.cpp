#include "pole_quad/control/pi_controller.h"

#include <algorithm>
#include <cmath>

namespace pole_quad {
namespace control {

namespace {
double clampAbs(double v, double limit) { return std::max(-limit, std::min(limit, v)); }
}  // namespace

void PiController::reset(double output) {
  integral_term_ = clampAbs(output, gains_.integral_limit);
  last_output_ = clampAbs(output, gains_.output_limit);
}

double PiController::update(double error, double rate, double dt, double feedforward) {
  if (!std::isfinite(error) || !std::isfinite(rate) || !std::isfinite(dt) || dt <= 0.0 ||
      !std::isfinite(feedforward)) {
    return last_output_;
  }
  const double p_and_d = feedforward + gains_.kp * error - gains_.kd * rate;
  const double candidate = clampAbs(integral_term_ + gains_.ki * error * dt, gains_.integral_limit);
  const double raw = p_and_d + candidate;
  const double out = clampAbs(raw, gains_.output_limit);
  // Conditional integration: while the output is saturated, the integral may only move
  // back out of saturation. (Back-calculation of the integral to the limit, tried first,
  // leaves it wound the opposite way after a large step and holds an offset for seconds.)
  double integral = candidate;
  if (raw != out && (candidate - integral_term_) * (raw - out) > 0.0) integral = integral_term_;
  integral_term_ = integral;
  last_output_ = out;
  return out;
}

}  // namespace control
}  // namespace pole_quad
