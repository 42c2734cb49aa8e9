// The nodes' own settings that belong to no algorithm (frames, periods of the ROS side, the
// sensor noise the bridge reports): plain structs with their defaults, and their tables, so
// that every parameter a nodelet reads is declared once (params/param_table.h) and documented
// in docs/parameters.md.
#pragma once

#include <string>

#include "pole_quad/params/param_table.h"

namespace pole_quad {
namespace params {

struct TrackerNodeSettings {
  // Stream diagnostics: nominal frame rate before 5 stamp intervals give a median; 0 = none [Hz].
  double expected_rate_hz = 100.0;
  double fault_warn_s = 2.0;    // status stays WARN this long after a missing / late frame [s]
  bool use_prediction = false;  // centre the search on lines predicted from the EKF
  double debug_image_rate_hz = 10.0;  // pole_tracker/debug_image at most this often; 0 = off
};

struct HorizontalEkfNodeSettings {
  std::string imu_frame = "paper_frd";   // paper_frd (the MikroKopter bridge) | rep103_flu
  std::string pole_frame = "pole";       // REP-103 z-up pole frame of the odometry and tf
  std::string paper_frame = "pole_ned";  // the paper's W (z down): frame_id of the estimate
  std::string base_frame = "base_link";
  bool publish_tf = true;
  // Where the pole frame hangs in the tf tree: base_child (pole -> base_link, the pole frame the
  // root) or odom_child (odom_frame -> pole, from another source's odom_frame -> base_link, so
  // that the stack coexists with an autopilot's or a VIO's odometry).
  std::string tf_mode = "base_child";
  std::string odom_frame = "odom";
  double pole_marker_height_m = 3.0;  // the rviz cylinder [m]
};

struct AltitudeKfNodeSettings {
  std::string imu_frame = "paper_frd";
  std::string pole_frame = "pole";
  std::string paper_frame = "pole_ned";
  std::string base_frame = "base_link";
};

struct ControllerNodeSettings {
  std::string pole_frame = "pole";  // set-points in this frame are REP-103 (z = height); odometry
  std::string paper_frame = "pole_ned";   // ... in this one the paper's W (z down)
  std::string setpoint_source = "topic";  // topic (control/setpoint) | joystick
  bool joystick_buttons_enable = true;    // in joystick mode: Start enables, Back disables
  // filter_state (estimation/horizontal, estimation/altitude) | odometry (their /odometry)
  std::string estimate_input = "filter_state";
  std::string base_frame = "base_link";  // child_frame_id the odometry input requires
};

struct BridgeNodeSettings {
  std::string device = "/dev/ttyUSB0";
  std::string frame_id = "mk_body_frd";  // Imu frame: the paper's body frame B
  std::string sonar_frame_id = "mk_sonar";
  double reconnect_period_s = 0.5;  // retry period while the device is missing [s]
  double tick_period_s = 0.001;     // serial poll period [s]
  double battery_period_s = 0.1;    // BatteryState at most this often [s]
  bool publish_range = true;        // sonar through the FC's altitude channel
  double range_min_m = 0.1;         // sensor_msgs/Range limits [m]
  double range_max_m = 3.0;
  double range_fov_rad = 0.5;
  double angle_stddev_rad = 0.005;  // reported in the Imu covariances
  double rate_stddev_radps = 0.05;
  double acc_stddev_mps2 = 0.3;
  int latency_window = 1000;  // command latency statistics over this many samples
};

const Table<TrackerNodeSettings>& trackerNodeSettingsTable();
const Table<HorizontalEkfNodeSettings>& horizontalEkfNodeSettingsTable();
const Table<AltitudeKfNodeSettings>& altitudeKfNodeSettingsTable();
const Table<ControllerNodeSettings>& controllerNodeSettingsTable();
const Table<BridgeNodeSettings>& bridgeNodeSettingsTable();

}  // namespace params
}  // namespace pole_quad
