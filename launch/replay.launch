<!-- Live replay: plays a recorded flight with rosbag play clock through the real
     onboard nodelets (launch/onboard.launch without the MikroKopter bridge), on simulated
     time (use_sim_time), to check the ROS wiring itself. The deterministic, faster-than-
     real-time replay is rosrun pole_quad replay_flight.
       roslaunch pole_quad replay.launch bag:=/path/flight.bag [retrack:=false] [rate:=1]
     Remapping, so that the recorded outputs do not clash with the live ones: the bag's
     estimation/*, tf, commands, controller mode and diagnostics are played under
     /recorded/... (compare the live estimation/horizontal with /recorded/estimation/horizontal).
     retrack:=true (default) re-runs the tracker on the recorded images and plays the
     recorded lines as /recorded/pole/lines; retrack:=false plays the recorded pole/lines to
     the EKF and hides the images from the tracker (/recorded/camera/image_raw). -->
<launch>
  <arg name="bag"/>
  <arg name="rate" default="1.0"/>
  <arg name="start" default="0.0"/>
  <arg name="retrack" default="true"/>
  <arg name="delay" default="2.0"/>  <!-- [s] of wall time for the nodelets to start -->
  <arg name="required" default="false"/>  <!-- true: the launch ends with the bag -->

  <param name="use_sim_time" value="true"/>

  <include file="$(find pole_quad)/launch/onboard.launch">
    <arg name="start_bridge" value="false"/>
  </include>

  <arg name="always" value="/estimation/horizontal:=/recorded/estimation/horizontal
    /estimation/altitude:=/recorded/estimation/altitude
    /estimation/horizontal/odometry:=/recorded/estimation/horizontal/odometry
    /estimation/altitude/odometry:=/recorded/estimation/altitude/odometry
    /tf:=/recorded/tf /diagnostics:=/recorded/diagnostics /control/mode:=/recorded/control/mode
    /mikrokopter/attitude_thrust_command:=/recorded/mikrokopter/attitude_thrust_command"/>
  <arg name="vision" value="$(eval '/pole/lines:=/recorded/pole/lines' if retrack else '/camera/image_raw:=/recorded/camera/image_raw')"/>

  <node pkg="rosbag" type="play" name="flight_player" output="screen" required="$(arg required)"
        args="--clock --delay=$(arg delay) --rate=$(arg rate) --start=$(arg start) $(arg bag)
              $(arg always) $(arg vision)"/>
</launch>
