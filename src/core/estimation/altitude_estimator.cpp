#include "pole_quad/estimation/altitude_estimator.h"

#include "pole_quad/estimation/time_policy.h"

namespace pole_quad {
namespace estimation {

AltitudeEstimator::AltitudeEstimator(const AltitudeKfParams& params)
    : params_(params), kf_(params) {}

void AltitudeEstimator::setParams(const AltitudeKfParams& params) {
  params_ = params;
  params_pending_ = true;
}

void AltitudeEstimator::applyPendingParams() {
  if (!params_pending_) return;
  kf_.setParams(params_);
  params_pending_ = false;
}

void AltitudeEstimator::fuseEcho(const Echo& e, std::deque<Update>* out) {
  const double roll = latest_imu_.attitude_rad.x(), pitch = latest_imu_.attitude_rad.y();
  if (kf_.updateSonar(e.stamp_s, e.raw_range_m, roll, pitch) == Outcome::kAccepted) {
    emit(e.stamp_s, false, out);
  }
}

void AltitudeEstimator::emit(double stamp_s, bool initialized, std::deque<Update>* out) {
  Update u;
  u.stamp_s = stamp_s;
  u.initialized = initialized;
  u.x = kf_.state();
  u.P = kf_.covariance();
  out->push_back(u);
  ++counters_.published;
}

std::deque<AltitudeEstimator::Update> AltitudeEstimator::addImu(const ImuSample& s) {
  std::deque<Update> out;
  ++counters_.imu_samples;
  applyPendingParams();
  // Echoes from between the previous sample and this one: with the previous sample's tilt.
  while (have_imu_ && !held_.empty() && held_.front().stamp_s < s.stamp_s - kSameTimeS) {
    fuseEcho(held_.front(), &out);
    held_.pop_front();
  }
  latest_imu_ = s;
  have_imu_ = true;
  if (!kf_.initialized()) return out;
  const Outcome o = kf_.predict(s.stamp_s, s, s.attitude_rad.x(), s.attitude_rad.y());
  if (o == Outcome::kOutOfRange) {
    // A gap too long to integrate over: restart from the next echo.
    kf_.reset();
    held_.clear();
    ++counters_.restarts_after_gap;
    return out;
  }
  if (o == Outcome::kAccepted) emit(s.stamp_s, false, &out);
  // Echoes of this sample's own stamp come after it: the same order whichever topic won.
  while (!held_.empty() && held_.front().stamp_s <= s.stamp_s + kSameTimeS) {
    fuseEcho(held_.front(), &out);
    held_.pop_front();
  }
  return out;
}

std::deque<AltitudeEstimator::Update> AltitudeEstimator::addSonar(double stamp_s,
                                                                  double raw_range_m) {
  std::deque<Update> out;
  ++counters_.echoes;
  applyPendingParams();
  if (!have_imu_) {
    ++counters_.echoes_without_imu;  // the tilt correction needs the attitude
    return out;
  }
  if (!kf_.initialized()) {
    const double roll = latest_imu_.attitude_rad.x(), pitch = latest_imu_.attitude_rad.y();
    if (kf_.initializeFromSonar(stamp_s, raw_range_m, roll, pitch)) {
      ++counters_.initialisations;
      emit(stamp_s, true, &out);
    }
    return out;
  }
  // Newer than the last IMU sample (finite stamps only: the KF counts a NaN as non-finite).
  if (stamp_s > latest_imu_.stamp_s + kSameTimeS) {
    ++counters_.echoes_held;
    held_.push_back({stamp_s, raw_range_m});
    if (held_.size() > kMaxHeldEchoes) {
      held_.pop_front();
      ++counters_.echoes_dropped;
    }
    return out;
  }
  fuseEcho({stamp_s, raw_range_m}, &out);
  return out;
}

void AltitudeEstimator::startFrom(double t, const AltitudeKf::State& x,
                                  const AltitudeKf::Covariance& P) {
  applyPendingParams();
  kf_.initialize(t, x, P);
  held_.clear();
}

}  // namespace estimation
}  // namespace pole_quad
