# pole_quad/PoleControllerNodelet (section V, Fig. 9, eq. 24). The core's defaults
# (control_params.h, tuned against Fig. 10). The flat gain names are also cfg/PoleController.cfg's.
pole_frame: pole           # set-points in this frame are REP-103 (z = height)
paper_frame: pole_ned      # ... in this one the paper's W (z down)
horizontal_timeout_s: 0.05 # no horizontal estimate this long: the watchdog cycles without it [s]
altitude_timeout_s: 0.2    # an altitude estimate older than this is not valid [s]
watchdog_period_s: 0.01
max_estimate_age_s: 0.2    # a horizontal estimate older at arrival is refused; the last command holds [s]
max_refused_estimates: 5   # ... this many in a row while enabled: hand back, latched
enable_timeout_s: 5.0      # enabled and no vision fix this long: the enable expires (hand back) [s]
preflight_checks: true     # ~enable refused (message names the check) unless estimates fresh, consistent, tracking
preflight_max_age_s: 0.5   # ... fresh: received within this [s]
setpoint: {x_m: -1.2, y_m: 0.0, height_m: 0.6}
# Gains and lost-vision policy (reconfigurable)
position_kp: 1.0
position_ki: 0.05
position_integral_limit_mps: 0.1
velocity_kp: 4.0
max_velocity_mps: 0.1
reference_speed_ratio: 0.6 # the position reference moves to a new set-point at this x max_velocity_mps (0: a step) [-]
reference_decel_mps2: 0.1  # ... braking at this to stop on the set-point; its rate is fed forward [m/s^2]
max_accel_mps2: 1.5
max_tilt_rad: 0.2
altitude_kp: 0.12
altitude_ki: 0.03
altitude_kd: 0.10
altitude_integral_limit: 0.08
max_climb_rate_mps: 0.2    # the height reference ramps to a new set-point (0: a step) [m/s]
max_climb_accel_mps2: 0.3  # ... in a trapezoidal profile, fed forward [m/s^2]
lost_hold_after_s: 0.1
lost_handback_after_s: 1.5  # [s] blind beyond the braking: the pilot's (3.0: a levelled vehicle drifted up to 0.62 m closer)
brake_on_loss_s: 1.5       # hold-level brakes the IMU-coasted velocity to zero this long, then levels [s]
resume_after_hand_back: false  # false: after a hand-back the pilot keeps it until ~enable again (start-up only)
gain_transition_s: 0.5     # a reconfigured gain is blended in over this time (bumpless) [s]
# Fixed
gravity_mps2: 9.81
min_thrust: 0.1
max_thrust: 0.9
hover: {c0: 4.7072045, c1: -0.82124947, c2: 0.053656861, c3: -0.0012447778,
        min_voltage_v: 10.4, max_voltage_v: 12.6}
# min_standoff_m >= the EKF's pole radius + airframe_radius_m + 0.3 m (checked at start)
envelope: {min_standoff_m: 0.6, max_standoff_m: 3.0, min_height_m: 0.2, max_height_m: 1.8,
           airframe_radius_m: 0.2}
# Keep-out monitor (keep_out_monitor.h): the range from the two edges of pole/lines (pole
# diameter and intrinsics read from the horizontal_ekf node's parameters), independent of the
# filter. Below min_range_m, closing faster than max_closing_speed_mps, or disagreeing with the
# filter: hand back.
keep_out: {enabled: true, min_range_m: 0.45, max_closing_speed_mps: 0.4, closing_window_s: 0.2,
           closing_guard_m: 0.4,
           max_disagreement_m: 0.15, max_disagreement_ratio: 0.15, disagreement_persist_s: 0.1,
           lines_timeout_s: 0.1, hold_handback_margin_m: 0.15}
# Shared autonomy (sensor_msgs/Joy on joy): "topic" = control/setpoint messages; "joystick" =
# the pad moves the set-point (also switchable: rosservice call pole_controller/joystick_mode true)
setpoint_source: topic
joystick_buttons_enable: true  # in joystick mode: Start (with the dead-man) enables, Back disables
# The estimates: filter_state (pole_quad/FilterState, the paper's W) or odometry (nav_msgs/Odometry
# on estimation/horizontal/odometry and estimation/altitude/odometry, REP-103 pole -> base_frame)
estimate_input: filter_state
base_frame: base_link
# Logitech F710 (switch on the back at X, XInput) or Xbox pad under the Linux xpad driver, as
# joy_node reports it:  axes 0 left stick (left +), 1 left stick (up +), 2 LT (1 released, -1
# pressed), 3 right stick (left +), 4 right stick (up +), 5 RT, 6 d-pad (left +), 7 d-pad (up +);
# buttons 0 A, 1 B, 2 X, 3 Y, 4 LB, 5 RB, 6 Back, 7 Start, 8 Logitech/Guide, 9 L3, 10 R3.
# (The F710's D mode (DirectInput) numbers differently: axes 0/1 left, 2/3 right stick,
# buttons 4 LB, 8 Back, 9 Start - remap here.) An index of -1 switches an input off.
joystick:
  axis_height: 1             # left stick up/down: climb/descend along the pole
  height_sign: 1.0
  axis_lateral: 3            # right stick left/right: sideways around the pole (y of W)
  lateral_sign: -1.0         # the driver reports left as +; W's y points right
  axis_standoff: -1          # off: the controller keeps the stand-off (4 = right stick up/down)
  standoff_sign: 1.0         # stick up = towards the pole (never inside envelope/min_standoff_m)
  button_deadman: 4          # LB must be held for the stick to move anything
  button_enable: 7           # Start (+ LB)
  button_disable: 6          # Back
  deadband: 0.1              # [fraction of full travel]
  max_height_rate_mps: 0.2   # [m/s] at full stick
  max_lateral_rate_mps: 0.2  # [m/s]
  max_standoff_rate_mps: 0.1 # [m/s]
  max_rate_change_mps2: 0.5  # slew of the set-point rate [m/s^2]
  timeout_s: 0.5             # no Joy for this long: the set-point freezes [s]
  max_dt_s: 0.1              # [s]
