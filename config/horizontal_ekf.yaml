# pole_quad/HorizontalEkfNodelet (section IV-A, eq. 10-20). The core's defaults
# (estimation_params.h). The flat noise names are also cfg/HorizontalEkf.cfg's.
imu_frame: paper_frd       # paper_frd (the MikroKopter bridge) | rep103_flu
use_imu_yaw: false         # false: yaw 0 in the line update (the paper: yaw held facing the pole)
reinit_after_lost_s: 1.0   # vision lost this long: restart from the next lines [s]
horizon_s: 0.04            # inputs wait this long to be fused in stamp order (delayed core) [s]
imu_delay_s: 0.0           # > 0: the output predictor leaves out IMU samples younger than this [s]
pole_frame: pole           # REP-103 z-up pole frame of the odometry and tf
paper_frame: pole_ned      # the paper's W (z down): frame_id of estimation/horizontal
base_frame: base_link
publish_tf: true
# base_child: pole -> base_link (the pole frame is the tree's root); odom_child: odom -> pole,
# for a vehicle whose autopilot or VIO already publishes odom -> base_link (docs/frames.md)
tf_mode: base_child
odom_frame: odom
pole_diameter_m: 0.15
# The calibration is camera/camera_info's (as the tracker's): no intrinsics here.
# Noise (reconfigurable). Matched to the tracker's measured accuracy (0.09 px, 0.02 deg
# RMS on rendered frames) and the 70 Hz IMU, as tuned in the offline closed loop
# (pole_quad_sim --scenario hover: worst state inside 3 sigma 97.6%); the paper's simulation
# used 1 deg / 4 px. yaw_sigma_rad: the heading is not estimated, so a yaw loop holding it
# within ~0.2 deg is budgeted in each edge's beta (line noise and yaw from the edges' NIS over
# SIL flights: scripts/estimator_campaign, docs/results.md).
accel_noise_density: 0.06
euler_rate_noise_density: 0.01
position_random_walk: 0.001
velocity_random_walk: 0.01
attitude_random_walk: 0.001
line_alpha_sigma_rad: 0.002
line_beta_sigma_px: 0.1
use_tracker_covariance: false
imu_attitude_sigma_rad: 0.0087       # white part of the FC's angle error
# The FC's angle error b as two filter states (Gauss-Markov; the SIL's FC: 0.5 deg, 2 s, plus
# per-flight means: 1 deg covers those and a trim offset, estimation_params.h).
fc_attitude_bias_sigma_rad: 0.017    # 0: white attitude (eq. 19 as printed)
fc_attitude_bias_tau_s: 2.0
euler_rates_from_fc_angles: true     # the FC 0.8x map has no gyro channels (mikrokopter.yaml)
bias_learning_without_lines_s: 0.2   # no edge accepted this long: b held, not learned
yaw_sigma_rad: 0.003
# true: the yaw error as one error shared by both edges (3x better range in a hover; follows a
# tracker edge caught by background clutter 3x more: estimation_params.h). Start-up only.
yaw_error_shared_by_edges: false
gate_probability: 0.9999
fuse_imu_attitude: true
# Start-up and limits
line_sigma_floor_fraction: 0.05
max_predict_dt_s: 0.5
initial_position_sigma_m: 0.05
initial_velocity_sigma_mps: 0.1
initial_attitude_sigma_rad: 0.02
gravity_mps2: 9.81
