<!-- The onboard stack in one nodelet manager (images and lines passed by shared pointer):
     pole tracker, horizontal EKF, altitude KF, pole controller and the MikroKopter bridge.
     Topics, relative to the namespace this file is launched in:
       camera/image_raw -> [pole_tracker] -> pole/lines -> [horizontal_ekf] -> estimation/horizontal
       mikrokopter/{imu,sonar} -> [altitude_kf] -> estimation/altitude
       estimation/*, mikrokopter/battery, control/setpoint -> [pole_controller]
         -> mikrokopter/attitude_thrust_command -> [mikrokopter/mikrokopter_bridge]
     plus estimation/{horizontal,altitude}/odometry and tf pole -> base_link (REP-103), and
     control/mode. The camera is not started here (launch/camera.launch with
     manager:=$(arg manager) start_manager:=false puts it in this manager).
     Two switches, both off at start:
       rosservice call pole_controller/enable true
       rosservice call mikrokopter/mikrokopter_bridge/enable_external_control true
     Launched inside a group namespace, pass manager_path:=/<ns>/onboard_manager (the bridge's
     launch file lives one namespace deeper and needs the absolute name).
     Respawn: the manager and every loader have respawn="true" (arg
     respawn_delay, default 1 s). A dead manager breaks each loader's bond, the loaders exit and are
     respawned, and load their nodelets into the respawned manager; the controller and the
     bridge then start as at boot: idle, external control off, until enabled again. A nodelet
     with a wrong value does not respawn-loop: it logs FATAL and loads without advertising
     (the load succeeds, the loader stays). -->
<launch>
  <arg name="manager" default="onboard_manager"/>
  <arg name="manager_path" default="/$(arg manager)"/>
  <arg name="start_bridge" default="true"/>
  <arg name="serial_device" default="/dev/ttyUSB0"/>
  <arg name="baud" default="57600"/>
  <arg name="tracker_backend" default="ransac"/>
  <arg name="worker_threads" default="4"/>
  <!-- topic (control/setpoint) or joystick (sensor_msgs/Joy on joy, shared autonomy) -->
  <arg name="setpoint_source" default="topic"/>
  <arg name="respawn_delay" default="1.0"/>
  <!-- This vehicle's own values (sonar calibration, pole diameter, gains), loaded after the
       shipped config/*.yaml: a YAML whose top-level keys are the nodes, e.g.
         horizontal_ekf: {pole_diameter_m: 0.12}
         mikrokopter: {mikrokopter_bridge: {nick_sign: -1.0}}
       config/*.yaml stay the code's defaults (test_param_tables holds them to it). -->
  <arg name="vehicle_config" default=""/>

  <node pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen"
        respawn="true" respawn_delay="$(arg respawn_delay)">
    <param name="num_worker_threads" value="$(arg worker_threads)"/>
  </node>

  <node pkg="nodelet" type="nodelet" name="pole_tracker" output="screen"
        respawn="true" respawn_delay="$(arg respawn_delay)"
        args="load pole_quad/PoleTrackerNodelet $(arg manager)">
    <rosparam file="$(find pole_quad)/config/pole_tracker.yaml" command="load"/>
    <param name="backend" value="$(arg tracker_backend)"/>
  </node>
  <node pkg="nodelet" type="nodelet" name="horizontal_ekf" output="screen"
        respawn="true" respawn_delay="$(arg respawn_delay)"
        args="load pole_quad/HorizontalEkfNodelet $(arg manager)">
    <rosparam file="$(find pole_quad)/config/horizontal_ekf.yaml" command="load"/>
  </node>
  <node pkg="nodelet" type="nodelet" name="altitude_kf" output="screen"
        respawn="true" respawn_delay="$(arg respawn_delay)"
        args="load pole_quad/AltitudeKfNodelet $(arg manager)">
    <rosparam file="$(find pole_quad)/config/altitude_kf.yaml" command="load"/>
  </node>
  <node pkg="nodelet" type="nodelet" name="pole_controller" output="screen"
        respawn="true" respawn_delay="$(arg respawn_delay)"
        args="load pole_quad/PoleControllerNodelet $(arg manager)">
    <rosparam file="$(find pole_quad)/config/pole_controller.yaml" command="load"/>
    <param name="setpoint_source" value="$(arg setpoint_source)"/>
  </node>

  <include if="$(arg start_bridge)" file="$(find pole_quad)/launch/mikrokopter_bridge.launch">
    <arg name="manager" value="$(arg manager_path)"/>
    <arg name="start_manager" value="false"/>
    <arg name="device" value="$(arg serial_device)"/>
    <arg name="baud" value="$(arg baud)"/>
    <arg name="respawn_delay" value="$(arg respawn_delay)"/>
  </include>
  <rosparam if="$(eval vehicle_config != '')" file="$(arg vehicle_config)" command="load"/>
</launch>
