<!-- The vehicle's MikroKopter link: pole_quad/MikroKopterBridgeNodelet in a nodelet manager
     (its own, or the onboard stack's). Publishes mikrokopter/imu, mikrokopter/sonar,
     mikrokopter/battery, takes mikrokopter/attitude_thrust_command. External control stays
     off until: rosservice call /mikrokopter/mikrokopter_bridge/enable_external_control true
     The manager and the loader respawn (respawn_delay s) if they die; a respawned bridge
     starts with external control off. -->
<launch>
  <arg name="manager" default="mikrokopter_manager"/>
  <arg name="start_manager" default="true"/>
  <arg name="device" default="/dev/ttyUSB0"/>
  <arg name="baud" default="57600"/>
  <arg name="respawn_delay" default="1.0"/>

  <group ns="mikrokopter">
    <node if="$(arg start_manager)" pkg="nodelet" type="nodelet" name="$(arg manager)"
          args="manager" output="screen" respawn="true" respawn_delay="$(arg respawn_delay)"/>
    <node pkg="nodelet" type="nodelet" name="mikrokopter_bridge" output="screen"
          respawn="true" respawn_delay="$(arg respawn_delay)"
          args="load pole_quad/MikroKopterBridgeNodelet $(arg manager)">
      <rosparam file="$(find pole_quad)/config/mikrokopter.yaml" command="load"/>
      <param name="device" value="$(arg device)"/>
      <param name="baud" value="$(arg baud)"/>
    </node>
  </group>
</launch>
