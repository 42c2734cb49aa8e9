# MikroKopter link (pole_quad/MikroKopterBridgeNodelet and simulated_flight_ctrl): private
# parameters. Every value here is the built-in default (pole_quad/mikrokopter/
# mikrokopter_params.h), written out so that the vehicle's file is easy to adapt.
device: /dev/ttyUSB0          # serial device (a /dev/serial/by-id/ path survives replugging)
baud: 57600                   # [bit/s] 8N1; the IMU rate is limited by it (94-byte D frames)
fc_address: 1                 # 1 FlightCtrl, 2 NaviCtrl
frame_id: mk_body_frd         # Imu frame: the paper's body frame B (x forward, z down)
sonar_frame_id: mk_sonar
reconnect_period_s: 0.5       # [s] retry period while the device is missing

# Link timing
min_frame_gap_s: 0.002        # [s] idle gap after each outgoing frame (FC's single rx buffer)
debug_interval_s: 0.01        # [s] requested D interval (the wire allows 16.3 ms at 57600)
debug_renew_s: 2.0            # [s] resend the debug request (the FC drops it after 4 s)
watchdog_timeout_s: 0.05      # [s] no fresh command for this long -> ExternControl Config = 0
release_repeats: 3            # Config = 0 frames per hand-back
release_repeat_s: 0.1         # [s] their spacing
stale_timeout_s: 0.5          # [s] no valid frame for this long -> diagnostics "stale"
query_version: true
query_labels: false           # true: read the 32 analog labels into diagnostics to check the map

# Command scaling (also dynamic_reconfigure): AttitudeThrustCommand -> ExternControl.
# 57.14 units/rad inverts eq. 23's static gain (0.004375 rad per stick unit) with the
# firmware's STICK_GAIN of 4.
nick_units_per_rad: 57.14
roll_units_per_rad: 57.14
yaw_units_per_radps: 40.0
nick_sign: 1.0
roll_sign: 1.0
yaw_sign: 1.0
gas_min: 0.0
gas_max: 255.0
max_angle_units: 127.0

# Sensor noise reported in the Imu covariances
angle_stddev_rad: 0.005
rate_stddev_radps: 0.05
acc_stddev_mps2: 0.3
publish_range: true           # sonar through the FC's altitude channel
range_min_m: 0.1
range_max_m: 3.0
range_fov_rad: 0.5
# The FC repeats its held altitude channel in every D frame (61 Hz at 57600 baud); the sonar
# refreshes at ~20 Hz. > 0: a Range only when the value changes or 1/rate after the last one
# (no echo fused three times); 0: every frame.
sonar_rate_hz: 20.0           # [Hz]
# Frames with |roll| or |pitch| beyond this, or any |acceleration| beyond the next, are
# dropped and counted (rejected_implausible_imu): saturated or corrupted analog values.
max_plausible_angle_rad: 1.4  # [rad] (80 deg)
max_plausible_acc_mps2: 39.24 # [m/s^2] (4 g)
battery_period_s: 0.1         # [s] BatteryState at most this often

# Safety of the enable service and in flight (3-cell LiPo: 12.6 V charged, 11.1 V nominal).
# Every hand-back (controller release, watchdog, port lost, battery) is latched until the
# enable service is called again; that call runs the pre-flight checks (port, link streaming,
# battery, RC switch where analog/rc_switch reports it) and names the one that failed.
preflight_min_battery_v: 11.1 # [V] enable refused below (3.7 V/cell); 0: no check
battery_warn_v: 10.5          # [V] diagnostics WARN below (3.5 V/cell)
battery_hand_back_v: 10.2     # [V] latched hand-back to the pilot below (3.4 V/cell)
battery_hold_s: 1.0           # [s] a level counts after the voltage stays beyond it this long
require_rc_switch: true       # refuse the enable while the reported RC switch is off

# Analog index map of the debug frame (FlightCtrl 0.8x defaults); index -1 = not available.
# Scales convert raw counts to SI: [rad], [m/s^2], [rad/s], [m], [V].
analog:
  angle_nick: {index: 0, scale: 0.00174532925}   # 0.1 deg
  angle_roll: {index: 1, scale: 0.00174532925}
  acc_nick:   {index: 2, scale: 0.15322890625}   # 9.80665 / 64: calibrate on the vehicle
  acc_roll:   {index: 3, scale: 0.15322890625}
  gyro_yaw:   {index: 4, scale: 0.00174532925}   # 0.1 deg/s
  altitude:   {index: 5, scale: 0.01}            # cm (sonar wired through the FC)
  acc_z:      {index: 6, scale: 0.15322890625}
  gas:        {index: 7, scale: 1.0}
  compass:    {index: 8, scale: 0.01745329252}   # deg
  voltage:    {index: 9, scale: 0.1}             # 0.1 V
  gyro_nick:  {index: -1, scale: 0.00174532925}  # not in FC 0.8x: rates from angle differences
  gyro_roll:  {index: -1, scale: 0.00174532925}
  rc_switch:  {index: -1, scale: 1.0}            # the pilot's external-control switch, where reported
