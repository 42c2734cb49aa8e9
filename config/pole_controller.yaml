# pole_quad/PoleControllerNodelet (section V, Fig. 9, eq. 24). The core's defaults
# (control_params.h, tuned against Fig. 10). The flat gain names are also cfg/PoleController.cfg's.
pole_frame: pole           # set-points in this frame are REP-103 (z = height)
paper_frame: pole_ned      # ... in this one the paper's W (z down)
horizontal_timeout_s: 0.05 # no horizontal estimate this long: the watchdog cycles without it [s]
altitude_timeout_s: 0.2    # an altitude estimate older than this is not valid [s]
watchdog_period_s: 0.01
setpoint: {x_m: -1.2, y_m: 0.0, height_m: 0.6}
# Gains and lost-vision policy (reconfigurable)
position_kp: 1.0
position_ki: 0.05
position_integral_limit_mps: 0.1
velocity_kp: 4.0
max_velocity_mps: 0.1
max_accel_mps2: 1.5
max_tilt_rad: 0.2
altitude_kp: 0.12
altitude_ki: 0.03
altitude_kd: 0.10
altitude_integral_limit: 0.08
lost_hold_after_s: 0.1
lost_handback_after_s: 3.0
# Fixed
gravity_mps2: 9.81
min_thrust: 0.1
max_thrust: 0.9
hover: {c0: 4.7072045, c1: -0.82124947, c2: 0.053656861, c3: -0.0012447778,
        min_voltage_v: 10.4, max_voltage_v: 12.6}
envelope: {min_standoff_m: 0.6, max_standoff_m: 3.0, min_height_m: 0.2, max_height_m: 1.8}
