<?xml version="1.0"?>
<package format="2">
  <name>pole_quad</name>
  <version>0.1.0</version>
  <description>
    100 Hz monocular position-based visual servoing that holds a quadrotor about a
    metre from a vertical pole (Sa and Corke): Hough bootstrap and RANSAC line
    tracker, Plücker-line EKF fused with IMU, altitude Kalman filter, nested PI/P
    control and a MikroKopter serial bridge, as nodelets, with an offline and a
    software-in-the-loop simulator.
  </description>
  <maintainer email="maintainers@users.noreply.polequad.example">pole_quad maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <build_depend>message_generation</build_depend>
  <build_export_depend>message_runtime</build_export_depend>
  <exec_depend>message_runtime</exec_depend>

  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>dynamic_reconfigure</depend>
  <depend>std_msgs</depend>
  <build_depend>std_srvs</build_depend>  <!-- the bridge and controller nodelets use it; not exported -->
  <exec_depend>std_srvs</exec_depend>
  <depend>sensor_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <build_depend>visualization_msgs</build_depend>  <!-- the EKF nodelet's pole marker; not exported -->
  <exec_depend>visualization_msgs</exec_depend>
  <depend>diagnostic_msgs</depend>
  <depend>diagnostic_updater</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_geometry_msgs</depend>
  <depend>cv_bridge</depend>
  <depend>image_transport</depend>
  <depend>camera_info_manager</depend>
  <depend>rosbag</depend>
  <depend>roslib</depend>  <!-- replay_flight finds config/ with ros::package -->
  <depend>eigen</depend>
  <depend>libopencv-dev</depend>
  <!-- visp (ViSP's moving-edge tracker) is optional: CMakeLists.txt finds it QUIET and builds
       the "visp" tracker backend only when it is there; the default backend (ransac) and every
       test run without it. Install it (rosdep key visp) to use tracker_backend:=visp. -->
  <depend>boost</depend>
  <depend>yaml-cpp</depend>  <!-- the calibration-file check in the core -->
  <!-- pymavlink (its mavgen generates the MAVLink bridge's C headers at build time) is not
       declared: Debian 12 has no package of it, and the rosdep key for its PyPI release
       (python3-pymavlink-pip) is not in every rosdistro database and would install it
       unpinned. scripts/install_deps (make deps) installs the pinned release with pip into the
       system python3 the build uses; CMakeLists.txt stops with that advice when it is missing. -->

  <!-- roslaunch runs the launch files; the installed scripts call roslaunch (run_demo,
       long_flight, record_bags.sh), rostopic and rosparam (record_bags.sh). -->
  <exec_depend>roslaunch</exec_depend>
  <exec_depend>rostopic</exec_depend>
  <exec_depend>rosparam</exec_depend>
  <!-- The ground-station side: sim.launch starts rviz with rviz:=true, vehicle.launch starts
       rviz and joy_node on the ground station (ground_station:=HOST). Neither is needed to
       build or test. joy is not packaged in Debian 12: a Debian ground station builds it from
       source or runs vehicle.launch with joy:=false. -->
  <exec_depend>rviz</exec_depend>
  <exec_depend>joy</exec_depend>
  <!-- demo_report and long_flight_summary (rosbag's Python API comes with rosbag). -->
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>

  <test_depend>rostest</test_depend>
  <test_depend>roslaunch</test_depend>  <!-- roslaunch_add_file_check -->
  <test_depend>gtest</test_depend>
  <test_depend>rosbash</test_depend>  <!-- scripts/check_rosrun runs every tool with rosrun -->

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
