<!-- The onboard stack in two processes: one nodelet manager (images and lines passed by shared
     pointer) with the pole tracker, horizontal EKF, altitude KF and pole controller, and the
     MikroKopter bridge in its own manager (launch/mikrokopter_bridge.launch,
     mikrokopter/mikrokopter_manager). Apart, a crash of the estimation/control manager only
     stops the commands: the bridge's 50 ms watchdog sends Config = 0 and latches, where one
     process would take the bridge down too and leave the FlightCtrl on the last command until
     its own ~5 s timeout. The commands cross processes over TCP (tcpNoDelay), ~0.1 ms.
     Topics, relative to the namespace this file is launched in:
       camera/image_raw -> [pole_tracker] -> pole/lines -> [horizontal_ekf] -> estimation/horizontal
       mikrokopter/{imu,sonar} -> [altitude_kf] -> estimation/altitude
       estimation/*, mikrokopter/battery, control/setpoint -> [pole_controller]
         -> mikrokopter/attitude_thrust_command -> [mikrokopter/mikrokopter_bridge]
     plus estimation/{horizontal,altitude}/odometry and tf pole -> base_link (REP-103), the
     vehicle's fixed frames from config/vehicle_frames.yaml (vehicle_frames), and control/mode. The camera is not started here (launch/camera.launch with
     manager:=$(arg manager) start_manager:=false puts it in this manager).
     Two switches, both off at start:
       rosservice call pole_controller/enable true
       rosservice call mikrokopter/mikrokopter_bridge/enable_external_control true
     Respawn: both managers and every loader have respawn="true" (arg
     respawn_delay, default 1 s). A dead manager breaks each loader's bond, the loaders exit and are
     respawned, and load their nodelets into the respawned manager; the controller then starts
     as at boot, idle. The bridge, still running, has handed back (latched) when the commands
     stopped, and stays so until its enable service is called again. A nodelet
     with a wrong value does not respawn-loop: it logs FATAL and loads without advertising
     (the load succeeds, the loader stays). -->
<launch>
  <!-- mikrokopter (mikrokopter_bridge.launch) or mavlink (mavlink_bridge.launch, a PX4 over
       MAVLink 2: the filters then read its REP-103 IMU, imu_frame rep103_flu; its enable
       service is mikrokopter/mavlink_bridge/enable_external_control) -->
  <arg name="autopilot" default="mikrokopter"/>
  <arg name="mavlink_transport" default="udp"/>
  <arg name="mavlink_udp_port" default="14540"/>
  <arg name="mavlink_serial_device" default="/dev/ttyACM0"/>
  <arg name="mavlink_serial_baud" default="921600"/>
  <arg name="manager" default="onboard_manager"/>
  <arg name="bridge_manager" default="mikrokopter_manager"/>
  <arg name="start_bridge" default="true"/>
  <arg name="serial_device" default="/dev/ttyUSB0"/>
  <arg name="baud" default="57600"/>
  <arg name="tracker_backend" default="ransac"/>
  <arg name="worker_threads" default="4"/>
  <!-- topic (control/setpoint) or joystick (sensor_msgs/Joy on joy, shared autonomy) -->
  <arg name="setpoint_source" default="topic"/>
  <!-- filter_state (pole_quad/FilterState) or odometry (nav_msgs/Odometry on the filters'
       estimation/*/odometry, or an autopilot's in the same convention: docs/nodes.md) -->
  <arg name="estimate_input" default="filter_state"/>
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
    <param if="$(eval autopilot == 'mavlink')" name="imu_frame" value="rep103_flu"/>
  </node>
  <node pkg="nodelet" type="nodelet" name="altitude_kf" output="screen"
        respawn="true" respawn_delay="$(arg respawn_delay)"
        args="load pole_quad/AltitudeKfNodelet $(arg manager)">
    <rosparam file="$(find pole_quad)/config/altitude_kf.yaml" command="load"/>
    <param if="$(eval autopilot == 'mavlink')" name="imu_frame" value="rep103_flu"/>
  </node>
  <node pkg="nodelet" type="nodelet" name="pole_controller" output="screen"
        respawn="true" respawn_delay="$(arg respawn_delay)"
        args="load pole_quad/PoleControllerNodelet $(arg manager)">
    <rosparam file="$(find pole_quad)/config/pole_controller.yaml" command="load"/>
    <param name="setpoint_source" value="$(arg setpoint_source)"/>
    <param name="estimate_input" value="$(arg estimate_input)"/>
  </node>

  <include if="$(eval start_bridge and autopilot == 'mikrokopter')"
           file="$(find pole_quad)/launch/mikrokopter_bridge.launch">
    <arg name="manager" value="$(arg bridge_manager)"/>
    <arg name="start_manager" value="true"/>
    <arg name="device" value="$(arg serial_device)"/>
    <arg name="baud" value="$(arg baud)"/>
    <arg name="respawn_delay" value="$(arg respawn_delay)"/>
  </include>
  <include if="$(eval start_bridge and autopilot == 'mavlink')"
           file="$(find pole_quad)/launch/mavlink_bridge.launch">
    <arg name="autopilot" value="px4"/>
    <arg name="transport" value="$(arg mavlink_transport)"/>
    <arg name="udp_local_port" value="$(arg mavlink_udp_port)"/>
    <arg name="serial_device" value="$(arg mavlink_serial_device)"/>
    <arg name="serial_baud" value="$(arg mavlink_serial_baud)"/>
    <arg name="respawn_delay" value="$(arg respawn_delay)"/>
  </include>
  <!-- camera, IMU, sonar and the paper's z-down frames as static tf (docs/frames.md) -->
  <arg name="frames_file" default="$(find pole_quad)/config/vehicle_frames.yaml"/>
  <include file="$(find pole_quad)/launch/frames.launch">
    <arg name="frames_file" value="$(arg frames_file)"/>
  </include>
  <rosparam if="$(eval vehicle_config != '')" file="$(arg vehicle_config)" command="load"/>
</launch>
