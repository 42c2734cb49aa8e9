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
  </library>
</class_libraries>
