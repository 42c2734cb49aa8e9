<!-- The vehicle's autopilot link over MAVLink 2: pole_quad/MavlinkBridgeNodelet in its own
     nodelet manager (like mikrokopter_bridge.launch, so that a crash of the estimation/control
     manager only stops the set-points and the autopilot's own failsafe and the bridge's
     hand-back act). In the namespace `mikrokopter` by default, so that the filters and the
     controller find mikrokopter/imu, mikrokopter/sonar, mikrokopter/battery and publish
     mikrokopter/attitude_thrust_command as with the MikroKopter; its imu is REP-103, so run the
     filters with imu_frame: rep103_flu. External control stays off until:
       rosservice call /mikrokopter/mavlink_bridge/enable_external_control true
     (refused, naming the check, unless the autopilot's HEARTBEAT is fresh, it is the autopilot
     configured and armed, attitude and IMU stream and TIMESYNC has converged). Set-up of PX4
     and ArduPilot: docs/vehicle_setup.md.
     PX4 SITL / companion over UDP: autopilot:=px4 udp_local_port:=14540 (replies go to the
     sender). ArduPilot over serial: autopilot:=ardupilot transport:=serial
     serial_device:=/dev/serial/by-id/... serial_baud:=921600. -->
<launch>
  <arg name="ns" default="mikrokopter"/>
  <arg name="manager" default="mavlink_manager"/>
  <arg name="start_manager" default="true"/>
  <arg name="autopilot" default="px4"/>
  <arg name="transport" default="udp"/>
  <arg name="udp_local_port" default="14540"/>
  <arg name="udp_remote_host" default="127.0.0.1"/>
  <arg name="udp_remote_port" default="0"/>
  <arg name="serial_device" default="/dev/ttyACM0"/>
  <arg name="serial_baud" default="921600"/>
  <arg name="target_system" default="1"/>
  <arg name="respawn_delay" default="1.0"/>

  <group ns="$(arg ns)">
    <node if="$(arg start_manager)" pkg="nodelet" type="nodelet" name="$(arg manager)"
          args="manager" output="screen" respawn="true" respawn_delay="$(arg respawn_delay)"/>
    <node pkg="nodelet" type="nodelet" name="mavlink_bridge" output="screen"
          respawn="true" respawn_delay="$(arg respawn_delay)"
          args="load pole_quad/MavlinkBridgeNodelet $(arg manager)">
      <param name="autopilot" value="$(arg autopilot)"/>
      <param name="transport" value="$(arg transport)"/>
      <param name="udp_local_port" value="$(arg udp_local_port)"/>
      <param name="udp_remote_host" value="$(arg udp_remote_host)"/>
      <param name="udp_remote_port" value="$(arg udp_remote_port)"/>
      <param name="serial_device" value="$(arg serial_device)"/>
      <param name="serial_baud" value="$(arg serial_baud)"/>
      <param name="target_system" value="$(arg target_system)"/>
    </node>
  </group>
</launch>
