// Parameters of the controllers of section V: the nested PI position / P velocity loops
// for x and y (Fig. 9), the altitude PID of eq. 24 with the battery hover offset, the
// safety envelope and the lost-vision policy. Defaults are tuned in the offline
// simulator (pole_quad_sim --scenario step / hover) against the paper's Fig. 10.
#pragma once

#include <string>
#include <vector>

namespace pole_quad {
namespace control {

struct HorizontalControlParams {
  double position_kp = 1.0;                  // position error -> velocity set-point [1/s]
  double position_ki = 0.05;                 // integral of position error -> velocity [1/s^2]
  double position_integral_limit_mps = 0.1;  // velocity authority of the integral [m/s]
  double velocity_kp = 4.0;                  // velocity error -> acceleration [1/s]
  double max_velocity_mps = 0.1;             // velocity set-point limit [m/s]
  double max_accel_mps2 = 1.5;               // acceleration command limit [m/s^2]
  double max_tilt_rad = 0.2;                 // attitude command limit [rad]
  double gravity_mps2 = 9.81;
  // The position reference the PI loop tracks moves to a new set-point at this fraction of
  // max_velocity_mps, and its rate is fed forward. On the set-point itself the velocity
  // set-point sat at max_velocity_mps for the whole 0.8 m approach and only the estimated
  // velocity was held to it: the true 1 s speed peaked at 1.13-2.18 x the limit (SIL, the EKF's
  // vx 30-90 mm/s slow for seconds while its position was within 2 cm). Tracking a moving
  // reference, the position error corrects the velocity estimate's slow errors; the rest of the
  // limit is the loop's authority to do so. The estimate's faster errors (the FlightCtrl's
  // correlated attitude error, over 1-3 s) still pass: 1 s peaks of about the cruise + 0.06 m/s
  // in the SIL, so 0.6 (arrival about 12 s from 2 m) rather than 0.8 (9 s). Not in the paper.
  // 0 = set-points are steps [-].
  double reference_speed_ratio = 0.6;
  // ... and slowing down at this deceleration to stop on the set-point [m/s^2].
  double reference_decel_mps2 = 0.1;
};

struct AltitudeControlParams {
  // Eq. 24 in height h = -z (up positive): thrust = u_off(V) + kp e + ki int(e) - kd h_dot.
  double kp = 0.12;              // [thrust fraction / m]
  double ki = 0.03;              // [thrust fraction / (m s)]
  double kd = 0.10;              // [thrust fraction / (m/s)]
  double integral_limit = 0.08;  // thrust authority of the integral [fraction]
  double min_thrust = 0.1;       // never idle the motors in flight [fraction]
  double max_thrust = 0.9;       // [fraction]
  // The height reference of eq. 24 moves to a new set-point in a trapezoidal profile of at
  // most this rate, the derivative term acts on the reference's rate minus the climb rate, and
  // the reference's acceleration is fed forward (hover thrust x a / g). A set-point step (the
  // demo's 0.4 m climb) overshot by 18-28% with the PID on the step (offline loop, seeds 1-3)
  // and 5-6% with the profile. Not in the paper. 0 = steps as eq. 24 [m/s].
  double max_climb_rate_mps = 0.2;
  // ... and the profile's rate changing at most this fast [m/s^2].
  double max_climb_accel_mps2 = 0.3;
};

// Hover thrust as a cubic in battery voltage (ref. [20]): u_off = c0 + c1 V + c2 V^2 + c3 V^3.
// Defaults fitted to the simulator's plant (hover at 0.5 and 11.1 V, thrust ~ V^2) over
// 10.4..12.6 V, a 3-cell LiPo; within 5e-5 of the plant there.
struct HoverThrustParams {
  double c0 = 4.7072045;
  double c1 = -0.82124947;
  double c2 = 0.053656861;
  double c3 = -0.0012447778;
  double min_voltage_v = 10.4;  // outside the fitted range the voltage is clamped [V]
  double max_voltage_v = 12.6;  // [V]
};

struct SafetyEnvelopeParams {
  double min_standoff_m = 0.6;  // closest horizontal distance to the pole axis [m]
  double max_standoff_m = 3.0;  // farthest (the tracker loses the pole beyond) [m]
  double min_height_m = 0.2;    // [m]
  double max_height_m = 1.8;    // ceiling: the sonar works to 2 m [m]
  // The airframe's reach from its centre (propeller tips and guards). min_standoff_m must be at
  // least the pole's radius + this + 0.3 m (validateStandoff) [m].
  double airframe_radius_m = 0.2;
};

// The keep-out monitor (keep_out_monitor.h): the range from the current frame's two edges,
// independent of the filter, against limits and against the filter's range.
struct KeepOutParams {
  bool enabled = true;
  // Range to the pole axis below which the monitor hands back (from either the edges or the
  // filter). Between the airframe's reach and envelope/min_standoff_m - 0.1 [m].
  double min_range_m = 0.45;
  // Closing speed towards the pole (the edges' range, fitted over closing_window_s) above which
  // the monitor hands back: 4x the velocity set-point limit, under what an edge jump gives [m/s].
  double max_closing_speed_mps = 0.4;
  double closing_window_s = 0.2;  // [s]
  // ... applied only with the edges' range inside min_range_m + this: farther out the edges of a
  // side-step's blurred frames gave 0.41 m/s at 1.14 m in the demo mission, and there the range
  // and disagreement checks are what matter [m].
  double closing_guard_m = 0.4;
  // The edges' and the filter's range differing by more than this plus max_disagreement_ratio
  // of the range, for disagreement_persist_s, is a fault: hand back [m].
  double max_disagreement_m = 0.15;
  double max_disagreement_ratio = 0.15;  // [-]
  double disagreement_persist_s = 0.1;   // [s]
  double lines_timeout_s = 0.1;          // edges older than this are not compared [s]
  // In hold-level (no vision) hand back at once when the coasted range is inside
  // min_range_m + this: the pilot, not a blind controller, flies near the keep-out [m].
  double hold_handback_margin_m = 0.15;
};

struct ServoParams {
  HorizontalControlParams horizontal;
  AltitudeControlParams altitude;
  HoverThrustParams hover;
  SafetyEnvelopeParams envelope;
  KeepOutParams keep_out;
  // Vision lost for longer than this: hold level attitude and altitude [s] ...
  double lost_hold_after_s = 0.1;
  // ... and for longer than this: hand the vehicle back to the RC pilot [s]. About when the
  // braking ends: a levelled blind vehicle drifts (3 s let it close up to 0.62 m in the SIL).
  double lost_handback_after_s = 1.5;
  // After a hand-back (vision lost beyond lost_handback_after_s, or altitude lost) the pilot
  // keeps the vehicle: false (default) = stay handed back until the controller is enabled
  // again, as external control needs the explicit enable at start; true = take control again
  // at the next vision fix with altitude. A hand-back right after enabling, before the
  // controller has commanded anything, does not latch (enabling arms it).
  bool resume_after_hand_back = false;
  // Braking on loss: in hold-level the velocity loop brings the EKF's IMU-coasted velocity to
  // zero (velocity set-point 0) for at most this long after vision was lost, then levels (the
  // coasted velocity drifts with the accelerometer's bias). Without it a 0.3 m/s drift towards
  // the pole covers 0.9 m before the hand-back. 0: level at once [s].
  double brake_on_loss_s = 1.5;
  // Bumpless tuning: new gains (position kp/ki, velocity kp, altitude kp/ki/kd) are
  // blended in linearly over this time while servoing, so the command changes by at most
  // 1/(rate x gain_transition_s) of the old-to-new difference per cycle (2% at 100 Hz);
  // limits and envelope apply at once. 0: the new gains apply at the next cycle in full [s].
  double gain_transition_s = 0.5;
};

// Shared autonomy (the paper's next step, Sec. VII): a gamepad (sensor_msgs/Joy) moves the
// set-point along the pole (height) and sideways around it (y) while the controller keeps the
// stand-off. Axis and button indices are those of the Linux joystick driver for a Logitech
// F710 in XInput mode or an Xbox pad (joy_node): axes 0 left stick left+, 1 left stick up+,
// 2 LT, 3 right stick left+, 4 right stick up+, 5 RT, 6/7 d-pad; buttons 0 A, 1 B, 2 X, 3 Y,
// 4 LB, 5 RB, 6 Back, 7 Start. An index of -1 switches that input off.
// The controller's cycle (servo_cycle.h): how fresh the estimates must be, and how often the
// watchdog checks while no estimate arrives.
struct ServoCycleParams {
  double horizontal_timeout_s = 0.05;  // horizontal estimate older than this: no fix (5 frames) [s]
  double altitude_timeout_s = 0.2;     // altitude estimate older than this at a cycle: stale [s]
  double watchdog_period_s = 0.01;     // check for a missing estimate this often [s]
  // A horizontal estimate stamped more than this before its arrival (local clock) is stale and,
  // like one stamped at or before the previous one, refused: no cycle, the last command holds [s].
  double max_estimate_age_s = 0.2;
  // This many refused horizontal estimates in a row while enabled: hand back, latched [-].
  int max_refused_estimates = 5;
  // Enabled and no vision fix for this long since enabling: the enable expires (hand back,
  // disabled until ~enable again) rather than taking control at a fix minutes later [s].
  double enable_timeout_s = 5.0;
  // ~enable (and the pad's Start) refused unless the pre-flight checks pass: a horizontal and an
  // altitude estimate received within preflight_max_age_s, the range inside the envelope and
  // agreeing with the tracked edges' (ServoCycle::preflightRefusal).
  bool preflight_checks = true;
  double preflight_max_age_s = 0.5;  // [s]
};

struct JoystickParams {
  int axis_height = 1;       // left stick up: climb [axis index]
  double height_sign = 1.0;  // +1: axis positive = up [-]
  int axis_lateral = 3;      // right stick: sideways, y of the pole frame W [axis index]
  // W's y points right (the paper's FRD-like frame); the driver reports left as positive.
  double lateral_sign = -1.0;
  int axis_standoff = -1;              // off by default: the controller keeps the stand-off [index]
  double standoff_sign = 1.0;          // +1: stick up = towards the pole (stand-off shrinks) [-]
  int button_deadman = 4;              // LB held: the stick moves the set-point [button index]
  int button_enable = 7;               // Start (with the dead-man held): enable the controller
  int button_disable = 6;              // Back: disable (hand back), dead-man or not
  double deadband = 0.1;               // stick travel ignored around centre [fraction of full]
  double max_height_rate_mps = 0.2;    // set-point climb rate at full stick [m/s]
  double max_lateral_rate_mps = 0.2;   // sideways rate at full stick [m/s]
  double max_standoff_rate_mps = 0.1;  // towards/away from the pole at full stick [m/s]
  double max_rate_change_mps2 = 0.5;   // slew of the set-point rate while moving [m/s^2]
  double timeout_s = 0.5;              // no Joy message for this long: the set-point freezes [s]
  double max_dt_s = 0.1;  // a longer step between updates integrates only this much [s]
};

// Configuration checks at start: one message per wrong value, naming the parameter
// as config/pole_controller.yaml spells it, its value and the allowed range; empty when all is
// well. The ranges are cfg/PoleController.cfg's where a value is reconfigurable.
std::vector<std::string> validate(const ServoParams& p);
// envelope/min_standoff_m against the pole the EKF is configured with: at least the pole's radius
// + envelope/airframe_radius_m + 0.3 m, and keep_out/min_range_m beyond the pole's radius +
// the airframe radius. Empty when all is well.
std::vector<std::string> validateStandoff(const ServoParams& p, double pole_diameter_m);
constexpr double kStandoffClearanceM = 0.3;
// joystick/* of config/pole_controller.yaml. A dead-man button is required.
std::vector<std::string> validate(const JoystickParams& p);

}  // namespace control
}  // namespace pole_quad
