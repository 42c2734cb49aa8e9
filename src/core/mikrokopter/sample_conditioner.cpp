#include "pole_quad/mikrokopter/sample_conditioner.h"
#include "pole_quad/util/enum_name.h"

#include <array>
#include <cmath>

namespace pole_quad {
namespace mikrokopter {

const char* sampleRejectionName(SampleRejection r) {
  static constexpr std::array kNames = {"none", "non_finite", "angle", "acceleration"};
  static_assert(kNames.size() == util::enumCount(SampleRejection::kAcceleration),
                "a name per enumerator");
  return util::enumName(r, kNames);
}

std::uint64_t SampleConditionerCounters::rejectedTotal() const {
  std::uint64_t n = 0;
  for (std::uint64_t r : rejected) n += r;
  return n;
}

SampleConditioner::SampleConditioner(const SampleConditionerParams& p) : params_(p) {}

SampleRejection SampleConditioner::check(const FlightCtrlSample& s) const {
  const bool finite = std::isfinite(s.roll_rad) && std::isfinite(s.pitch_rad) &&
                      (!s.has_acc || (std::isfinite(s.acc_x_mps2) && std::isfinite(s.acc_y_mps2) &&
                                      std::isfinite(s.acc_z_mps2)));
  if (!finite) return SampleRejection::kNonFinite;
  // A limit that is itself NaN refuses everything, as the comparisons below are false.
  const double a = params_.max_plausible_angle_rad;
  if (!(std::fabs(s.roll_rad) <= a && std::fabs(s.pitch_rad) <= a)) return SampleRejection::kAngle;
  const double g = params_.max_plausible_acc_mps2;
  if (s.has_acc && !(std::fabs(s.acc_x_mps2) <= g && std::fabs(s.acc_y_mps2) <= g &&
                     std::fabs(s.acc_z_mps2) <= g)) {
    return SampleRejection::kAcceleration;
  }
  return SampleRejection::kNone;
}

bool SampleConditioner::rangeDue(const FlightCtrlSample& s, double stamp_s) {
  if (!s.has_altitude) return false;
  // The FlightCtrl repeats its held altitude channel in every D frame (61 Hz at 57600 baud)
  // while the sonar refreshes at about 20 Hz. A new echo changes the value; an unchanged value
  // is the held one repeated, passed on 1 / sonar_rate_hz after the last one, so the altitude
  // KF does not fuse one echo three times. sonar_rate_hz 0: every frame.
  const double rate = params_.sonar_rate_hz;
  const bool changed = !have_range_ || s.altitude_m != last_range_m_;
  const bool due =
      !have_range_ || rate <= 0.0 || stamp_s - last_range_stamp_s_ >= 1.0 / rate - 1e-4;
  if (!(rate <= 0.0 || changed || due)) {
    ++counters_.ranges_skipped;
    return false;
  }
  have_range_ = true;
  last_range_m_ = s.altitude_m;
  last_range_stamp_s_ = stamp_s;
  ++counters_.ranges_due;
  return true;
}

ConditionedSample SampleConditioner::condition(const FlightCtrlSample& s, double stamp_s) {
  ConditionedSample out;
  out.rejection = check(s);
  if (!out.accepted()) {
    ++counters_.rejected[static_cast<int>(out.rejection)];
    return out;
  }
  ++counters_.accepted;
  out.sample = s;
  const double dt = have_prev_ ? stamp_s - prev_stamp_s_ : 0.0;
  const auto derived = [dt](double angle, double prev_angle) {
    return dt > 1e-4 ? (angle - prev_angle) / dt : 0.0;
  };
  if (!s.has_roll_rate) {
    out.sample.roll_rate_radps = derived(s.roll_rad, prev_.roll_rad);
    out.roll_rate_derived = true;
  }
  if (!s.has_pitch_rate) {
    out.sample.pitch_rate_radps = derived(s.pitch_rad, prev_.pitch_rad);
    out.pitch_rate_derived = true;
  }
  prev_ = s;
  prev_stamp_s_ = stamp_s;
  have_prev_ = true;
  out.range_due = rangeDue(s, stamp_s);
  return out;
}

}  // namespace mikrokopter
}  // namespace pole_quad
