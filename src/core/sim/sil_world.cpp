#include "pole_quad/sim/sil_world.h"

#include <algorithm>
#include <cmath>

#include "pole_quad/mikrokopter/command_conversion.h"

namespace pole_quad {
namespace sim {

namespace mk = pole_quad::mikrokopter;

namespace {
constexpr double kTwoPi = 6.283185307179586;

// The sensor models without their white attitude noise: the world adds its own, correlated.
ImuModelParams withoutWhiteAttitude(ImuModelParams p, double correlation_s) {
  if (correlation_s > 0.0) p.attitude_sigma_rad = p.yaw_sigma_rad = 0.0;
  return p;
}
}  // namespace

SilWorld::SilWorld(const SilWorldParams& params, std::uint32_t seed)
    : p_(params),
      plant_(params.plant, seed * 7919u + 1u),
      sensors_(withoutWhiteAttitude(params.imu, params.attitude_error_correlation_s), params.sonar,
               params.plant.battery, params.plant.gravity_mps2, seed * 104729u + 3u),
      lens_(params.camera),
      renderer_(lens_.renderCamera(), params.pole, params.render, seed),
      pilot_(params.pilot, params.plant),
      vicon_(params.vicon, seed * 15485863u + 5u),
      rng_(seed * 2654435761u + 7u) {
  reset(p_.start_position_m, 0.0);
}

void SilWorld::reset(const Eigen::Vector3d& position_m, double t_s) {
  plant_.reset(position_m, t_s);
  t_ = t_s;
  pilot_ = SilPilot(p_.pilot, p_.plant);
  pilot_.setTarget(position_m);
  pilot_.takeOver(t_s);
  rc_off_until_s_ = -1e9;
  external_active_ = false;
  applied_ = StickCommand();
  applied_.thrust = pilot_.step(t_s, p_.step_s, plant_.state(), plant_.stickPerRadian()).thrust;
  accel_integral_.setZero();
  accel_time_s_ = 0.0;
  attitude_error_t_ = t_s;
  const double ss = p_.imu.attitude_sigma_rad, sy = p_.imu.yaw_sigma_rad;
  attitude_error_ = p_.attitude_error_correlation_s > 0.0
                        ? Eigen::Vector3d(ss * n01_(rng_), ss * n01_(rng_), sy * n01_(rng_))
                        : Eigen::Vector3d::Zero();
  next_sonar_s_ = t_s;
  sonar_raw_m_ = 0.0;
  sonar_t_ = -1.0;
}

void SilWorld::driftBlackout(double speed_mps, double blackout_s) {
  drift_shoving_ = speed_mps > 0.0;
  drift_speed_mps_ = speed_mps;
  drift_blackout_s_ = std::max(0.0, blackout_s);
  drift_shove_until_s_ = t_ + kDriftShoveMaxS;
  if (!drift_shoving_) plant_.setExternalAccel(Eigen::Vector2d::Zero());
}

void SilWorld::rcTakeover(double duration_s) {
  rc_off_until_s_ = t_ + std::max(0.0, duration_s);
  pilot_.setTarget(plant_.state().position_m);
  ++stats_.rc_takeovers;
}

void SilWorld::setExternControl(const mk::ExternControl& e) {
  extern_ = e;
  fly_attitude_target_ = false;
}

void SilWorld::setAttitudeTarget(const AttitudeTargetInput& a) {
  attitude_target_ = a;
  fly_attitude_target_ = true;
}

StickCommand SilWorld::attitudeTargetSticks() const {
  // Eq. 23 is the closed attitude loop of the FlightCtrl; here it stands for the autopilot's
  // attitude controller: an angle target becomes the stick input whose steady state is that
  // angle (stickPerRadian = 1 / DC gain), so the target is reached with eq. 23's dynamics.
  // The thrust is the plant's normalised throttle as it is: thrust = k V^2 u is linear in u at
  // a given voltage, as PX4's normalised collective thrust is (no thrust curve), and the
  // battery's sag is left to the controller's hover-thrust model, as on the MikroKopter path.
  StickCommand s;
  s.roll_stick = attitude_target_.roll_rad * plant_.stickPerRadian();
  s.pitch_stick = attitude_target_.pitch_rad * plant_.stickPerRadian();
  s.thrust = attitude_target_.thrust;
  return s;
}

StickCommand SilWorld::externSticks() const {
  // The FlightCtrl's side of the bridge's scaling: ExternControl units -> angles -> eq. 23's
  // stick input; gas -> normalised throttle.
  const mk::AttitudeThrust c = mk::commandFromExternControl(extern_, p_.command);
  StickCommand s;
  s.roll_stick = c.roll_rad * plant_.stickPerRadian();
  s.pitch_stick = c.pitch_rad * plant_.stickPerRadian();
  s.thrust = c.thrust;
  return s;
}

void SilWorld::step(double t_s, bool external_active) {
  if (!std::isfinite(t_s)) return;
  external_active = external_active && rcSwitchOn();
  if (external_active_ && !external_active) {
    ++stats_.hand_backs;
    pilot_.takeOver(t_);
  }
  external_active_ = external_active;
  const double h = p_.step_s > 0.0 ? p_.step_s : 0.001;
  // Equal steps of at most h: no tiny remainder step, whose white disturbance (sigma ~
  // 1 / sqrt(dt)) would dominate an unweighted mean.
  const double span = t_s - t_;
  if (!(span > 1e-9)) return;
  const long n = std::max(1L, static_cast<long>(std::ceil(span / h - 1e-9)));
  const double dt = span / n;
  for (long i = 0; i < n; ++i) {
    const StickCommand pilot = external_active_
                                   ? pilot_.handsOff(plant_.state())
                                   : pilot_.step(t_, dt, plant_.state(), plant_.stickPerRadian());
    StickCommand cmd = pilot;
    if (external_active_ && fly_attitude_target_) {
      cmd = attitudeTargetSticks();
    } else if (external_active_) {
      const StickCommand ext = externSticks();
      cmd = ext;
      if (p_.external_adds_to_sticks) {
        // fc.c: StickNick += ExternControl.Nick * Stick_P (likewise roll); StickGas =
        // min(ExternControl.Gas, StickGas).
        cmd.roll_stick = pilot.roll_stick + ext.roll_stick;
        cmd.pitch_stick = pilot.pitch_stick + ext.pitch_stick;
        cmd.thrust = std::min(ext.thrust, pilot.thrust);
      }
    }
    if (!std::isfinite(cmd.roll_stick) || !std::isfinite(cmd.pitch_stick) ||
        !std::isfinite(cmd.thrust)) {
      ++stats_.non_finite_inputs;
      cmd = pilot;
    }
    applied_ = cmd;
    if (drift_shoving_) {
      const Eigen::Vector2d p = plant_.state().position_m.head<2>();
      const double r = p.norm();
      plant_.setExternalAccel(r > 1e-6 ? Eigen::Vector2d(-kDriftShoveMps2 * p / r)
                                       : Eigen::Vector2d::Zero());
    }
    plant_.step(dt, cmd);
    if (drift_shoving_) {
      const Eigen::Vector2d p = plant_.state().position_m.head<2>();
      const double r = p.norm();
      const double closing = r > 1e-6 ? -p.dot(plant_.state().velocity_mps.head<2>()) / r : 0.0;
      if (closing >= drift_speed_mps_ || plant_.state().t >= drift_shove_until_s_) {
        drift_shoving_ = false;
        plant_.setExternalAccel(Eigen::Vector2d::Zero());
        drift_onset_t_ = plant_.state().t;
        drift_onset_distance_m_ = r;
        drift_onset_speed_mps_ = closing;
        blank_until_s_ = plant_.state().t + drift_blackout_s_;
        ++stats_.drift_blackouts;
      }
    }
    if (plant_.state().position_m.z() >= 0.0) {
      ground_contact_t_ = plant_.state().t;
      // Sitting on the ground: at rest where it touched down (the plant restarts from rest
      // there; with less than hover thrust it sinks below 0 again and is put back).
      ++stats_.ground_contacts;
      Eigen::Vector3d p = plant_.state().position_m;
      p.z() = 0.0;
      plant_.reset(p, plant_.state().t);
    }
    t_ = plant_.state().t;
    accel_integral_ += plant_.state().accel_mps2 * dt;
    accel_time_s_ += dt;
    ++stats_.steps;
    if (t_ + 1e-9 >= next_sonar_s_) {
      sonar_raw_m_ = sensors_.sonarRaw(plant_.state());
      sonar_t_ = t_;
      next_sonar_s_ += 1.0 / p_.sonar.rate_hz;
      if (next_sonar_s_ < t_) next_sonar_s_ = t_ + 1.0 / p_.sonar.rate_hz;
    }
    vicon_.observe(t_, plant_.state());
  }
}

mk::FlightCtrlSample SilWorld::flightCtrlSample() {
  if (imuFrozen() && have_sample_) {
    ++stats_.samples;
    ++stats_.imu_frozen_samples;
    return last_sample_;
  }
  PlantState averaged = plant_.state();
  if (accel_time_s_ > 0.0) averaged.accel_mps2 = accel_integral_ / accel_time_s_;
  accel_integral_.setZero();
  accel_time_s_ = 0.0;
  estimation::ImuSample m = sensors_.imu(averaged);
  const double tau = p_.attitude_error_correlation_s;
  if (tau > 0.0) {
    // Ornstein-Uhlenbeck error with the IMU model's stationary sigma.
    const double phi = std::exp(-std::max(0.0, t_ - attitude_error_t_) / tau);
    const double q = std::sqrt(1.0 - phi * phi);
    const double ss = p_.imu.attitude_sigma_rad, sy = p_.imu.yaw_sigma_rad;
    attitude_error_ = phi * attitude_error_ +
                      q * Eigen::Vector3d(ss * n01_(rng_), ss * n01_(rng_), sy * n01_(rng_));
    attitude_error_t_ = t_;
    m.attitude_rad += attitude_error_;
  }
  m.attitude_rad.head<2>() += fc_attitude_bias_;
  mk::FlightCtrlSample s;
  s.roll_rad = m.attitude_rad[0];
  s.pitch_rad = m.attitude_rad[1];
  // The compass reports heading in 0..360 deg.
  s.yaw_rad = m.attitude_rad[2] < 0.0 ? m.attitude_rad[2] + kTwoPi : m.attitude_rad[2];
  s.has_yaw = true;
  s.roll_rate_radps = m.body_rates_radps[0];
  s.pitch_rate_radps = m.body_rates_radps[1];
  s.yaw_rate_radps = m.body_rates_radps[2];
  s.has_roll_rate = s.has_pitch_rate = s.has_yaw_rate = true;
  s.acc_x_mps2 = m.specific_force_mps2[0];
  s.acc_y_mps2 = m.specific_force_mps2[1];
  s.acc_z_mps2 = m.specific_force_mps2[2];
  s.has_acc = true;
  s.altitude_m = sonar_raw_m_;
  s.has_altitude = true;
  s.voltage_v = sensors_.batteryVoltage(plant_.state());
  s.has_voltage = true;
  s.gas = p_.command.gas_min + applied_.thrust * (p_.command.gas_max - p_.command.gas_min);
  s.has_gas = true;
  ++stats_.samples;
  if (absurd_pending_ > 0) {
    // Fault "imu_absurd": every analog value far outside its range; the int16 debug frame
    // saturates them (what a failing sensor board or a firmware bug puts on the wire).
    --absurd_pending_;
    ++stats_.absurd_samples;
    const double big = 1e9;
    s.roll_rad = s.pitch_rad = big;
    s.roll_rate_radps = s.pitch_rate_radps = s.yaw_rate_radps = -big;
    s.acc_x_mps2 = s.acc_y_mps2 = big;
    s.acc_z_mps2 = -big;
    s.altitude_m = big;
  } else if (spike_pending_ > 0) {
    --spike_pending_;
    ++stats_.spike_samples;
    s.acc_x_mps2 += 3.0 * 9.80665;
    s.pitch_rad += 256 * 0.00174532925;
  }
  last_sample_ = s;
  have_sample_ = true;
  return s;
}

SilImage SilWorld::renderImage() {
  SilImage out;
  out.stamp_s = t_;
  ++stats_.images;
  const PlantState& s = plant_.state();
  const geometry::CameraPose pose = PoleRenderer::cameraPoseFromVehicle(
      s.position_m.x(), s.position_m.y(), s.position_m.z(), s.roll_rad, s.pitch_rad, s.yaw_rad);
  if (cameraFrozen() && !last_image_.empty()) {
    out.frozen = true;
    ++stats_.images_frozen;
    out.image = last_image_.clone();
    out.truth = last_truth_;
    out.pole_visible = last_visible_;
    return out;
  }
  if (cameraBlanked()) {
    out.blanked = true;
    ++stats_.images_blanked;
    out.image = cv::Mat::zeros(p_.camera.height, p_.camera.width, CV_8UC1);
    return out;
  }
  RenderedFrame f;
  if (poleOccluded()) {
    // The background moves with the camera's rotation only: rendering from the position
    // mirrored through the pole axis (same rotation) puts the pole behind the camera, so the
    // frame shows the same background without the pole.
    out.occluded = true;
    ++stats_.images_occluded;
    geometry::CameraPose mirrored = pose;
    mirrored.position_m.head<2>() = -pose.position_m.head<2>();
    renderThroughLens(renderer_, lens_, mirrored, rng_, &f);
    out.image = f.image;
    return out;
  }
  renderThroughLens(renderer_, lens_, pose, rng_, &f);
  out.image = f.image;
  out.truth = f.truth;
  out.pole_visible = f.pole_in_view;
  if (distractorShown() && f.pole_in_view) {
    out.distractor = true;
    ++stats_.images_distracted;
    // 6 px outside the edge, 10 px wide, 70 grey levels darker: a cable or a bracket beside
    // the pole, well inside the tracker's search band.
    drawDistractorBand(f.truth, p_.camera.v0, 6.0, 10.0, 70.0, &out.image);
  }
  last_image_ = out.image.clone();
  last_truth_ = out.truth;
  last_visible_ = out.pole_visible;
  return out;
}

bool SilWorld::drawFrameDropped() {
  if (!(drop_fraction_ > 0.0)) return false;
  const bool drop = u01_(rng_) < drop_fraction_;
  if (drop) ++stats_.frames_dropped;
  return drop;
}

double SilWorld::drawFrameDelayS() {
  if (!(delay_max_s_ > 0.0)) return 0.0;
  ++stats_.frames_delayed;
  return u01_(rng_) * delay_max_s_;
}

}  // namespace sim
}  // namespace pole_quad
