// Vertical Kalman filter of section IV-B: state W[z, vz] (z down, so z = -height),
// driven by the IMU's z-acceleration rotated into W with the estimated roll and pitch
// (eq. 12, eq. 21-22) and corrected by the 20 Hz down-facing sonar (H = [1 0]).
// Sonar echoes outside the sensor's range, at too steep a tilt, non-finite, or beyond the
// innovation gate are refused and counted. Time policy as in time_policy.h:
// anything stamped before the filter's time is refused as kStale. IMU samples pass an ImuGate
// (imu_gate.h): a refused one is counted (imuCounters) and the filter predicts with the last
// accepted acceleration.
#pragma once

#include <Eigen/Dense>

#include "pole_quad/estimation/estimation_params.h"
#include "pole_quad/estimation/imu_gate.h"
#include "pole_quad/estimation/imu_sample.h"
#include "pole_quad/estimation/measurement_outcome.h"

namespace pole_quad {
namespace estimation {

class AltitudeKf {
 public:
  using State = Eigen::Vector2d;  // [z_m, vz_mps], W z-down
  using Covariance = Eigen::Matrix2d;

  explicit AltitudeKf(const AltitudeKfParams& params = AltitudeKfParams());
  void setParams(const AltitudeKfParams& params);
  const AltitudeKfParams& params() const { return params_; }

  void initialize(double t, const State& x, const Covariance& P);
  // Starts from the first acceptable echo, at rest.
  bool initializeFromSonar(double t, double raw_range_m, double roll_rad, double pitch_rad);
  void reset() { initialized_ = false; }
  bool initialized() const { return initialized_; }

  // Eq. 21-22 with the vertical acceleration in W [m/s^2, positive down].
  Outcome predict(double t, double accel_z_world_mps2);
  // Same, with the acceleration from an IMU sample rotated by the given attitude; a sample the
  // IMU gate refuses predicts with the last accepted acceleration instead (still kAccepted).
  Outcome predict(double t, const ImuSample& imu, double roll_rad, double pitch_rad);
  // Sonar range along body z (raw, before calibration) [m].
  Outcome updateSonar(double t, double raw_range_m, double roll_rad, double pitch_rad);

  // Vertical acceleration in W from the IMU's specific force (eq. 12, z row).
  double worldAccelZ(const ImuSample& imu, double roll_rad, double pitch_rad) const;
  // Height above flat ground from a raw sonar range, or NaN when the echo is unusable.
  double heightFromSonar(double raw_range_m, double roll_rad, double pitch_rad) const;

  double time() const { return time_; }
  const State& state() const { return x_; }
  const Covariance& covariance() const { return P_; }
  const OutcomeCounters& predictCounters() const { return predict_counters_; }
  const OutcomeCounters& sonarCounters() const { return sonar_counters_; }
  // Every IMU sample offered to predict(t, imu, ...): accepted or why refused.
  const OutcomeCounters& imuCounters() const { return imu_gate_.counters(); }
  // The gate's verdict on the last sample offered.
  Outcome lastImuOutcome() const { return last_imu_outcome_; }

 private:
  AltitudeKfParams params_;
  bool initialized_ = false;
  double time_ = 0.0;
  double last_accel_ = 0.0;
  State x_ = State::Zero();
  Covariance P_ = Covariance::Identity();
  double gate1_ = 0.0;
  OutcomeCounters predict_counters_, sonar_counters_;
  ImuGate imu_gate_;
  Outcome last_imu_outcome_ = Outcome::kAccepted;
};

}  // namespace estimation
}  // namespace pole_quad
