# Nominal calibration of the PS3-Eye-class camera at 640x480 (wide lens setting): the
# 320x240 calibration (camera_ps3eye_320x240.yaml) at twice the resolution, fx = fy = 540 px,
# no distortion. For running the camera at VGA; the driver scales it (with a warning) when the
# image is another size. Replace with a real calibration of your unit.
image_width: 640
image_height: 480
camera_name: ps3eye
camera_matrix:
  rows: 3
  cols: 3
  data: [540.0, 0.0, 320.0, 0.0, 540.0, 240.0, 0.0, 0.0, 1.0]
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
  data: [540.0, 0.0, 320.0, 0.0, 0.0, 540.0, 240.0, 0.0, 0.0, 0.0, 1.0, 0.0]
