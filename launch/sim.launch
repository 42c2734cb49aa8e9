<!-- The software-in-the-loop flight: sil_simulator (camera images from the simulated state,
     the simulated FlightCtrl on a pseudo-terminal linked at $(arg link_path), Vicon-style truth
     on /vicon/pole_quad/pole_quad, exact truth on sim/ground_truth) and the onboard stack of
     launch/onboard.launch UNCHANGED (two managers: onboard_manager, and the bridge's
     mikrokopter/mikrokopter_manager), its bridge opening the PTY as its serial device.
     The vehicle starts in RC hover (a simulated pilot) at (start_x, start_y, start_height) in
     the pole frame. To fly:
       rostopic pub -1 /control/setpoint geometry_msgs/PointStamped \
         '{header: {frame_id: pole}, point: {x: -1.2, y: 0.0, z: 1.0}}'
       rosservice call /pole_controller/enable true
       rosservice call /mikrokopter/mikrokopter_bridge/enable_external_control true
     Faults: rostopic pub -1 /sil_simulator/inject_fault std_msgs/String "blank_camera 1"
     (see src/nodes/sil_simulator.cpp for the list). Headless unless rviz:=true.
     autopilot:=mavlink: the simulator plays a PX4 (sim::SimulatedMavlinkAutopilot) instead of
     the FlightCtrl, and onboard.launch starts the MAVLink bridge (mavlink_bridge.launch) with
     the filters on its REP-103 IMU; the link is UDP on loopback (mavlink_link:=udp, ports
     mavlink_bridge_port, mavlink_sim_port) or the PTY at link_path (mavlink_link:=pty). Enable
     with rosservice call /mikrokopter/mavlink_bridge/enable_external_control true. -->
<launch>
  <!-- mikrokopter | mavlink -->
  <arg name="autopilot" default="mikrokopter"/>
  <arg name="mavlink_link" default="udp"/>
  <arg name="mavlink_bridge_port" default="14540"/>
  <arg name="mavlink_sim_port" default="14580"/>
  <arg name="rviz" default="false"/>
  <arg name="record" default="false"/>
  <arg name="link_path" default="/tmp/pole_quad_sil_tty"/>
  <arg name="start_x" default="-2.0"/>
  <arg name="start_y" default="0.0"/>
  <arg name="start_height" default="1.0"/>
  <arg name="camera_rate" default="100.0"/>
  <arg name="seed" default="1"/>
  <arg name="tracker_backend" default="ransac"/>
  <!-- The controller's estimates: filter_state or odometry (onboard.launch) -->
  <arg name="estimate_input" default="filter_state"/>
  <!-- The bridge's command watchdog in the SIL. Every trip is latched (the vehicle stays with
       the pilot until enabled again), and this host also renders the camera and runs the test
       load: a 50 ms scheduling stall here ended whole SIL flights (sil_hover, load ~10 on 2
       cores). 0.15 s still hands back within 0.3 s of the last command when the
       estimation/control manager dies. The vehicle keeps config/mikrokopter.yaml's 0.05 s. -->
  <arg name="bridge_watchdog_timeout_s" default="0.15"/>
  <!-- The simulated FlightCtrl's watchdog (config/sil_simulator.yaml: the stock 5.1 s, any
       frame resets it); 0.5 and false give the short 'b'-only watchdog. -->
  <arg name="fc_timeout_s" default="5.1"/>
  <arg name="fc_timeout_any_frame" default="true"/>
  <!-- The pole's TRUE diameter in the simulator; the onboard stack keeps its configured 0.15 m
       (config/pole_tracker.yaml, horizontal_ekf.yaml): a different value here is the fault
       "wrong configured diameter". -->
  <arg name="true_pole_diameter" default="0.15"/>

  <node pkg="pole_quad" type="sil_simulator" name="sil_simulator" output="screen" required="true">
    <rosparam file="$(find pole_quad)/config/mikrokopter.yaml" command="load"/>
    <rosparam file="$(find pole_quad)/config/sil_simulator.yaml" command="load"/>
    <param name="link_path" value="$(arg link_path)"/>
    <param name="start_x_m" value="$(arg start_x)"/>
    <param name="start_y_m" value="$(arg start_y)"/>
    <param name="start_height_m" value="$(arg start_height)"/>
    <param name="camera_rate_hz" value="$(arg camera_rate)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="extern_timeout_s" value="$(arg fc_timeout_s)"/>
    <param name="extern_timeout_any_frame" value="$(arg fc_timeout_any_frame)"/>
    <param name="pole_diameter_m" value="$(arg true_pole_diameter)"/>
    <param name="autopilot" value="$(arg autopilot)"/>
    <param name="mavlink_link" value="$(arg mavlink_link)"/>
    <param name="mavlink_udp_port" value="$(arg mavlink_sim_port)"/>
    <param name="mavlink_bridge_port" value="$(arg mavlink_bridge_port)"/>
  </node>

  <include file="$(find pole_quad)/launch/onboard.launch">
    <arg name="serial_device" value="$(arg link_path)"/>
    <arg name="tracker_backend" value="$(arg tracker_backend)"/>
    <arg name="estimate_input" value="$(arg estimate_input)"/>
    <arg name="autopilot" value="$(arg autopilot)"/>
    <arg name="mavlink_transport" value="$(eval 'serial' if mavlink_link == 'pty' else 'udp')"/>
    <arg name="mavlink_udp_port" value="$(arg mavlink_bridge_port)"/>
    <arg name="mavlink_serial_device" value="$(arg link_path)"/>
  </include>
  <param name="/mikrokopter/mikrokopter_bridge/watchdog_timeout_s"
         value="$(arg bridge_watchdog_timeout_s)"/>
  <!-- The MAVLink bridge's set-point staleness, for the same reason as the watchdog above. -->
  <param if="$(eval autopilot == 'mavlink')" name="/mikrokopter/mavlink_bridge/command_timeout_s"
         value="$(arg bridge_watchdog_timeout_s)"/>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find pole_quad)/rviz/pole_quad.rviz"/>
  <include if="$(arg record)" file="$(find pole_quad)/launch/record.launch"/>
</launch>
