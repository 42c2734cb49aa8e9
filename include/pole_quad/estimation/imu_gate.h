// Per-sample plausibility of the IMU inputs the filters integrate (eq. 12's acceleration,
// eq. 4's Euler rates, eq. 19's attitude): absolute limits, and a spike check against the
// last accepted sample. A corrupted debug frame that slips through the MikroKopter link's
// 12-bit sum CRC (about 1e-4 of the frames at 1% corrupted bytes) is an isolated spike; it is
// refused and counted, and the filter coasts on the last accepted sample. A genuine step is
// accepted at its second sample, once two samples agree with each other.
#pragma once

#include "pole_quad/estimation/estimation_params.h"
#include "pole_quad/estimation/imu_sample.h"
#include "pole_quad/estimation/measurement_outcome.h"

namespace pole_quad {
namespace estimation {

class ImuGate {
 public:
  explicit ImuGate(const ImuGateParams& params = ImuGateParams()) : params_(params) {}
  void setParams(const ImuGateParams& params) { params_ = params; }
  const ImuGateParams& params() const { return params_; }

  // kAccepted, kNonFinite, kOutOfRange (beyond the absolute limits) or kGated (a spike against
  // the last accepted sample). A sample with the stamp of the previous one (the same sample
  // offered again at the next camera cycle) gets the previous decision and is not counted.
  Outcome check(const ImuSample& s);
  // The last sample accepted (valid once hasAccepted()).
  const ImuSample& lastAccepted() const { return anchor_; }
  bool hasAccepted() const { return have_anchor_; }
  const OutcomeCounters& counters() const { return counters_; }
  // Forgets the samples (not the counters), e.g. when the filter restarts.
  void reset();

 private:
  bool withinLimits(const ImuSample& s) const;
  bool consistent(const ImuSample& from, const ImuSample& to) const;

  ImuGateParams params_;
  bool have_anchor_ = false, have_candidate_ = false, have_last_ = false;
  ImuSample anchor_, candidate_;
  double last_stamp_s_ = 0.0;
  Outcome last_outcome_ = Outcome::kAccepted;
  OutcomeCounters counters_;
};

}  // namespace estimation
}  // namespace pole_quad
