// One coherent simulated world for the software-in-the-loop flight (launch/sim.launch): the
// quadrotor plant (eq. 23 attitude, white disturbance, battery), the FlightCtrl's IMU and the
// sonar (sensor_models.h), the front camera (pole_renderer.h) at the true pose, the RC pilot
// (sil_pilot.h) who flies whenever external control is off, and the Vicon system (sil_vicon.h);
// plus the camera and IMU faults. No ROS, no clock: time is passed in as seconds.
// The ground is at height 0 (W z = 0): a vehicle reaching it stops there, level and still, and
// every such step is counted (stats().ground_contacts): the plant itself has no ground.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <random>

#include "pole_quad/geometry/image_line.h"
#include "pole_quad/mikrokopter/flight_ctrl_sample.h"
#include "pole_quad/mikrokopter/messages.h"
#include "pole_quad/sim/lens_distortion.h"
#include "pole_quad/sim/pole_renderer.h"
#include "pole_quad/sim/quadrotor_plant.h"
#include "pole_quad/sim/sensor_models.h"
#include "pole_quad/sim/sil_params.h"
#include "pole_quad/sim/sil_pilot.h"
#include "pole_quad/sim/sil_vicon.h"

namespace pole_quad {
namespace sim {

struct SilImage {
  double stamp_s = 0.0;                      // exposure instant [s]
  cv::Mat image;                             // CV_8UC1, the camera's size
  std::array<geometry::ImageLine, 2> truth;  // exact edges at the exposure (if pole_visible)
  bool pole_visible = false;                 // the pole was rendered and both edges cross the image
  bool blanked = false;                      // a black frame (fault "blank_camera")
  bool occluded = false;                     // rendered without the pole (fault "occlude")
  bool frozen = false;      // the previous picture again, fresh stamp (fault "freeze_camera")
  bool distractor = false;  // a near-side distractor band drawn in (fault "distractor_edge")
};

struct SilWorldStats {
  std::uint64_t steps = 0;
  std::uint64_t images = 0, images_blanked = 0, images_occluded = 0;
  std::uint64_t frames_dropped = 0, frames_delayed = 0;  // decisions taken by the caller's asks
  std::uint64_t samples = 0, absurd_samples = 0;
  std::uint64_t spike_samples = 0;       // fault "imu_spike": plausible-looking corrupted samples
  std::uint64_t hand_backs = 0;          // external -> pilot transitions
  std::uint64_t non_finite_inputs = 0;   // ExternControl values refused (none expected)
  std::uint64_t ground_contacts = 0;     // steps ending at or below the ground (a crash)
  std::uint64_t images_frozen = 0;       // fault "freeze_camera": stale pictures, fresh stamps
  std::uint64_t images_distracted = 0;   // fault "distractor_edge"
  std::uint64_t imu_frozen_samples = 0;  // fault "freeze_imu": the last sample repeated
  std::uint64_t rc_takeovers = 0;        // fault "rc_takeover": the pilot's switch turned off
  std::uint64_t drift_blackouts = 0;     // fault "drift_blackout": blackouts begun
};

// An autopilot's attitude set-point (sim::SimulatedMavlinkAutopilot in OFFBOARD): roll and
// pitch relative to the heading (the paper's eq. 1 with yaw 0), a yaw rate, normalised thrust.
struct AttitudeTargetInput {
  double roll_rad = 0.0;
  double pitch_rad = 0.0;
  double yaw_rate_radps = 0.0;  // not flown: the plant holds yaw at zero, as the paper assumes
  double thrust = 0.5;          // normalised collective [0..1]
};

class SilWorld {
 public:
  SilWorld(const SilWorldParams& params, std::uint32_t seed);

  // Hover at position_m (paper's W, z down) at time t_s; the pilot holds it there.
  void reset(const Eigen::Vector3d& position_m, double t_s);

  // The FlightCtrl's latest ExternControl frame (applied while external control is active).
  void setExternControl(const mikrokopter::ExternControl& e);
  // Instead of ExternControl: an autopilot's attitude target, applied while external control is
  // active and replacing the pilot's sticks (PX4's OFFBOARD ignores them; no stock-firmware
  // mixing). Once set, the world flies attitude targets until setExternControl is called.
  void setAttitudeTarget(const AttitudeTargetInput& a);
  const AttitudeTargetInput& attitudeTarget() const { return attitude_target_; }
  // Advances to t_s (non-decreasing) in steps of at most params.step_s. external_active: the
  // FlightCtrl applies the ExternControl (mixed with the pilot's sticks as the stock firmware
  // does, params.external_adds_to_sticks) while the pilot's RC switch is on; else the pilot's
  // sticks alone.
  void step(double t_s, bool external_active);

  // The newest sonar reading (0 = no echo) and when it was taken (-1: none yet).
  double sonarRange() const { return sonar_raw_m_; }
  double sonarTime() const { return sonar_t_; }
  // What the FlightCtrl reports in its D frame now: the IMU model's attitude, rates and
  // specific force (mean acceleration since the previous sample, like the accelerometer's
  // anti-aliasing filter), the last sonar reading (20 Hz, 0 = no echo), battery, throttle.
  mikrokopter::FlightCtrlSample flightCtrlSample();
  // The camera frame exposed now, at the true pose (with the camera faults applied).
  SilImage renderImage();
  // The next Vicon sample deliverable by now, if any.
  bool pollVicon(ViconPose* out) { return vicon_.poll(t_, out); }

  // --- faults; times are world seconds
  void blankCamera(double duration_s) { blank_until_s_ = t_ + duration_s; }
  void occludePole(double duration_s) { occlude_until_s_ = t_ + duration_s; }
  void setFrameDropFraction(double f) { drop_fraction_ = clamp01(f); }
  void setFrameDelayMax(double max_s) { delay_max_s_ = max_s > 0.0 ? max_s : 0.0; }
  void injectAbsurdImu(int n_samples) { absurd_pending_ += n_samples > 0 ? n_samples : 0; }
  // The next n samples carry what a corrupted debug frame that passed the 12-bit sum CRC looks
  // like: +3 g on acc nick and +256 counts (0.45 rad) on the nick angle, inside the bridge's
  // 4 g / 80 deg limits (fault_imu_spike).
  void injectImuSpike(int n_samples) { spike_pending_ += n_samples > 0 ? n_samples : 0; }
  // The camera keeps delivering its last picture (a hung USB transfer re-sent by the driver)
  // with fresh stamps, for duration_s.
  void freezeCamera(double duration_s) { freeze_camera_until_s_ = t_ + duration_s; }
  // The FlightCtrl's sample stops changing (a frozen sensor board or filter): every D frame
  // repeats the last sample, for duration_s.
  void freezeImu(double duration_s) { freeze_imu_until_s_ = t_ + duration_s; }
  // A dark band beside the pole's near-side edge in every frame for duration_s
  // (drawDistractorBand, pole_renderer.h).
  void showDistractor(double duration_s) { distractor_until_s_ = t_ + duration_s; }
  // The RC pilot takes over: he turns the external-control switch off (the FlightCtrl then
  // ignores ExternControl), flies the vehicle to where it was when he took it, and after
  // duration_s turns the switch on again (the computer gets it back if it still commands).
  void rcTakeover(double duration_s);
  // A shove towards the pole axis (kDriftShoveMps2, which the accelerometer feels) until the
  // vehicle closes on the axis at speed_mps (at most kDriftShoveMaxS), then black frames for
  // blackout_s: the camera lost while drifting towards the pole. The onset (the shove's end)
  // is kept for scoring: the closest approach afterwards against the distance then.
  void driftBlackout(double speed_mps, double blackout_s);
  static constexpr double kDriftShoveMps2 = 0.5, kDriftShoveMaxS = 1.0;
  bool driftShoving() const { return drift_shoving_; }
  double driftOnsetTime() const { return drift_onset_t_; }  // -1: none yet
  double driftOnsetDistance() const { return drift_onset_distance_m_; }
  double driftOnsetSpeed() const { return drift_onset_speed_mps_; }  // towards the axis
  bool rcSwitchOn() const { return t_ >= rc_off_until_s_; }
  bool cameraFrozen() const { return t_ < freeze_camera_until_s_; }
  bool imuFrozen() const { return t_ < freeze_imu_until_s_; }
  bool distractorShown() const { return t_ < distractor_until_s_; }
  // Fault "fc_attitude_bias": a constant error on the FlightCtrl's reported roll and pitch
  // (a mis-trimmed or mis-calibrated FC), on top of its wandering error [rad].
  void setFcAttitudeBias(double roll_rad, double pitch_rad) {
    fc_attitude_bias_ = Eigen::Vector2d(roll_rad, pitch_rad);
  }
  const Eigen::Vector2d& fcAttitudeBias() const { return fc_attitude_bias_; }
  // Draws whether the next frame is dropped, and its delivery delay [s] (0 when off).
  bool drawFrameDropped();
  double drawFrameDelayS();
  bool cameraBlanked() const { return t_ < blank_until_s_; }
  bool poleOccluded() const { return t_ < occlude_until_s_; }
  double frameDropFraction() const { return drop_fraction_; }
  double frameDelayMaxS() const { return delay_max_s_; }
  int absurdImuPending() const { return absurd_pending_; }
  int imuSpikePending() const { return spike_pending_; }

  double time() const { return t_; }
  const PlantState& truth() const { return plant_.state(); }
  bool externalActive() const { return external_active_; }
  // Touched the ground within the last 50 ms (the plant's vertical noise lifts it off by
  // micrometres between contacts).
  bool onGround() const { return t_ - ground_contact_t_ < 0.05; }
  const StickCommand& appliedSticks() const { return applied_; }
  const SilPilot& pilot() const { return pilot_; }
  const SilVicon& vicon() const { return vicon_; }
  const PoleRenderer& renderer() const { return renderer_; }
  const SilWorldStats& stats() const { return stats_; }
  const SilWorldParams& params() const { return p_; }
  double stickPerRadian() const { return plant_.stickPerRadian(); }

 private:
  static double clamp01(double f) { return f < 0.0 ? 0.0 : (f > 1.0 ? 1.0 : f); }
  StickCommand externSticks() const;
  StickCommand attitudeTargetSticks() const;

  SilWorldParams p_;
  QuadrotorPlant plant_;
  SensorModels sensors_;
  LensPostProcess lens_;  // camera.distortion: frames through that lens (before renderer_)
  PoleRenderer renderer_;
  SilPilot pilot_;
  SilVicon vicon_;
  std::mt19937 rng_;
  std::uniform_real_distribution<double> u01_{0.0, 1.0};
  double t_ = 0.0;
  bool external_active_ = false;
  mikrokopter::ExternControl extern_;
  AttitudeTargetInput attitude_target_;
  bool fly_attitude_target_ = false;  // the external input is attitude_target_, not extern_
  StickCommand applied_;
  Eigen::Vector3d accel_integral_ = Eigen::Vector3d::Zero();  // sum of a dt since the sample
  double accel_time_s_ = 0.0;
  Eigen::Vector3d attitude_error_ = Eigen::Vector3d::Zero();  // roll, pitch, yaw [rad]
  double attitude_error_t_ = 0.0;
  std::normal_distribution<double> n01_{0.0, 1.0};
  double next_sonar_s_ = 0.0;
  double sonar_raw_m_ = 0.0;
  double sonar_t_ = -1.0;
  double blank_until_s_ = -1e9, occlude_until_s_ = -1e9;
  double drop_fraction_ = 0.0, delay_max_s_ = 0.0;
  int absurd_pending_ = 0;
  int spike_pending_ = 0;
  Eigen::Vector2d fc_attitude_bias_ = Eigen::Vector2d::Zero();
  double ground_contact_t_ = -1e9;
  double freeze_camera_until_s_ = -1e9, freeze_imu_until_s_ = -1e9;
  double distractor_until_s_ = -1e9, rc_off_until_s_ = -1e9;
  bool drift_shoving_ = false;
  double drift_speed_mps_ = 0.0, drift_blackout_s_ = 0.0, drift_shove_until_s_ = -1e9;
  double drift_onset_t_ = -1.0, drift_onset_distance_m_ = 0.0, drift_onset_speed_mps_ = 0.0;
  cv::Mat last_image_;
  std::array<geometry::ImageLine, 2> last_truth_;
  bool last_visible_ = false;
  mikrokopter::FlightCtrlSample last_sample_;
  bool have_sample_ = false;
  SilWorldStats stats_;
};

}  // namespace sim
}  // namespace pole_quad
