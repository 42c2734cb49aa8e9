# A calibration file vehicle_frames must refuse: two frames each the other's parent.
frames:
  - {name: camera_optical, parent: camera_link}
  - {name: camera_link, parent: camera_optical}
