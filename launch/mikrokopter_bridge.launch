<!-- The vehicle's MikroKopter link: pole_quad/MikroKopterBridgeNodelet in its own nodelet
     manager (launch/onboard.launch starts it so: a crash of the estimation/control manager
     must not take the bridge's watchdog with it; start_manager:=false loads it into an
     existing manager, for tests only). Publishes mikrokopter/imu, mikrokopter/sonar,
     mikrokopter/battery, takes mikrokopter/attitude_thrust_command. External control stays
     off until: rosservice call /mikrokopter/mikrokopter_bridge/enable_external_control true
     (refused, with the failed check named, unless the link streams and the battery is above
     preflight_min_battery_v). After any hand-back it is off again until that call.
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
