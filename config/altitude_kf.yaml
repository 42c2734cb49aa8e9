# pole_quad/AltitudeKfNodelet (section IV-B, eq. 21-22). The core's defaults
# (estimation_params.h). The flat names are also cfg/AltitudeKf.cfg's.
imu_frame: paper_frd       # paper_frd (the MikroKopter bridge) | rep103_flu
pole_frame: pole
paper_frame: pole_ned
base_frame: base_link
# Noise and calibration (reconfigurable); sonar_calibrate fits scale and offset
accel_noise_density: 0.08
velocity_random_walk: 0.05
sonar_sigma_m: 0.01
gate_probability: 0.999
sonar_scale: 1.0
sonar_offset_m: 0.0
# Limits
sonar_min_range_m: 0.15
sonar_max_range_m: 2.0
max_tilt_rad: 0.5
max_predict_dt_s: 0.5
horizon_s: 0.04
initial_velocity_sigma_mps: 0.1
gravity_mps2: 9.81
