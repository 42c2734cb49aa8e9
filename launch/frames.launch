<!-- The vehicle's fixed frames (camera, IMU, sonar, the paper's z-down frames) from one
     calibration file, as static transforms (docs/frames.md). Included by onboard.launch (and so
     by sim.launch and vehicle.launch). -->
<launch>
  <arg name="frames_file" default="$(find pole_quad)/config/vehicle_frames.yaml"/>
  <node pkg="pole_quad" type="vehicle_frames" name="vehicle_frames" output="screen">
    <param name="frames_file" value="$(arg frames_file)"/>
  </node>
</launch>
