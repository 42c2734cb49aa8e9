# A wide-lens variant of camera_ps3eye_320x240.yaml for the simulators: the same K with the
# radial distortion k1 = -0.3 of a barrel-distorted PS3-Eye-class lens (an edge at the image
# border moves by up to 26 px). sil_simulator's ~camera_info_url renders this lens and publishes
# this camera_info, which the tracker and the EKF apply (docs/vehicle_setup.md, calibration).
image_width: 320
image_height: 240
camera_name: ps3eye
camera_matrix:
  rows: 3
  cols: 3
  data: [270.0, 0.0, 160.0, 0.0, 270.0, 120.0, 0.0, 0.0, 1.0]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [-0.3, 0.0, 0.0, 0.0, 0.0]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
projection_matrix:
  rows: 3
  cols: 4
  data: [270.0, 0.0, 160.0, 0.0, 0.0, 270.0, 120.0, 0.0, 0.0, 0.0, 1.0, 0.0]
