// What the bridge does to each FlightCtrl sample before the filters see it: refuses implausible
// ones (saturated or corrupted analog values would drive the horizontal EKF and the altitude KF
// away), derives the nick/roll rates from successive angles when the firmware has no gyro
// channel for them, and decimates the sonar, which the FlightCtrl repeats in every D frame.
#pragma once

#include <array>
#include <cstdint>

#include "pole_quad/mikrokopter/flight_ctrl_sample.h"
#include "pole_quad/mikrokopter/mikrokopter_params.h"

namespace pole_quad {
namespace mikrokopter {

enum class SampleRejection : std::uint8_t {
  kNone = 0,
  kNonFinite,     // an angle or (with has_acc) an acceleration is NaN or infinite
  kAngle,         // |roll| or |pitch| beyond max_plausible_angle_rad
  kAcceleration,  // an axis beyond max_plausible_acc_mps2
};
constexpr int kSampleRejectionCount = 4;
const char* sampleRejectionName(SampleRejection r);

struct ConditionedSample {
  SampleRejection rejection = SampleRejection::kNone;
  bool accepted() const { return rejection == SampleRejection::kNone; }
  // With the roll and pitch rates filled in: measured where the sample has them (has_*_rate),
  // otherwise the Euler-angle rate from the previous accepted sample (close to the body rate
  // for the small angles of hover; 0 for the first sample or a step under 0.1 ms).
  FlightCtrlSample sample;
  bool roll_rate_derived = false, pitch_rate_derived = false;
  // The sonar reading is due for publication (has_altitude, and sonar decimation lets it pass).
  bool range_due = false;
};

struct SampleConditionerCounters {
  std::uint64_t accepted = 0;
  std::array<std::uint64_t, kSampleRejectionCount> rejected{};  // by SampleRejection
  std::uint64_t rejectedTotal() const;
  std::uint64_t ranges_due = 0, ranges_skipped = 0;  // sonar decimation
};

class SampleConditioner {
 public:
  explicit SampleConditioner(const SampleConditionerParams& p = SampleConditionerParams());
  void setParams(const SampleConditionerParams& p) { params_ = p; }
  const SampleConditionerParams& params() const { return params_; }

  // One sample stamped stamp_s (when the FlightCtrl sent it). A refused sample is dropped
  // whole (no IMU, no range) and leaves the rate derivation and sonar state as they were:
  // the filters coast on the next good one.
  ConditionedSample condition(const FlightCtrlSample& s, double stamp_s);
  const SampleConditionerCounters& counters() const { return counters_; }

 private:
  SampleRejection check(const FlightCtrlSample& s) const;
  bool rangeDue(const FlightCtrlSample& s, double stamp_s);

  SampleConditionerParams params_;
  bool have_prev_ = false;
  FlightCtrlSample prev_;
  double prev_stamp_s_ = 0.0;
  bool have_range_ = false;
  double last_range_m_ = 0.0, last_range_stamp_s_ = 0.0;
  SampleConditionerCounters counters_;
};

}  // namespace mikrokopter
}  // namespace pole_quad
