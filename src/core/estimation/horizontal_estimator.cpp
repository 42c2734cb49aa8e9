#include <array>

#include "pole_quad/estimation/horizontal_estimator.h"
#include "pole_quad/util/enum_name.h"

namespace pole_quad {
namespace estimation {

HorizontalEstimator::HorizontalEstimator(const HorizontalEkfParams& ekf,
                                         const HorizontalCycleParams& cycle)
    : ekf_params_(ekf), cycle_params_(cycle), ekf_(ekf) {}

void HorizontalEstimator::setParams(const HorizontalEkfParams& ekf,
                                    const HorizontalCycleParams& cycle) {
  ekf_params_ = ekf;
  cycle_params_ = cycle;
  params_pending_ = true;
}

void HorizontalEstimator::applyPendingParams() {
  if (!params_pending_) return;
  ekf_.setParams(ekf_params_);
  params_pending_ = false;
}

void HorizontalEstimator::addImu(const ImuSample& s) {
  ++counters_.imu_samples;
  recent_.push_back(s);
  // The filter does not estimate yaw; the line update takes the IMU's only on request (the
  // paper holds the heading facing the pole, and a magnetometer yaw near a steel pole is poor).
  if (!cycle_params_.use_imu_yaw) recent_.back().attitude_rad.z() = 0.0;
  if (recent_.size() > kKeptImuSamples) recent_.pop_front();
  have_imu_ = true;
}

const ImuSample& HorizontalEstimator::imuFor(double frame_stamp_s) const {
  if (cycle_params_.imu_delay_s <= 0.0) return recent_.back();
  const double latest_allowed_s = frame_stamp_s - cycle_params_.imu_delay_s;
  for (auto it = recent_.rbegin(); it != recent_.rend(); ++it) {
    if (it->stamp_s <= latest_allowed_s) return *it;
  }
  return recent_.front();
}

HorizontalEstimator::FrameResult HorizontalEstimator::addFrame(const LineMeasurement& z,
                                                               bool have_lines) {
  ++counters_.frames;
  applyPendingParams();
  FrameResult r;
  if (!have_imu_) {
    ++counters_.frames_without_imu;
    r.outcome = FrameOutcome::kNoImu;
    return r;
  }
  const double t = z.stamp_s;
  frame_imu_ = imuFor(t);
  if (cycle_params_.imu_delay_s > 0.0 && frame_imu_.stamp_s > t - cycle_params_.imu_delay_s) {
    ++counters_.frames_with_recent_imu;
  }
  if (have_lines) {
    last_lines_s_ = t;
    have_lines_stamp_ = true;
  }
  if (ekf_.initialized() && !have_lines && have_lines_stamp_ &&
      t - last_lines_s_ > cycle_params_.reinit_after_lost_s) {
    // Coasting on the IMU alone drifts without bound: start again from the next lines.
    ekf_.reset();
    ++counters_.restarts_after_lost;
    r.restarted_after_lost = true;
    r.lost_for_s = t - last_lines_s_;
  }
  if (!ekf_.initialized()) {
    if (!have_lines) {
      r.outcome = FrameOutcome::kWaitingForLines;
      return r;
    }
    if (!ekf_.initializeFromLines(z, frame_imu_)) {
      ++counters_.init_failures;
      r.outcome = FrameOutcome::kInitFailed;
      return r;
    }
    ++counters_.initialisations;
    ++counters_.published;
    r.outcome = FrameOutcome::kInitialized;
    return r;
  }
  r.cycle = ekf_.step(t, frame_imu_, have_lines ? &z : nullptr, cycle_params_.fuse_imu_attitude);
  if (r.cycle.predict == Outcome::kOutOfRange) {
    ekf_.reset();
    ++counters_.restarts_after_gap;
    r.outcome = FrameOutcome::kGapRestart;
    return r;
  }
  if (r.cycle.predict != Outcome::kAccepted) {
    r.outcome = FrameOutcome::kRefused;
    return r;
  }
  ++counters_.published;
  r.outcome = FrameOutcome::kStepped;
  return r;
}

void HorizontalEstimator::startFrom(double t, const HorizontalEkf::State& x,
                                    const HorizontalEkf::Covariance& P) {
  applyPendingParams();
  ekf_.initialize(t, x, P);
  last_lines_s_ = t;
  have_lines_stamp_ = true;
}

const char* frameOutcomeName(HorizontalEstimator::FrameOutcome o) {
  static constexpr std::array kNames = {"no_imu",      "waiting_for_lines", "init_failed",
                                        "initialized", "stepped",           "gap_restart",
                                        "refused"};
  static_assert(kNames.size() == util::enumCount(HorizontalEstimator::FrameOutcome::kRefused),
                "a name per enumerator");
  return util::enumName(o, kNames);
}

}  // namespace estimation
}  // namespace pole_quad
