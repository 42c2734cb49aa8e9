# pole_quad/PoleTrackerNodelet (section III-C). The core's defaults (vision_params.h), the
# paper's values where it gives them. The flat names are also cfg/PoleTracker.cfg's, so these
# values are the reconfigure server's start values.
backend: ransac            # ransac (ours, the paper's) | visp (ViSP vpMeLine)
polarity: any              # any | darker | brighter (pole vs background)
pole_diameter_m: 0.15
prediction_max_age_s: 0.05 # an EKF state older than this is not used for prediction [s]
# Stream diagnostics (frames_missing, images_out_of_order): the nominal frame interval is the
# median of the recent stamp intervals; before there are 5, 1/expected_rate_hz (0: none).
expected_rate_hz: 100.0    # the camera's rate [Hz]
fault_warn_s: 2.0          # the status stays WARN this long after a missing / late frame [s]
# The calibration (K, D) is camera/camera_info's (the driver's camera_info_url, or a
# set_camera_info call): no intrinsics here. Until the first camera_info no lines are published.
debug_image_rate_hz: 10.0  # pole_tracker/debug_image at most this often, while subscribed [Hz]
# Tracker (reconfigurable)
samples_per_line: 60
search_half_length_px: 12
ransac_threshold_px: 0.3
ransac_max_iterations: 500
min_gradient: 40.0
min_inlier_ratio: 0.4
min_inliers: 15
max_pair_angle_deg: 6.0
max_width_change_px: 2.0
use_prediction: false
# Fast image motion (start-up): constant-velocity prediction, error-sized search, and the
# in-frame recovery before LOST (wide search, bootstrap in a band, full-frame bootstrap)
constant_velocity_prediction: true
search_sigma_factor: 3.0
max_search_half_length_px: 40
recover_in_frame: true
recovery_band_px: 80
# Look-alike edge monitor (pole/look_alike_edge, diagnostics): a same-sign edge parallel to a
# tracked one, within look_alike_window_px outside it and at least look_alike_min_strength_ratio
# of its response, on look_alike_min_row_fraction of the sampled rows. The 0.85 separates the
# SIL's distractor band (0.91-1.16) from its backgrounds' edges (0.64-0.82): check on your scene.
look_alike_window_px: 30
look_alike_min_strength_ratio: 0.85
look_alike_min_row_fraction: 0.6
# Bootstrap (canny_*, min_votes_fraction reconfigurable)
canny_low: 25.0
canny_high: 60.0
min_votes_fraction: 0.35
max_tilt_deg: 25.0
min_range_m: 0.4
max_range_m: 3.0
min_band_contrast_grey: 15.0
min_confidence: 0.3
