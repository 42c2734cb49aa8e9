<!-- The demo mission of `make demo`: the software-in-the-loop flight of sim.launch (the
     bridge in its own manager, as on the vehicle),
     the recorder of record.launch, and the mission node flying config/missions/demo.yaml:
     RC hover about 2 m from the pole, enable, servo in to the 1.2 m stand-off, hold,
     side-step 0.3 m, climb 0.4 m, hold, hand back. The launch ends with the mission
     (required). scripts/run_demo wraps it and evaluates the bag.
     Args: prefix (bag path prefix), result_file (the mission's phase stamps, YAML),
     images (none | raw: raw camera images in the bag, 7.7 MB/s), rviz, seed, mission (a plan
     file), end_s (overrides the plan's end), record (false: no bag, e.g. scripts/long_flight
     records a smaller set itself). -->
<launch>
  <arg name="prefix" default="demo"/>
  <arg name="result_file" default=""/>
  <arg name="images" default="none"/>
  <arg name="rviz" default="false"/>
  <arg name="seed" default="1"/>
  <arg name="mission" default="$(find pole_quad)/config/missions/demo.yaml"/>
  <arg name="end_s" default=""/>
  <arg name="record" default="true"/>
  <!-- mikrokopter | mavlink (sim.launch: the simulated PX4 and the MAVLink bridge) -->
  <arg name="autopilot" default="mikrokopter"/>
  <arg name="bridge" value="$(eval 'mavlink_bridge' if autopilot == 'mavlink' else 'mikrokopter_bridge')"/>

  <include file="$(find pole_quad)/launch/sim.launch">
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="start_x" value="-2.0"/>
    <arg name="start_height" value="1.0"/>
    <arg name="autopilot" value="$(arg autopilot)"/>
  </include>
  <include if="$(arg record)" file="$(find pole_quad)/launch/record.launch">
    <arg name="prefix" value="$(arg prefix)"/>
    <arg name="images" value="$(arg images)"/>
    <arg name="extra" value="mission/phase mikrokopter/$(arg bridge)/latency_s"/>
  </include>
  <node pkg="pole_quad" type="mission" name="mission" output="screen" required="true">
    <rosparam file="$(arg mission)" command="load"/>
    <param name="result_file" value="$(arg result_file)"/>
    <param name="bridge_enable_service" value="mikrokopter/$(arg bridge)/enable_external_control"/>
    <param if="$(eval arg('end_s') != '')" name="end_s" value="$(arg end_s)"/>
  </node>
</launch>
