# Nominal calibration of the paper's PS3-Eye-class camera at 320x240 (wide lens setting),
# in camera_calibration_parsers' format for camera_info_manager. It matches the core's
# defaults (geometry::CameraIntrinsics: fx = fy = 270 px, principal point at the image
# centre) and assumes no distortion. Replace it with a real calibration of your unit
# (rosrun camera_calibration cameracalibrator.py, then commit the result under config/):
# the driver reads it from the camera_info_url parameter.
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
  data: [0.0, 0.0, 0.0, 0.0, 0.0]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
projection_matrix:
  rows: 3
  cols: 4
  data: [270.0, 0.0, 160.0, 0.0, 0.0, 270.0, 120.0, 0.0, 0.0, 0.0, 1.0, 0.0]
