// Horizontal-plane EKF of section IV-A: state W[x, y, vx, vy, roll, pitch] (eq. 10),
// constant-acceleration process driven by the IMU's acceleration rotated into W and its
// Euler rates (eq. 11-13), measurements the two tracked pole edges through the Plucker
// projection (eq. 14-18, analytic Jacobian) and the IMU attitude (eq. 19-20).
//
// Beyond the paper: the FlightCtrl's angle error b = [b_roll, b_pitch] is two more states
// (first-order Gauss-Markov, fc_attitude_bias_*). roll and pitch are the true angles, the ones
// eq. 12 rotates the accelerometer with and the line model sees; the FC reports angle + b +
// white noise. Eq. 19 treated the FC error as white and fused the same sample at every frame,
// so pitch, which the edges pin only weakly at 1.2 m, followed the FC error and g*sin(error)
// of false acceleration went into the velocity. The lines pin roll and pitch, the FC sample
// their sum, so b is learned while the edges are fused and held (not learned) without them.
//
// Time policy (time_policy.h, shared with the altitude KF): the filter holds the time of
// its state. predict(t) moves it forward; an update stamped later than the state first
// predicts with the last input; a measurement or prediction stamped earlier than the
// state is refused and counted as kStale, never applied as if current. At 100 Hz a late frame is
// worth less than the bookkeeping of re-propagation; the counter shows whether the transport
// reorders. IMU samples pass an ImuGate (imu_gate.h) first: a refused one is counted (imuCounters)
// and the filter predicts with the last accepted sample instead. step() restarts the filter from
// the lines when both edges have been gated for reinit_after_gated_s (reinitializations()).
#pragma once

#include <Eigen/Dense>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "pole_quad/estimation/estimation_params.h"
#include "pole_quad/estimation/imu_gate.h"
#include "pole_quad/estimation/imu_sample.h"
#include "pole_quad/estimation/measurement_outcome.h"
#include "pole_quad/geometry/image_line.h"

namespace pole_quad {
namespace estimation {

// The two tracked edges of one frame (left, right), in (alpha, beta) form.
struct LineMeasurement {
  double stamp_s = 0.0;
  std::array<geometry::ImageLine, 2> lines;
  // Tracker covariances of (alpha, beta) [rad^2, rad px; rad px, px^2]; used only when
  // HorizontalEkfParams::use_tracker_covariance is set.
  std::array<Eigen::Matrix2d, 2> covariance = {Eigen::Matrix2d::Identity(),
                                               Eigen::Matrix2d::Identity()};
  std::array<bool, 2> valid = {true, true};
};

class HorizontalEkf {
 public:
  enum Index { kX = 0, kY, kVx, kVy, kRoll, kPitch, kBiasRoll, kBiasPitch };
  static constexpr int kStateSize = 8;
  // The six of eq. 10 (what a FilterState from before the bias states carries).
  static constexpr int kPhysicalStateSize = 6;
  using State = Eigen::Matrix<double, kStateSize, 1>;
  using Covariance = Eigen::Matrix<double, kStateSize, kStateSize>;
  using PhysicalState = Eigen::Matrix<double, kPhysicalStateSize, 1>;
  using PhysicalCovariance = Eigen::Matrix<double, kPhysicalStateSize, kPhysicalStateSize>;
  // The states' names with their units, in Index order (FilterState.names).
  static const std::vector<std::string>& stateNames();
  // b_k of eq. 10: [ax_W, ay_W, roll_rate, pitch_rate].
  using Input = Eigen::Vector4d;

  explicit HorizontalEkf(const HorizontalEkfParams& params = HorizontalEkfParams());

  // New parameters apply from the next call (no jump in the state).
  void setParams(const HorizontalEkfParams& params);
  const HorizontalEkfParams& params() const { return params_; }

  void initialize(double t, const State& x, const Covariance& P);
  // From the six states of eq. 10; b starts at its prior (zero, fc_attitude_bias_sigma_rad).
  void initializePhysical(double t, const PhysicalState& x, const PhysicalCovariance& P);
  // Initial x, y from the two edges by Gauss-Newton on h_cam (the bootstrap's "pinhole
  // model" step), attitude from the IMU, velocity zero. False if the lines admit no pose.
  bool initializeFromLines(const LineMeasurement& z, const ImuSample& imu);
  void reset();
  bool initialized() const { return initialized_; }

  // Eq. 10-13 with b_k from an IMU sample (eq. 12 and eq. 4, evaluated at the estimated
  // roll and pitch, the sample's yaw), including the input's dependence on the attitude
  // in the transition Jacobian.
  Outcome predict(double t, const ImuSample& imu);
  // Eq. 10-13 with a given input (no attitude dependence).
  Outcome predict(double t, const Input& b);

  // Eq. 14-18, each edge its own 2-D update with its own gate. yaw_rad: heading, which
  // the filter does not estimate (the paper's assumption: controlled independently).
  std::array<Outcome, 2> updateLines(const LineMeasurement& z, double yaw_rad);
  // Eq. 19-20 with the FC's error: z = angle + b + white (imu_attitude_sigma_rad). b is held
  // (zero gain) when no edge has been accepted for bias_learning_without_lines_s.
  Outcome updateAttitude(double t, double roll_rad, double pitch_rad);

  // The paper's synchronous cycle at a camera frame: predict to the frame's stamp with
  // the most recent IMU sample, fuse the lines (none when the frame is missing: an
  // IMU-only step) and the IMU attitude, each FC sample's once (by its stamp): at 100 Hz
  // frames and a 61 Hz FlightCtrl the same sample would otherwise be fused ~1.6 times.
  struct CycleResult {
    Outcome predict = Outcome::kAccepted;
    std::array<Outcome, 2> lines = {Outcome::kNotInitialized, Outcome::kNotInitialized};
    Outcome attitude = Outcome::kNotInitialized;
    Outcome imu = Outcome::kAccepted;  // the IMU gate's verdict on latest_imu
    bool reinitialized = false;        // restarted from these lines (both edges gated too long)
    bool attitude_reanchored = false;  // roll, pitch reset to the IMU's (attitude gated too long)
    bool attitude_already_fused = false;  // latest_imu's attitude was fused at an earlier frame
  };
  CycleResult step(double t, const ImuSample& latest_imu, const LineMeasurement* lines,
                   bool fuse_imu_attitude = true);

  double time() const { return time_; }
  const State& state() const { return x_; }
  const Covariance& covariance() const { return P_; }
  const OutcomeCounters& predictCounters() const { return predict_counters_; }
  const OutcomeCounters& lineCounters() const { return line_counters_; }
  const OutcomeCounters& attitudeCounters() const { return attitude_counters_; }
  // Every IMU sample offered to predict(t, imu) (once per stamp): accepted or why refused.
  const OutcomeCounters& imuCounters() const { return imu_gate_.counters(); }
  // Restarts from the lines after persistent gating (step()).
  std::uint64_t reinitializations() const { return reinitializations_; }
  // Roll and pitch reset to the IMU's after the attitude update stayed gated (step()).
  std::uint64_t attitudeReanchors() const { return attitude_reanchors_; }
  // Frames whose IMU sample's attitude had been fused already (not fused again).
  std::uint64_t attitudeRepeats() const { return attitude_repeats_; }
  // Attitude updates that left b as it was (no edge accepted for bias_learning_without_lines_s).
  std::uint64_t biasHeldUpdates() const { return bias_held_updates_; }
  // The last prediction's transition Jacobian (identity before the first).
  const Covariance& lastTransition() const { return last_transition_; }
  // NIS of the last accepted update of each edge (for consistency checks).
  const std::array<double, 2>& lastLineNis() const { return last_line_nis_; }

 private:
  Outcome propagate(double t, const Input& b, const Eigen::Matrix<double, 4, 6>& db_dx);
  Input input(const ImuSample& imu, Eigen::Matrix<double, 4, 6>* db_dx) const;
  Outcome bringTo(double t);
  void updateGates();
  // b at its prior, correlated with roll and pitch as after taking the FC's angles for them.
  void resetBias(bool correlate_with_attitude);

  HorizontalEkfParams params_;
  bool initialized_ = false;
  double time_ = 0.0;
  State x_ = State::Zero();
  Covariance P_ = Covariance::Identity();
  Input last_input_ = Input::Zero();
  double gate2_ = 0.0;  // chi-square threshold, 2 dof
  OutcomeCounters predict_counters_, line_counters_, attitude_counters_;
  std::array<double, 2> last_line_nis_ = {0.0, 0.0};
  ImuGate imu_gate_;
  Outcome last_imu_outcome_ = Outcome::kAccepted;
  bool gating_ = false;  // both edges gated since gated_since_s_
  double gated_since_s_ = 0.0;
  std::uint64_t reinitializations_ = 0;
  bool attitude_gating_ = false;  // the attitude update gated since attitude_gated_since_s_
  double attitude_gated_since_s_ = 0.0;
  std::uint64_t attitude_reanchors_ = 0;
  double last_attitude_sample_s_ = -1e300;  // stamp of the FC sample fused last (step())
  double last_lines_accepted_s_ = 0.0;
  std::uint64_t attitude_repeats_ = 0;
  std::uint64_t bias_held_updates_ = 0;
  Covariance last_transition_ = Covariance::Identity();
};

}  // namespace estimation
}  // namespace pole_quad
