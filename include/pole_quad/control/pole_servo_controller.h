// The pole-relative servo of section V: nested PI position / P velocity loops for x and y
// at the camera rate (Fig. 9), altitude PID (eq. 24) with the battery hover offset, the
// safety envelope on set-points, and the lost-vision policy: hold level attitude and
// altitude instead of acting on a stale horizontal estimate, then hand back to the pilot.
// It sees only the estimators' output, never the truth. Gain changes are bumpless:
// blended in over ServoParams::gain_transition_s.
#pragma once

#include <Eigen/Dense>
#include <cstdint>

#include "pole_quad/control/control_params.h"
#include "pole_quad/control/pi_controller.h"

namespace pole_quad {
namespace control {

// Position set-point in the pole frame (W, z down, origin on the pole axis at the ground).
struct Setpoint {
  double x_m = -1.2;
  double y_m = 0.0;
  double height_m = 0.6;  // height above the ground (-z)
};

// What the controller knows at one cycle, from the estimators.
struct ServoInput {
  double stamp_s = 0.0;
  bool horizontal_valid = false;                         // the EKF is tracking (vision fresh)
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();  // W x, y
  Eigen::Vector2d velocity_mps = Eigen::Vector2d::Zero();
  bool altitude_valid = false;
  double height_m = 0.0;        // -z
  double climb_rate_mps = 0.0;  // -vz
  double battery_voltage_v = 12.0;
};

enum class ServoMode : std::uint8_t {
  kIdle = 0,    // not enabled: no commands
  kServoing,    // vision and altitude valid: full control
  kHoldLevel,   // vision lost: level attitude, altitude held
  kHandedBack,  // vision lost too long or altitude lost: command invalid, pilot flies (latched
                // until enable(true) unless ServoParams::resume_after_hand_back)
};
const char* servoModeName(ServoMode m);

struct ServoCommand {
  double roll_rad = 0.0;
  double pitch_rad = 0.0;
  double thrust = 0.0;  // normalised
  bool valid = false;   // false: the bridge hands control to the RC pilot
  ServoMode mode = ServoMode::kIdle;
  Eigen::Vector2d velocity_setpoint_mps = Eigen::Vector2d::Zero();  // for plots (Fig. 12b)
};

class PoleServoController {
 public:
  explicit PoleServoController(const ServoParams& params = ServoParams());
  // Limits, envelope and policy apply from the next cycle. The gains (position kp/ki, velocity
  // kp, altitude kp/ki/kd) too when idle or with gain_transition_s 0; while enabled they move
  // linearly from the gains in force to the new ones over gain_transition_s of update() stamps
  // (a change during a transition starts a new one from where it is). Integrators keep their
  // output contribution. params() returns the new (target) parameters.
  void setParams(const ServoParams& params);
  const ServoParams& params() const { return params_; }
  // The gains in force at the last update (between the old and the new during a transition).
  struct Gains {
    double position_kp = 0.0, position_ki = 0.0, velocity_kp = 0.0;
    double altitude_kp = 0.0, altitude_ki = 0.0, altitude_kd = 0.0;
  };
  const Gains& gainsInForce() const { return active_; }
  // 1 when params()'s gains are in full force, in [0, 1) during a transition.
  double gainTransitionProgress() const { return blend_; }

  // Enabling starts servoing bumplessly from the current hover thrust; enable(true) while
  // handed back is such a fresh start too (the operator takes the vehicle back).
  void enable(bool on);
  bool enabled() const { return enabled_; }

  // Clips the set-point into the safety envelope; returns true when it had to.
  bool setSetpoint(const Setpoint& sp);
  const Setpoint& setpoint() const { return setpoint_; }
  std::uint64_t clippedSetpoints() const { return clipped_setpoints_; }

  // One cycle; dt from the previous call's stamp (the first call only initialises).
  ServoCommand update(const ServoInput& in);
  ServoMode mode() const { return mode_; }
  // The height eq. 24 regulates to at the last update: setpoint().height_m once reached,
  // on the way to it at AltitudeControlParams::max_climb_rate_mps [m].
  double heightReference() const { return height_ref_m_; }
  // The horizontal position (W x, y) the PI loops tracked at the last servoing update, and its
  // rate: on the way from where servoing started to setpoint(), each axis at most
  // HorizontalControlParams::reference_speed_ratio x max_velocity_mps [m, m/s].
  const Eigen::Vector2d& positionReference() const { return ref_m_; }
  const Eigen::Vector2d& positionReferenceRate() const { return ref_rate_mps_; }
  // Handed back and staying so until enable(true) (resume_after_hand_back false).
  bool handBackLatched() const { return latched_; }
  // Hand-backs since construction (each entry into kHandedBack after having commanded).
  std::uint64_t handBacks() const { return hand_backs_; }
  // Hand back now and stay so until enable(true), whatever resume_after_hand_back says: a
  // fault (keep-out breach, refused estimates) the pilot has to clear. No-op when not enabled.
  void latchHandBack();
  // Inputs stamped before the previous one: the previous command was returned again.
  std::uint64_t outOfOrderInputs() const { return out_of_order_; }
  // Hold-level cycles that braked the coasted velocity, and hand-backs from hold-level near
  // the keep-out (keep_out/min_range_m + hold_handback_margin_m).
  std::uint64_t brakingCycles() const { return braking_cycles_; }
  std::uint64_t holdHandBacksNearKeepOut() const { return hold_near_keep_out_; }
  // The last update braked (hold-level, velocity set-point zero on the coasted estimate).
  bool braking() const { return braking_; }

 private:
  static Gains gainsOf(const ServoParams& p);
  void applyGains();
  double altitudeThrust(const ServoInput& in, double dt);
  void moveReference(const Eigen::Vector2d& position_m, double dt);
  void tilt(const Eigen::Vector2d& v_sp, const Eigen::Vector2d& v, ServoCommand* cmd) const;

  ServoParams params_;
  Gains from_, active_;  // transition start, gains in force
  double blend_ = 1.0;
  Setpoint setpoint_;
  bool enabled_ = false;
  bool have_time_ = false;
  double last_stamp_ = 0.0;
  double last_vision_stamp_ = -1e9;
  bool have_height_ref_ = false;
  double height_ref_m_ = 0.0;     // eq. 24's reference, moving to setpoint_.height_m
  double height_ref_rate_ = 0.0;  // its rate [m/s]
  bool have_ref_ = false;         // false: the horizontal reference starts at the estimate
  Eigen::Vector2d ref_m_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d ref_rate_mps_ = Eigen::Vector2d::Zero();
  ServoMode mode_ = ServoMode::kIdle;
  bool commanded_ = false;  // a valid command since the last fresh start
  bool latched_ = false;
  std::uint64_t hand_backs_ = 0;
  ServoCommand last_cmd_;
  std::uint64_t out_of_order_ = 0, braking_cycles_ = 0, hold_near_keep_out_ = 0;
  bool braking_ = false;
  PiController position_[2];
  PiController altitude_;
  std::uint64_t clipped_setpoints_ = 0;
};

}  // namespace control
}  // namespace pole_quad
