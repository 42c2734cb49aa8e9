<!-- Records what replay_flight and evaluate_flight need to replay and judge a flight:
     camera images and camera_info, IMU, sonar, battery, tracker lines, filter
     states (published and the delayed cores', which a replay reproduces bit for bit),
     commands, set-points, controller mode, Vicon, diagnostics, tf, and the
     simulator's exact truth when it exists. Include it from sim.launch (record:=true) or
     vehicle.launch, or launch it beside a running stack:
       roslaunch pole_quad record.launch prefix:=/data/flight
     Args:
       prefix       bag name prefix (rosbag record -o: a time stamp is appended; its
                    directory must exist - rosbag record does not create it)
       images       raw (default: camera/image_raw, 7.7 MB/s at 100 Hz) | compressed
                    (camera/image_raw/compressed: needs compressed_image_transport, which
                    Debian does not package - on a Noetic vehicle computer it exists;
                    replay_flight re-tracks raw images only) | none (lines only)
       compression  none | lz4 | bz2 (rosbag's per-chunk compression; lz4 is cheap)
       split_mb     split into files of this size [MB] (rosbag record split -size)
       vicon_topic  the vicon_bridge subject/segment topic
       minimal      true: only what replay_flight, evaluate_flight and the live nodelets of
                    replay.launch read (camera_info kept: the tracker, EKF and controller
                    need the calibration; no tf, diagnostics) - the regression bags of bags/
                    use it
       extra        more topics, space separated
     Topic names are relative: included inside a namespace, they follow it. -->
<launch>
  <arg name="prefix" default="pole_quad"/>
  <arg name="images" default="raw"/>
  <arg name="compression" default="none"/>
  <arg name="split_mb" default="1024"/>
  <arg name="vicon_topic" default="/vicon/pole_quad/pole_quad"/>
  <arg name="extra" default=""/>
  <arg name="minimal" default="false"/>

  <arg name="image_topics" value="$(eval {'raw': 'camera/image_raw', 'compressed': 'camera/image_raw/compressed', 'none': ''}[images])"/>
  <arg name="compression_flag" value="$(eval {'none': '', 'lz4': '--lz4', 'bz2': '--bz2'}[compression])"/>
  <arg name="topics" value="mikrokopter/imu mikrokopter/sonar mikrokopter/battery
    pole/lines estimation/horizontal estimation/altitude estimation/horizontal_delayed
    estimation/altitude_delayed control/setpoint control/mode
    mikrokopter/attitude_thrust_command control/desired_velocity sim/ground_truth camera/camera_info
    $(arg vicon_topic)"/>
  <arg name="context" value="$(eval '' if minimal else '/diagnostics /tf /tf_static')"/>

  <node pkg="rosbag" type="record" name="flight_recorder" output="screen"
        args="-o $(arg prefix) --split --size=$(arg split_mb) $(arg compression_flag)
              $(arg image_topics) $(arg topics) $(arg context) $(arg extra)"/>
</launch>
