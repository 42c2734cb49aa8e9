// The controller's cycle around the control law of section V: which estimate counts as a vision
// fix, when an estimate is too old to use, when the watchdog runs a cycle on the altitude alone
// (no horizontal estimate: camera or tracker dead), where set-points come from (topic or pad),
// and what enabling, disabling and mode changes ask of the outside. ROS-free, time passed in [s].
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "pole_quad/control/control_params.h"
#include "pole_quad/control/joystick_mapping.h"
#include "pole_quad/control/keep_out_monitor.h"
#include "pole_quad/control/pole_servo_controller.h"

namespace pole_quad {
namespace control {

// The horizontal EKF's output (pole_quad/FilterState on estimation/horizontal).
struct HorizontalEstimate {
  double stamp_s = 0.0;  // the image stamp the estimate belongs to [s]
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();  // W x, y [m]
  Eigen::Vector2d velocity_mps = Eigen::Vector2d::Zero();
  std::uint64_t updates = 0;  // line updates the EKF has fused so far; growth = a vision fix
};

// The altitude KF's output (estimation/altitude), in W (z down).
struct AltitudeEstimate {
  double stamp_s = 0.0;
  double z_m = 0.0;
  double vz_mps = 0.0;
};

// Whether to run a cycle, at which stamp, and whether it carries a vision fix.
struct CycleTrigger {
  bool run = false;
  double stamp_s = 0.0;
  bool vision_fix = false;
  bool watchdog = false;  // on the altitude estimate's stamp, horizontal estimates stopped
  // Not a control cycle: hand back and latch (max_refused_estimates refused in a row) ...
  bool refused_latch = false;
  // ... or the enable expired (no vision fix within enable_timeout_s): hand back, disabled.
  bool expire = false;
};

// Why a horizontal estimate was refused (no cycle: the last command holds).
enum class EstimateRefusal : std::uint8_t {
  kNone = 0,
  kNonFinite,   // non-finite stamp
  kOutOfOrder,  // stamped at or before the previous estimate
  kStale,       // older than max_estimate_age_s at arrival (or as far in the future)
};
const char* estimateRefusalName(EstimateRefusal r);

// Why the servo cycle handed back by itself, latched (diagnostics: hand_back_reason).
enum class HandBackReason : std::uint8_t {
  kNone = 0,
  kLostVision,        // the control law's lost-vision or lost-altitude policy
  kKeepOut,           // the keep-out monitor (which breach: keepOutBreachName)
  kRefusedEstimates,  // max_refused_estimates refused in a row
  kEnableExpired,     // no vision fix within enable_timeout_s of enabling
};
const char* handBackReasonName(HandBackReason r);

// The mode the outside was last told of (control/mode) and a change of it.
struct ModeChange {
  bool changed = false;
  ServoMode from = ServoMode::kIdle, to = ServoMode::kIdle;
};

struct CycleResult {
  ServoCommand command;
  bool publish = false;  // enabled: send the command (and its velocity set-point)
  ModeChange mode;
  bool held = false;  // stamped before the last cycle: not run, nothing sent (the last holds)
  KeepOutBreach breach = KeepOutBreach::kNone;  // the keep-out monitor handed back this cycle
  bool expired = false;  // the enable expired this cycle (command: the one invalid release)
};

// What enable(on) asks of the outside.
struct EnableResult {
  bool applied = false;          // the request changed something (joystick: false = ignored)
  bool on = false;               // the state requested
  bool send_release = false;     // disabled: send one invalid command now (hand back at once)
  double release_stamp_s = 0.0;  // ... stamped like the last cycle's command
  ModeChange mode;
  // Refused by a pre-flight check (enableChecked): the check's name and why; nothing changed.
  std::string refused;
};

enum class SetpointOutcome : std::uint8_t {
  kAccepted = 0,
  kClipped,          // clipped into the safety envelope, or non-finite and refused
  kIgnoredJoystick,  // a topic set-point while the pad moves the set-point
};

struct ServoCycleCounters {
  std::uint64_t cycles = 0;           // all cycles run
  std::uint64_t watchdog_cycles = 0;  // of which on the altitude estimate alone
  std::uint64_t commands = 0;         // cycles while enabled (a command went out)
  std::uint64_t transitions = 0;      // mode changes reported
  std::uint64_t setpoints_ignored_joystick = 0;
  std::uint64_t batteries_refused = 0;  // non-finite or non-positive voltage
  std::uint64_t estimates_refused_order = 0, estimates_refused_stale = 0;
  std::uint64_t estimates_refused_non_finite = 0;
  std::uint64_t cycles_held = 0;  // triggers stamped before the last cycle (watchdog interleave)
  std::uint64_t refused_hand_backs = 0, keep_out_hand_backs = 0, enable_expiries = 0;
  std::uint64_t enables_refused = 0;  // by a pre-flight check
  std::uint64_t estimatesRefused() const {
    return estimates_refused_order + estimates_refused_stale + estimates_refused_non_finite;
  }
};

class ServoCycle {
 public:
  ServoCycle(const ServoCycleParams& cycle = ServoCycleParams(),
             const ServoParams& servo = ServoParams(),
             const JoystickParams& joystick = JoystickParams());

  void setParams(const ServoCycleParams& p) { params_ = p; }
  const ServoCycleParams& params() const { return params_; }
  // The control law's parameters: at once (start-up) or at the next cycle (reconfigure, from
  // another thread's callback: the cycle picks them up).
  void setServoParams(const ServoParams& p);
  void setServoParamsAtNextCycle(const ServoParams& p);
  const PoleServoController& controller() const { return controller_; }

  // Set-point sources: the topic (default) or the pad; with buttons_enable, Start (with the
  // dead-man) enables and Back disables while in joystick mode.
  void setJoystickMode(bool on) { joystick_mode_ = on; }
  bool joystickMode() const { return joystick_mode_; }
  void setJoystickButtonsEnable(bool on) { joystick_buttons_enable_ = on; }
  void setJoystickParams(const JoystickParams& p) { joystick_.setParams(p); }
  const JoystickMapping& joystick() const { return joystick_; }

  // The initial set-point (start-up): clipped into the envelope, returns true when it had to.
  bool setInitialSetpoint(const Setpoint& sp) { return controller_.setSetpoint(sp); }
  SetpointOutcome onSetpoint(const Setpoint& sp);
  struct JoyResult {
    JoystickRejection rejection = JoystickRejection::kNone;
    EnableResult enable;  // applied: the pad enabled or disabled the controller
  };
  JoyResult onJoy(const std::vector<float>& axes, const std::vector<int>& buttons, double now_s);

  // Enabling starts a fresh servo (also after a latched hand-back); disabling hands back.
  // now_s (the local clock) starts the enable's timeout; NaN: at the next cycle.
  EnableResult enable(bool on, double now_s = std::numeric_limits<double>::quiet_NaN());
  // enable(true) behind the pre-flight checks (the ~enable service; the pad's Start, pressed by
  // a pilot watching the vehicle, is not checked, only timed out): refused,
  // counted, with a message naming the check, unless the estimates are fresh, consistent with
  // the envelope and the keep-out monitor, and the pole is tracked. Disabling is never refused.
  EnableResult enableChecked(bool on, double now_s);
  // The first failing pre-flight check at now_s ("check: why"), empty when all pass.
  std::string preflightRefusal(double now_s) const;

  // The keep-out monitor's geometry as the EKF has it, and the tracker's edges (pole/lines).
  void setKeepOutGeometry(const geometry::CameraIntrinsics& camera, double pole_diameter_m) {
    keep_out_.setGeometry(camera, pole_diameter_m);
  }
  void onEdges(double stamp_s, bool valid, const std::array<geometry::ImageLine, 2>& lines);
  const KeepOutMonitor& keepOut() const { return keep_out_; }
  HandBackReason handBackReason() const { return hand_back_reason_; }
  KeepOutBreach lastBreach() const { return last_breach_; }
  EstimateRefusal lastRefusal() const { return last_refusal_; }

  // A horizontal estimate received at now_s (the local clock): a cycle at its stamp, a vision
  // fix when its update count grew since the previous estimate (never the first one). Refused
  // (counted, no cycle: the last command holds) when non-finite, stamped at or before the
  // previous one, or older than max_estimate_age_s; max_refused_estimates in a row while
  // enabled: a refused_latch trigger (the cycle hands back, latched).
  CycleTrigger onHorizontal(const HorizontalEstimate& h, double now_s);
  void onAltitude(const AltitudeEstimate& a);
  // False (counted) for a non-finite or non-positive voltage: the previous one is kept.
  bool onBattery(double voltage_v);
  double batteryVoltage() const { return battery_v_; }
  // At each watchdog period: a cycle on the altitude estimate's stamp while enabled, no
  // horizontal estimate was received for horizontal_timeout_s, and the altitude estimate is
  // newer than the last cycle. If everything stops, no cycle runs (the bridge's own command
  // watchdog hands back). Also an expire trigger once enable_timeout_s passed without a fix.
  CycleTrigger watchdog(double now_s);

  // One cycle at trigger.stamp_s: pending parameters, the pad's set-point motion (clock now_s),
  // the estimates with their staleness applied, the control law, the mode report.
  CycleResult cycle(const CycleTrigger& trigger, double now_s);
  // The input the control law gets at stamp_s: a horizontal position older than
  // horizontal_timeout_s is NaN (the velocity is kept), an altitude older than
  // altitude_timeout_s is not valid.
  ServoInput input(double stamp_s, bool vision_fix) const;

  ServoMode mode() const { return mode_; }  // as last reported
  bool enabled() const { return controller_.enabled(); }
  double lastCycleStamp() const { return last_cycle_stamp_s_; }
  const ServoCycleCounters& counters() const { return counters_; }

 private:
  ModeChange noteMode(ServoMode m);
  bool expiredAt(double now_s) const;

  ServoCycleParams params_;
  PoleServoController controller_;
  ServoParams pending_params_;
  bool params_pending_ = false;
  JoystickMapping joystick_;
  bool joystick_mode_ = false, joystick_buttons_enable_ = true;
  bool have_horizontal_ = false, have_altitude_ = false;
  HorizontalEstimate horizontal_;
  AltitudeEstimate altitude_;
  double horizontal_rx_s_ = 0.0;
  double last_cycle_stamp_s_ = 0.0;
  double battery_v_ = 12.0;
  ServoMode mode_ = ServoMode::kIdle;
  ServoCycleCounters counters_;
  KeepOutMonitor keep_out_;
  bool have_cycle_ = false;
  int refused_in_row_ = 0;
  double enable_rx_s_ = 0.0;  // local clock of the enable (NaN: set by the next cycle)
  bool fix_since_enable_ = false;
  bool have_edges_ = false;
  HandBackReason hand_back_reason_ = HandBackReason::kNone;
  KeepOutBreach last_breach_ = KeepOutBreach::kNone;
  EstimateRefusal last_refusal_ = EstimateRefusal::kNone;
};

}  // namespace control
}  // namespace pole_quad
