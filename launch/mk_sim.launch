<!-- The MikroKopter link in simulation: the simulated FlightCtrl on a pseudo-terminal linked
     at $(arg link_path), and the real bridge opening it as its serial device. The same topics
     as launch/mikrokopter_bridge.launch; faults: rostopic pub /simulated_flight_ctrl/inject_fault
     std_msgs/String "garbage 40" (or bad_crc N, truncated N, hang S, disconnect S). -->
<launch>
  <arg name="link_path" default="/tmp/pole_quad_mk_sim_tty"/>
  <arg name="baud" default="57600"/>
  <arg name="manager" default="mikrokopter_manager"/>
  <arg name="start_manager" default="true"/>

  <node pkg="pole_quad" type="simulated_flight_ctrl" name="simulated_flight_ctrl" output="screen">
    <rosparam file="$(find pole_quad)/config/mikrokopter.yaml" command="load"/>
    <param name="link_path" value="$(arg link_path)"/>
    <param name="baud" value="$(arg baud)"/>
  </node>
  <include file="$(find pole_quad)/launch/mikrokopter_bridge.launch">
    <arg name="device" value="$(arg link_path)"/>
    <arg name="baud" value="$(arg baud)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="start_manager" value="$(arg start_manager)"/>
  </include>
</launch>
