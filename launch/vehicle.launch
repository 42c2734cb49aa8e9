<!-- The vehicle: the camera driver, the onboard stack (launch/onboard.launch: tracker,
     horizontal EKF, altitude KF, controller) in one nodelet manager so that images reach the
     tracker without a copy, and the MikroKopter bridge on the real serial device in its own
     manager (a crash of the first then only stops the commands: the bridge hands back).

       ROS_IP=127.0.0.1 roslaunch pole_quad vehicle.launch camera_device:=/dev/v4l/by-id/... \
           serial_device:=/dev/serial/by-id/... baud:=57600

     Exposure (ROS 1 has no authentication: whoever reaches the master or a node's port can
     publish commands or call the enable services; see docs/vehicle_setup.md "Network exposure"):
     every node started here gets ROS_IP=$(arg ros_ip), loopback by default, which makes the
     master and every TCPROS server listen on 127.0.0.1 only. Start roslaunch itself with the
     same ROS_IP (it may start the master). roscpp's XML-RPC slave port still listens on all
     interfaces whatever ROS_IP says (measured here): fence the vehicle with a firewall.

     Optional ground station (ground_station:=HOST): rviz and joy_node run there, started over
     ssh by roslaunch through a <machine> tag. Then ROS must be reachable from HOST: pass
     ros_ip:=<the vehicle's address on the link to HOST> (and export the same ROS_IP and
     ROS_MASTER_URI=http://<that address>:11311 before roslaunch), ground_station_ip:=<HOST's
     address> (what its nodes advertise), and have on HOST an env-loader script that sources
     its ROS setup (ground_station_env_loader:=, default the Noetic one) and a key-based ssh
     login for ground_station_user. The host must be in ~/.ssh/known_hosts (roslaunch uses
     paramiko and refuses unknown keys).

     Both switches stay off at start:
       rosservice call /pole_controller/enable true
       rosservice call /mikrokopter/mikrokopter_bridge/enable_external_control true
     (or, with setpoint_source:=joystick, Start + LB on the pad enables the controller). -->
<launch>
  <arg name="camera_device" default="/dev/video0"/>
  <arg name="camera_frame_rate" default="100.0"/>
  <arg name="camera_info_url" default="package://pole_quad/config/camera_ps3eye_320x240.yaml"/>
  <arg name="serial_device" default="/dev/ttyUSB0"/>
  <arg name="baud" default="57600"/>
  <arg name="tracker_backend" default="ransac"/>
  <arg name="worker_threads" default="4"/>
  <!-- topic: control/setpoint messages; joystick: the gamepad on /joy moves the set-point -->
  <arg name="setpoint_source" default="topic"/>
  <!-- This vehicle's own parameter values, loaded after config/*.yaml (onboard.launch). -->
  <arg name="vehicle_config" default=""/>
  <!-- The address ROS binds to and advertises on this machine: loopback unless a ground
       station (or any other machine) must reach the vehicle. -->
  <arg name="ros_ip" default="127.0.0.1"/>

  <arg name="ground_station" default=""/>
  <arg name="ground_station_ip" default="$(arg ground_station)"/>
  <arg name="ground_station_user" default="$(optenv USER pilot)"/>
  <arg name="ground_station_env_loader" default="/opt/ros/noetic/env.sh"/>
  <arg name="rviz" default="true"/>
  <arg name="rviz_config" default="$(find pole_quad)/rviz/pole_quad.rviz"/>
  <arg name="joy" default="true"/>
  <arg name="joy_device" default="/dev/input/js0"/>
  <arg name="use_ground_station" value="$(eval ground_station != '')"/>
  <!-- record:=true runs launch/record.launch beside the stack (bag_prefix: its -o prefix,
       an existing directory; record_images: raw | none). -->
  <arg name="record" default="false"/>
  <arg name="bag_prefix" default="$(env HOME)/pole_quad"/>
  <arg name="record_images" default="raw"/>

  <env name="ROS_IP" value="$(arg ros_ip)"/>

  <machine if="$(arg use_ground_station)" name="ground_station" address="$(arg ground_station)"
           user="$(arg ground_station_user)" env-loader="$(arg ground_station_env_loader)"
           default="never" timeout="20"/>

  <include file="$(find pole_quad)/launch/onboard.launch">
    <arg name="serial_device" value="$(arg serial_device)"/>
    <arg name="baud" value="$(arg baud)"/>
    <arg name="tracker_backend" value="$(arg tracker_backend)"/>
    <arg name="worker_threads" value="$(arg worker_threads)"/>
    <arg name="setpoint_source" value="$(arg setpoint_source)"/>
    <arg name="vehicle_config" value="$(arg vehicle_config)"/>
  </include>
  <include file="$(find pole_quad)/launch/camera.launch">
    <arg name="manager" value="onboard_manager"/>
    <arg name="start_manager" value="false"/>
    <arg name="device" value="$(arg camera_device)"/>
    <arg name="frame_rate" value="$(arg camera_frame_rate)"/>
    <arg name="camera_info_url" value="$(arg camera_info_url)"/>
  </include>

  <include if="$(arg record)" file="$(find pole_quad)/launch/record.launch">
    <arg name="prefix" value="$(arg bag_prefix)"/>
    <arg name="images" value="$(arg record_images)"/>
  </include>

  <group if="$(arg use_ground_station)">
    <node if="$(arg rviz)" machine="ground_station" pkg="rviz" type="rviz" name="rviz"
          args="-d $(arg rviz_config)">
      <env name="ROS_IP" value="$(arg ground_station_ip)"/>
    </node>
    <node if="$(arg joy)" machine="ground_station" pkg="joy" type="joy_node" name="joy_node">
      <env name="ROS_IP" value="$(arg ground_station_ip)"/>
      <param name="dev" value="$(arg joy_device)"/>
      <param name="deadzone" value="0.0"/>  <!-- the controller applies its own deadband -->
      <!-- joy_node publishes only on change: repeat at 20 Hz so that a stick held still does
           not trip the controller's 0.5 s Joy timeout (which freezes the set-point). -->
      <param name="autorepeat_rate" value="20.0"/>
    </node>
  </group>
</launch>
