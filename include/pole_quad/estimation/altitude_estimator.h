// The altitude estimation cycle of section IV-B as it runs onboard, in replay and in the
// offline simulator: the KF (altitude_kf.h) and the decisions around it — each IMU sample
// predicts, each sonar echo corrects with the tilt of the IMU sample of its time, the filter
// starts at the first acceptable echo and restarts after a gap too long to predict over.
// Inputs are put in stamp order: an echo stamped after the last IMU sample waits for the IMU
// sample of its own stamp (the bridge publishes both from one FlightCtrl frame, on two topics
// that may arrive in either order), so the result does not depend on which arrived first.
#pragma once

#include <cstdint>
#include <deque>

#include "pole_quad/estimation/altitude_kf.h"
#include "pole_quad/estimation/estimation_params.h"
#include "pole_quad/estimation/imu_sample.h"

namespace pole_quad {
namespace estimation {

class AltitudeEstimator {
 public:
  struct Counters {
    std::uint64_t imu_samples = 0, echoes = 0;
    std::uint64_t echoes_without_imu = 0;  // before any IMU sample: no tilt to correct with
    std::uint64_t echoes_held = 0;         // waited for the IMU sample of their stamp
    std::uint64_t echoes_dropped = 0;      // held too many: the IMU stopped (oldest dropped)
    std::uint64_t initialisations = 0, restarts_after_gap = 0, published = 0;
  };

  // Every time the state moved: the stamp to publish it with [s] and the state then.
  struct Update {
    double stamp_s = 0.0;
    bool initialized = false;  // this update started the filter
    AltitudeKf::State x = AltitudeKf::State::Zero();
    AltitudeKf::Covariance P = AltitudeKf::Covariance::Identity();
  };

  explicit AltitudeEstimator(const AltitudeKfParams& params = AltitudeKfParams());

  // Takes effect at the next input, without a jump in the state.
  void setParams(const AltitudeKfParams& params);

  // Each returns the updates it made, oldest first (none, one, or more when held echoes are
  // fused behind an IMU sample).
  std::deque<Update> addImu(const ImuSample& s);
  // A raw sonar range along body z [m] (the KF applies the calibration).
  std::deque<Update> addSonar(double stamp_s, double raw_range_m);
  // Continue from a given estimate at time t (a replay joining a recorded flight).
  void startFrom(double t, const AltitudeKf::State& x, const AltitudeKf::Covariance& P);

  const AltitudeKf& filter() const { return kf_; }
  const AltitudeKfParams& params() const { return params_; }
  bool haveImu() const { return have_imu_; }
  const ImuSample& latestImu() const { return latest_imu_; }
  const Counters& counters() const { return counters_; }

  // Echoes held at most; beyond, the IMU has stopped and the oldest is dropped (counted).
  static constexpr std::size_t kMaxHeldEchoes = 8;

 private:
  struct Echo {
    double stamp_s;
    double raw_range_m;
  };
  void applyPendingParams();
  void fuseEcho(const Echo& e, std::deque<Update>* out);
  void emit(double stamp_s, bool initialized, std::deque<Update>* out);

  AltitudeKfParams params_;
  bool params_pending_ = false;
  AltitudeKf kf_;
  ImuSample latest_imu_;
  bool have_imu_ = false;
  std::deque<Echo> held_;
  Counters counters_;
};

}  // namespace estimation
}  // namespace pole_quad
