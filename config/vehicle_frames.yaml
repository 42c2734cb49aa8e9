# The vehicle's fixed frames (vehicle_frames node, launch/frames.launch): each a child of
# `parent`, translated by xyz [m] and turned by rpy_deg [deg] (URDF's convention, extrinsic x-y-z)
# in the parent's axes. base_link is REP-103 FLU at the vehicle's centre, published by the
# horizontal EKF as a child of `pole`. Measure xyz on your vehicle; the filters' models (eq. 1-3)
# put the camera and the IMU at the centre, so a lever arm here changes what rviz and other
# consumers see, not the estimate (docs/known_limitations.md).
frames:
  # The paper's body frame B (x forward, y right, z down): the bridge's mikrokopter/imu.
  - name: mk_body_frd
    parent: base_link
    xyz: [0.0, 0.0, 0.0]
    rpy_deg: [180.0, 0.0, 0.0]
  # The front camera's optical frame (z along the optical axis, x right, y down): eq. 2's BRC.
  - name: camera_optical
    parent: base_link
    xyz: [0.0, 0.0, 0.0]
    rpy_deg: [-90.0, 0.0, -90.0]
  # The downward sonar (sensor_msgs/Range: the beam along x): mikrokopter/sonar.
  - name: mk_sonar
    parent: base_link
    xyz: [0.0, 0.0, 0.0]
    rpy_deg: [0.0, 90.0, 0.0]
  # The paper's world W (z down, origin on the pole axis): estimation/* FilterState's frame.
  - name: pole_ned
    parent: pole
    xyz: [0.0, 0.0, 0.0]
    rpy_deg: [180.0, 0.0, 0.0]
