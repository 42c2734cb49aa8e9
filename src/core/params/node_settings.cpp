#include "pole_quad/params/node_settings.h"

namespace pole_quad {
namespace params {

constexpr Change kS = Change::kStartup;
constexpr Change kR = Change::kReconfigurable;

namespace {
const std::vector<std::string> kImuFrames = {"paper_frd", "rep103_flu"};
}

const Table<TrackerNodeSettings>& trackerNodeSettingsTable() {
  static const Table<TrackerNodeSettings> t = [] {
    Table<TrackerNodeSettings> t;
    using N = TrackerNodeSettings;
    t.add("expected_rate_hz", POLE_QUAD_MEMBER(N, expected_rate_hz), closed(0.0, 1000.0), "Hz", kS,
          "Camera rate for the stream diagnostics before a median interval exists (0: none)");
    t.add("fault_warn_s", POLE_QUAD_MEMBER(N, fault_warn_s), closed(0.0, 3600.0), "s", kS,
          "The status stays WARN this long after a missing or late frame");
    t.add("use_prediction", POLE_QUAD_MEMBER(N, use_prediction), {}, "", kR,
          "Centre the search on lines predicted from estimation/horizontal");
    t.add("debug_image_rate_hz", POLE_QUAD_MEMBER(N, debug_image_rate_hz), closed(0.0, 1000.0),
          "Hz", kS, "pole_tracker/debug_image at most this often, while subscribed (0: never)");
    return t;
  }();
  return t;
}

const Table<HorizontalEkfNodeSettings>& horizontalEkfNodeSettingsTable() {
  static const Table<HorizontalEkfNodeSettings> t = [] {
    Table<HorizontalEkfNodeSettings> t;
    using N = HorizontalEkfNodeSettings;
    t.add("imu_frame", POLE_QUAD_MEMBER(N, imu_frame), {}, "", kS,
          "Convention of mikrokopter/imu: paper_frd (the bridge) or rep103_flu", kImuFrames);
    t.add("pole_frame", POLE_QUAD_MEMBER(N, pole_frame), {}, "", kS,
          "REP-103 z-up pole frame of the odometry and tf");
    t.add("paper_frame", POLE_QUAD_MEMBER(N, paper_frame), {}, "", kS,
          "The paper's W (z down): frame_id of estimation/horizontal");
    t.add("base_frame", POLE_QUAD_MEMBER(N, base_frame), {}, "", kS, "Vehicle frame of the tf");
    t.add("publish_tf", POLE_QUAD_MEMBER(N, publish_tf), {}, "", kS,
          "Broadcast the pole frame's transform (tf_mode says which)");
    t.add("tf_mode", POLE_QUAD_MEMBER(N, tf_mode), {}, "", kS,
          "base_child (pole_frame -> base_frame) or odom_child (odom_frame -> pole_frame, from "
          "another source's odom_frame -> base_frame)",
          {"base_child", "odom_child"});
    t.add("odom_frame", POLE_QUAD_MEMBER(N, odom_frame), {}, "", kS,
          "With tf_mode odom_child: the parent of pole_frame and of base_frame");
    t.add("pole_marker_height_m", POLE_QUAD_MEMBER(N, pole_marker_height_m), positive(100.0), "m",
          kS, "Height of the pole marker for rviz");
    return t;
  }();
  return t;
}

const Table<AltitudeKfNodeSettings>& altitudeKfNodeSettingsTable() {
  static const Table<AltitudeKfNodeSettings> t = [] {
    Table<AltitudeKfNodeSettings> t;
    using N = AltitudeKfNodeSettings;
    t.add("imu_frame", POLE_QUAD_MEMBER(N, imu_frame), {}, "", kS,
          "Convention of mikrokopter/imu: paper_frd (the bridge) or rep103_flu", kImuFrames);
    t.add("pole_frame", POLE_QUAD_MEMBER(N, pole_frame), {}, "", kS, "REP-103 z-up pole frame");
    t.add("paper_frame", POLE_QUAD_MEMBER(N, paper_frame), {}, "", kS,
          "The paper's W (z down): frame_id of estimation/altitude");
    t.add("base_frame", POLE_QUAD_MEMBER(N, base_frame), {}, "", kS, "Vehicle frame");
    return t;
  }();
  return t;
}

const Table<ControllerNodeSettings>& controllerNodeSettingsTable() {
  static const Table<ControllerNodeSettings> t = [] {
    Table<ControllerNodeSettings> t;
    using N = ControllerNodeSettings;
    t.add("pole_frame", POLE_QUAD_MEMBER(N, pole_frame), {}, "", kS,
          "Set-points in this frame are REP-103 (z = height); the odometry input's frame_id");
    t.add("paper_frame", POLE_QUAD_MEMBER(N, paper_frame), {}, "", kS,
          "Set-points in this frame are the paper's W (z down)");
    t.add("setpoint_source", POLE_QUAD_MEMBER(N, setpoint_source), {}, "", kS,
          "topic (control/setpoint messages) or joystick (the pad moves the set-point)",
          {"topic", "joystick"});
    t.add("joystick_buttons_enable", POLE_QUAD_MEMBER(N, joystick_buttons_enable), {}, "", kS,
          "In joystick mode: Start (with the dead-man) enables, Back disables");
    t.add("estimate_input", POLE_QUAD_MEMBER(N, estimate_input), {}, "", kS,
          "filter_state (pole_quad/FilterState on estimation/horizontal and estimation/altitude) "
          "or odometry (nav_msgs/Odometry on their /odometry, REP-103 pole_frame -> base_frame)",
          {"filter_state", "odometry"});
    t.add("base_frame", POLE_QUAD_MEMBER(N, base_frame), {}, "", kS,
          "child_frame_id the odometry input requires (its twist's frame)");
    return t;
  }();
  return t;
}

const Table<BridgeNodeSettings>& bridgeNodeSettingsTable() {
  static const Table<BridgeNodeSettings> t = [] {
    Table<BridgeNodeSettings> t;
    using N = BridgeNodeSettings;
    t.add("device", POLE_QUAD_MEMBER(N, device), {}, "", kS,
          "Serial device (a /dev/serial/by-id/ path survives replugging)");
    t.add("frame_id", POLE_QUAD_MEMBER(N, frame_id), {}, "", kS,
          "Imu frame: the paper's body frame B (x forward, z down)");
    t.add("sonar_frame_id", POLE_QUAD_MEMBER(N, sonar_frame_id), {}, "", kS, "Range frame");
    t.add("reconnect_period_s", POLE_QUAD_MEMBER(N, reconnect_period_s), positive(60.0), "s", kS,
          "Retry period while the device is missing");
    t.add("tick_period_s", POLE_QUAD_MEMBER(N, tick_period_s), positive(0.1), "s", kS,
          "Serial poll period");
    t.add("battery_period_s", POLE_QUAD_MEMBER(N, battery_period_s), positive(60.0), "s", kS,
          "BatteryState at most this often");
    t.add("publish_range", POLE_QUAD_MEMBER(N, publish_range), {}, "", kS,
          "Publish the sonar (the FC's altitude channel) as sensor_msgs/Range");
    t.add("range_min_m", POLE_QUAD_MEMBER(N, range_min_m), closed(0.0, 10.0), "m", kS,
          "Range min_range");
    t.add("range_max_m", POLE_QUAD_MEMBER(N, range_max_m), closed(0.0, 20.0), "m", kS,
          "Range max_range");
    t.add("range_fov_rad", POLE_QUAD_MEMBER(N, range_fov_rad), positive(3.2), "rad", kS,
          "Range field_of_view");
    t.add("angle_stddev_rad", POLE_QUAD_MEMBER(N, angle_stddev_rad), closed(0.0, 1.0), "rad", kS,
          "Attitude noise reported in the Imu covariance");
    t.add("rate_stddev_radps", POLE_QUAD_MEMBER(N, rate_stddev_radps), closed(0.0, 10.0), "rad/s",
          kS, "Rate noise reported in the Imu covariance");
    t.add("acc_stddev_mps2", POLE_QUAD_MEMBER(N, acc_stddev_mps2), closed(0.0, 10.0), "m/s^2", kS,
          "Acceleration noise reported in the Imu covariance");
    t.add("latency_window", POLE_QUAD_MEMBER(N, latency_window), closed(1, 1000000), "samples", kS,
          "Command latency statistics over this many commands");
    return t;
  }();
  return t;
}

}  // namespace params
}  // namespace pole_quad
