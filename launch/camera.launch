<!-- The vehicle's camera: pole_quad/CameraDriverNodelet in a nodelet manager (its own, or
     the one the onboard stack shares so that the tracker gets images without a copy).
     Publishes camera/image_raw and camera/camera_info in the enclosing namespace. -->
<launch>
  <arg name="manager" default="camera_manager"/>
  <arg name="start_manager" default="true"/>
  <arg name="device" default="/dev/video0"/>
  <arg name="frame_rate" default="100.0"/>
  <arg name="camera_info_url" default="package://pole_quad/config/camera_ps3eye_320x240.yaml"/>

  <node if="$(arg start_manager)" pkg="nodelet" type="nodelet" name="$(arg manager)"
        args="manager" output="screen"/>
  <node pkg="nodelet" type="nodelet" name="camera_driver" output="screen"
        args="load pole_quad/CameraDriverNodelet $(arg manager)">
    <rosparam file="$(find pole_quad)/config/camera.yaml" command="load"/>
    <param name="device" value="$(arg device)"/>
    <param name="frame_rate" value="$(arg frame_rate)"/>
    <param name="camera_info_url" value="$(arg camera_info_url)"/>
  </node>
</launch>
