<class_libraries>
  <library path="lib/libpole_quad_nodelets">
    <class name="pole_quad/CameraDriverNodelet" type="pole_quad::CameraDriverNodelet"
           base_class_type="nodelet::Nodelet">
      <description>V4L2 camera driver (320x240 at 100 Hz by default) or recorded-footage
        player; publishes camera/image_raw and camera/camera_info.</description>
    </class>
    <class name="pole_quad/MikroKopterBridgeNodelet" type="pole_quad::MikroKopterBridgeNodelet"
           base_class_type="nodelet::Nodelet">
      <description>Serial link to the MikroKopter FlightCtrl: publishes imu, sonar, battery
        from the debug frame; forwards attitude_thrust_command as ExternControl once
        ~enable_external_control is called, with a 50 ms watchdog.</description>
    </class>
    <class name="pole_quad/MavlinkBridgeNodelet" type="pole_quad::MavlinkBridgeNodelet"
           base_class_type="nodelet::Nodelet">
      <description>MAVLink 2 link (UDP or serial) to a PX4 (OFFBOARD) or ArduPilot
        (GUIDED_NOGPS) autopilot: publishes imu (REP-103), sonar, battery stamped through
        TIMESYNC; sends attitude_thrust_command as SET_ATTITUDE_TARGET once
        ~enable_external_control is called; every hand-back latched.</description>
    </class>
    <class name="pole_quad/PoleTrackerNodelet" type="pole_quad::PoleTrackerNodelet"
           base_class_type="nodelet::Nodelet">
      <description>Pole line tracker (Hough bootstrap + RANSAC or ViSP edge tracker): subscribes
        camera/image_raw, publishes pole/lines with the image's header.</description>
    </class>
    <class name="pole_quad/HorizontalEkfNodelet" type="pole_quad::HorizontalEkfNodelet"
           base_class_type="nodelet::Nodelet">
      <description>Horizontal EKF (x, y, vx, vy, roll, pitch) at each pole/lines message with the
        latest mikrokopter/imu; publishes estimation/horizontal, odometry and tf.</description>
    </class>
    <class name="pole_quad/AltitudeKfNodelet" type="pole_quad::AltitudeKfNodelet"
           base_class_type="nodelet::Nodelet">
      <description>Altitude KF (z, vz) from mikrokopter/imu and mikrokopter/sonar; publishes
        estimation/altitude and odometry.</description>
    </class>
    <class name="pole_quad/PoleControllerNodelet" type="pole_quad::PoleControllerNodelet"
           base_class_type="nodelet::Nodelet">
      <description>Pole servo controller: estimates + set-point -> mikrokopter/
        attitude_thrust_command; off until ~enable; publishes control/mode.</description>
    </class>
  </library>
</class_libraries>
