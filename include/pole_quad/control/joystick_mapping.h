// Shared autonomy from a gamepad: maps sensor_msgs/Joy-like axes and buttons to set-point
// rates along the pole (height) and around it (y of W), integrated with dt into the
// PoleServoController's set-point, which keeps the stand-off and clips into the safety
// envelope (section V). The teleoperation step the paper names as its future work (Sec. VII).
#pragma once

#include <cstdint>
#include <vector>

#include "pole_quad/control/control_params.h"
#include "pole_quad/control/pole_servo_controller.h"

namespace pole_quad {
namespace control {

// What a Joy message asks for besides moving the set-point (button rising edges).
enum class JoystickRequest : std::uint8_t { kNone = 0, kEnable, kDisable };

// Why a Joy message was not used.
enum class JoystickRejection : std::uint8_t {
  kNone = 0,
  kTooFewAxes,     // a configured axis index is beyond the message's axes
  kTooFewButtons,  // a configured button index is beyond the message's buttons
  kNonFinite,      // an axis is NaN or infinite
  kOutOfOrder,     // its time is before the previous message's
};
const char* joystickRejectionName(JoystickRejection r);

struct JoystickCounters {
  std::uint64_t accepted = 0;
  std::uint64_t too_few_axes = 0, too_few_buttons = 0, non_finite = 0, out_of_order = 0;
  std::uint64_t timeouts = 0;  // times the stream went silent for timeout_s while moving
};

class JoystickMapping {
 public:
  explicit JoystickMapping(const JoystickParams& params = JoystickParams());
  void setParams(const JoystickParams& params) { params_ = params; }
  const JoystickParams& params() const { return params_; }

  struct Result {
    JoystickRejection rejection = JoystickRejection::kNone;
    JoystickRequest request = JoystickRequest::kNone;
  };
  // One Joy message received at t_s (the local clock: the pad may sit on another machine).
  // A rejected message is counted and does not refresh the timeout.
  Result onJoy(const std::vector<float>& axes, const std::vector<int>& buttons, double t_s);

  // Advances `current` (the controller's set-point) by the stick rates over the time since the
  // previous step (at most max_dt_s). Rates are zero - the set-point freezes - while the
  // dead-man is released or no message came for timeout_s. The first step only starts the clock.
  Setpoint step(const Setpoint& current, double t_s);

  // True while the dead-man is held and the stream is fresh at t_s.
  bool active(double t_s) const;
  // Current (slewed) set-point rates [m/s]: towards the pole (radial), y, height.
  double rateTowardsPole() const { return rate_[0]; }
  double rateY() const { return rate_[1]; }
  double rateHeight() const { return rate_[2]; }
  const JoystickCounters& counters() const { return counters_; }

  // Deadband with the remaining travel rescaled to [0, 1]: no jump at the deadband's edge.
  static double shape(double axis, double deadband);

 private:
  double axisValue(const std::vector<float>& axes, int index, double sign) const;

  JoystickParams params_;
  bool have_msg_ = false;
  double last_msg_t_ = 0.0;
  bool deadman_ = false;
  bool was_active_ = false;
  double target_[3] = {0.0, 0.0, 0.0};  // requested rates [m/s]
  double rate_[3] = {0.0, 0.0, 0.0};    // slewed rates [m/s]
  bool have_step_ = false;
  double last_step_t_ = 0.0;
  std::vector<int> last_buttons_;
  JoystickCounters counters_;
};

}  // namespace control
}  // namespace pole_quad
