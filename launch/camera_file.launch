<!-- Recorded footage through the camera driver's own path: an image sequence
     (printf pattern, e.g. /data/flight/image.%04d.pgm) or a video file, played at
     frame_rate with stamps start + n / frame_rate. Default: the test footage, looping. -->
<launch>
  <arg name="manager" default="camera_manager"/>
  <arg name="start_manager" default="true"/>
  <arg name="file_path" default="$(find pole_quad)/test/data/camera/image.%04d.pgm"/>
  <arg name="frame_rate" default="100.0"/>
  <arg name="loop" default="true"/>
  <arg name="start_index" default="0"/>
  <arg name="camera_info_url" default="package://pole_quad/config/camera_ps3eye_320x240.yaml"/>

  <node if="$(arg start_manager)" pkg="nodelet" type="nodelet" name="$(arg manager)"
        args="manager" output="screen"/>
  <node pkg="nodelet" type="nodelet" name="camera_driver" output="screen"
        args="load pole_quad/CameraDriverNodelet $(arg manager)">
    <rosparam file="$(find pole_quad)/config/camera.yaml" command="load"/>
    <param name="source" value="file"/>
    <param name="file_path" value="$(arg file_path)"/>
    <param name="frame_rate" value="$(arg frame_rate)"/>
    <param name="loop" value="$(arg loop)"/>
    <param name="start_index" value="$(arg start_index)"/>
    <param name="camera_info_url" value="$(arg camera_info_url)"/>
  </node>
</launch>
