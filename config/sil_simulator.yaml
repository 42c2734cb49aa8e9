# sil_simulator (src/nodes/sil_simulator.cpp, launch/sim.launch): private parameters. The
# FlightCtrl's Analog map and command scaling are read from config/mikrokopter.yaml (loaded
# into the same namespace first), so the simulated firmware and the bridge always agree.
link_path: /tmp/pole_quad_sil_tty   # symlink to the PTY slave; the bridge's serial_device
seed: 1                     # plant disturbance, sensor noise, renderer, Vicon noise, faults
tick_s: 0.001               # [s] world step and serial poll period (1 kHz, steady clock)
camera_rate_hz: 100.0       # [Hz] the paper's 100 Hz PS3 Eye
truth_rate_hz: 100.0        # [Hz] sim/ground_truth
frame_id: camera_optical    # the camera driver's frame_id (config/camera.yaml)
camera_name: ps3eye
camera_info_url: package://pole_quad/config/camera_ps3eye_320x240.yaml  # the driver's calibration
pole_diameter_m: 0.15       # [m] as config/pole_tracker.yaml and horizontal_ekf.yaml
# Start in hover, pole frame (REP-103: x towards the pole's viewed side, y left, z = height).
start_x_m: -2.0
start_y_m: 0.0
start_height_m: 1.0
diagnostic_period: 0.5      # [s]

# The simulated FlightCtrl firmware.
# The stock firmware (simulated_flight_ctrl_params.h cites fc.c and uart.c): 255 x 20 ms =
# 5.1 s without ANY frame from the computer (debug requests included) -> back to the RC pilot;
# ExternControl is added to the pilot's sticks, gas = min(external, stick throttle). The short
# watchdog the SIL used before (0.5 s without 'b'): extern_timeout_s 0.5,
# extern_timeout_any_frame false (launch/sim.launch args fc_timeout_s, fc_timeout_any_frame).
extern_timeout_s: 5.1           # [s]
extern_timeout_any_frame: true  # every decoded frame resets the watchdog
external_adds_to_sticks: true   # false: ExternControl replaces the sticks
debug_subscription_s: 4.0   # [s] the D stream stops without a renewed 'd'

# Vehicle and camera (plant_params.h, pole_renderer_params.h defaults where not given).
plant: {accel_noise_density: 0.05, gust_sigma_mps2: 0.0}   # [m/s^2/sqrt(Hz)], [m/s^2]
render: {noise_sigma_grey: 3.0}
# [s] the RC pilot's delay after a hand-back; [-] his throttle stick above hover while the
# computer flies (its climb headroom, and what the vehicle gets at a hand-back until he reacts).
pilot: {reaction_time_s: 0.3, extern_throttle_margin: 0.1}

# Vicon (vicon_bridge convention: /vicon/<subject>/<segment>, frame vicon_world).
vicon:
  subject: pole_quad
  segment: pole_quad
  rate_hz: 100.0
  latency_s: 0.018            # [s] stamp minus the instant the pose describes
  position_sigma_m: 0.0005    # [m]
  rotation_sigma_deg: 0.1     # [deg]
  pole_in_vicon_m: {x: 3.2, y: -1.5, z: 0.0}   # [m] the pole frame's origin in vicon_world
  pole_yaw_in_vicon_deg: 30.0                  # [deg] the pole frame's yaw in vicon_world
  marker_in_body_m: {x: 0.03, y: -0.02, z: 0.06}  # [m] marker frame origin in base_link (FLU)
