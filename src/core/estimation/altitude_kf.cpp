#include "pole_quad/estimation/altitude_kf.h"

#include <cmath>

#include "pole_quad/estimation/chi_square.h"
#include "pole_quad/estimation/kalman_update.h"
#include "pole_quad/estimation/time_policy.h"
#include "pole_quad/geometry/rotations.h"

namespace pole_quad {
namespace estimation {

AltitudeKf::AltitudeKf(const AltitudeKfParams& params) { setParams(params); }

void AltitudeKf::setParams(const AltitudeKfParams& params) {
  params_ = params;
  imu_gate_.setParams(params.imu_gate);
  gate1_ = chiSquareQuantile(params_.gate_probability, 1);
}

void AltitudeKf::initialize(double t, const State& x, const Covariance& P) {
  time_ = t;
  x_ = x;
  P_ = 0.5 * (P + P.transpose());
  last_accel_ = 0.0;
  initialized_ = true;
}

bool AltitudeKf::initializeFromSonar(double t, double raw, double roll, double pitch) {
  const double h = heightFromSonar(raw, roll, pitch);
  if (!std::isfinite(h) || !std::isfinite(t)) {
    sonar_counters_.add(std::isfinite(raw) ? Outcome::kOutOfRange : Outcome::kNonFinite);
    return false;
  }
  Covariance P = Covariance::Zero();
  P(0, 0) = params_.sonar_sigma_m * params_.sonar_sigma_m;
  P(1, 1) = params_.initial_velocity_sigma_mps * params_.initial_velocity_sigma_mps;
  initialize(t, State(-h, 0.0), P);
  sonar_counters_.add(Outcome::kAccepted);
  return true;
}

double AltitudeKf::worldAccelZ(const ImuSample& imu, double roll, double pitch) const {
  // z row of WRB = Rx Ry Rz: yaw does not enter it.
  const Eigen::Vector3d row = (geometry::rotX(roll) * geometry::rotY(pitch)).row(2);
  const Eigen::Vector3d f = geometry::rotZ(imu.attitude_rad[2]) * imu.specific_force_mps2;
  return row.dot(f) + params_.gravity_mps2;
}

double AltitudeKf::heightFromSonar(double raw, double roll, double pitch) const {
  if (!std::isfinite(raw) || !std::isfinite(roll) || !std::isfinite(pitch)) return std::nan("");
  const double range = params_.sonar_scale * raw + params_.sonar_offset_m;
  if (range < params_.sonar_min_range_m || range > params_.sonar_max_range_m) return std::nan("");
  if (std::abs(roll) > params_.max_tilt_rad || std::abs(pitch) > params_.max_tilt_rad) {
    return std::nan("");
  }
  return range * std::cos(roll) * std::cos(pitch);
}

Outcome AltitudeKf::predict(double t, const ImuSample& imu, double roll, double pitch) {
  last_imu_outcome_ = imu_gate_.check(imu);
  if (!imu.finite() || !std::isfinite(roll) || !std::isfinite(pitch)) {
    predict_counters_.add(Outcome::kNonFinite);
    return Outcome::kNonFinite;
  }
  if (last_imu_outcome_ != Outcome::kAccepted) {
    // Refused (counted by the gate): coast on the last accepted acceleration.
    return predict(t, last_accel_);
  }
  return predict(t, worldAccelZ(imu, roll, pitch));
}

Outcome AltitudeKf::predict(double t, double accel) {
  const double dt = t - time_;
  const Outcome o = classifyTimeStep(initialized_, std::isfinite(t) && std::isfinite(accel), dt,
                                     params_.max_predict_dt_s);
  predict_counters_.add(o);
  if (o != Outcome::kAccepted) return o;
  last_accel_ = accel;
  if (dt <= kSameTimeS) return o;
  // Eq. 22.
  Eigen::Matrix2d A;
  A << 1.0, dt, 0.0, 1.0;
  const Eigen::Vector2d B(0.5 * dt * dt, dt);
  x_ = A * x_ + B * accel;  // eq. 21
  const double qa = params_.accel_noise_density * params_.accel_noise_density;
  const double qv = params_.velocity_random_walk * params_.velocity_random_walk;
  Eigen::Matrix2d Q;
  Q << qa * dt * dt * dt / 3.0, qa * dt * dt / 2.0, qa * dt * dt / 2.0, qa * dt + qv * dt;
  P_ = A * P_ * A.transpose() + Q;
  time_ = t;
  return o;
}

Outcome AltitudeKf::updateSonar(double t, double raw, double roll, double pitch) {
  Outcome o = Outcome::kAccepted;
  if (!initialized_) {
    o = Outcome::kNotInitialized;
  } else if (!std::isfinite(t) || !std::isfinite(raw) || !std::isfinite(roll) ||
             !std::isfinite(pitch)) {
    o = Outcome::kNonFinite;
  } else if (t < time_ - kSameTimeS) {
    o = Outcome::kStale;
  }
  double h = std::nan("");
  if (o == Outcome::kAccepted) {
    h = heightFromSonar(raw, roll, pitch);
    if (!std::isfinite(h)) o = Outcome::kOutOfRange;
  }
  if (o == Outcome::kAccepted && t > time_ + kSameTimeS) o = predict(t, last_accel_);
  if (o == Outcome::kAccepted) {
    const Eigen::Matrix<double, 1, 2> H(1.0, 0.0);
    const Eigen::Matrix<double, 1, 1> R(params_.sonar_sigma_m * params_.sonar_sigma_m);
    const Eigen::Matrix<double, 1, 1> innovation(-h - x_[0]);
    o = kalmanUpdate<2, 1>(&x_, &P_, innovation, H, R, gate1_).outcome;
  }
  sonar_counters_.add(o);
  return o;
}

}  // namespace estimation
}  // namespace pole_quad
