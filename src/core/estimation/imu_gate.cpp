#include "pole_quad/estimation/imu_gate.h"

#include <cmath>

#include "pole_quad/estimation/time_policy.h"

namespace pole_quad {
namespace estimation {

void ImuGate::reset() { have_anchor_ = have_candidate_ = have_last_ = false; }

bool ImuGate::withinLimits(const ImuSample& s) const {
  const ImuGateParams& p = params_;
  return std::abs(s.attitude_rad[0]) <= p.max_abs_angle_rad &&
         std::abs(s.attitude_rad[1]) <= p.max_abs_angle_rad &&
         s.specific_force_mps2.cwiseAbs().maxCoeff() <= p.max_abs_specific_force_mps2 &&
         s.body_rates_radps.head<2>().cwiseAbs().maxCoeff() <= p.max_abs_rate_radps;
}

bool ImuGate::consistent(const ImuSample& a, const ImuSample& b) const {
  const ImuGateParams& p = params_;
  const double dt = std::abs(b.stamp_s - a.stamp_s);
  const double force_step = (b.specific_force_mps2 - a.specific_force_mps2).cwiseAbs().maxCoeff();
  const double angle_step =
      (b.attitude_rad.head<2>() - a.attitude_rad.head<2>()).cwiseAbs().maxCoeff();
  const double rate_step =
      (b.body_rates_radps.head<2>() - a.body_rates_radps.head<2>()).cwiseAbs().maxCoeff();
  return force_step <= p.max_force_step_mps2 + p.max_jerk_mps3 * dt &&
         angle_step <= p.max_angle_step_rad + p.max_abs_rate_radps * dt &&
         rate_step <= p.max_rate_step_radps + p.max_angular_accel_radps2 * dt;
}

Outcome ImuGate::check(const ImuSample& s) {
  if (have_last_ && std::abs(s.stamp_s - last_stamp_s_) <= kSameTimeS) return last_outcome_;
  Outcome o = Outcome::kAccepted;
  if (!s.finite()) {
    o = Outcome::kNonFinite;
  } else if (!params_.enabled) {
    o = Outcome::kAccepted;
  } else if (!withinLimits(s)) {
    o = Outcome::kOutOfRange;
  } else if (have_anchor_ && s.stamp_s - anchor_.stamp_s <= params_.max_anchor_age_s &&
             !consistent(anchor_, s)) {
    // A step away from the last accepted sample: genuine only if the previous refused sample
    // already showed it (two samples agreeing); otherwise it is a spike.
    o = have_candidate_ && consistent(candidate_, s) ? Outcome::kAccepted : Outcome::kGated;
  }
  if (o == Outcome::kAccepted) {
    anchor_ = s;
    have_anchor_ = true;
    have_candidate_ = false;
  } else if (o == Outcome::kGated) {
    candidate_ = s;
    have_candidate_ = true;
  }
  counters_.add(o);
  have_last_ = std::isfinite(s.stamp_s);
  last_stamp_s_ = s.stamp_s;
  last_outcome_ = o;
  return o;
}

}  // namespace estimation
}  // namespace pole_quad
