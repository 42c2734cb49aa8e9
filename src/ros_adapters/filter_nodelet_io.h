// The input and output the horizontal EKF and the altitude KF nodelets share: the IMU messages
// converted in ~imu_frame's convention and counted, and the estimate published twice, as
// pole_quad/FilterState in the paper's W and as nav_msgs/Odometry in REP-103.
#pragma once

#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>

#include <Eigen/Dense>
#include <cstdint>
#include <string>
#include <vector>

#include "pole_quad/FilterState.h"
#include "pole_quad/estimation/imu_sample.h"
#include "pole_quad/estimation/measurement_outcome.h"
#include "ros_adapters/filter_state_msg.h"
#include "ros_adapters/ros_conventions.h"

namespace pole_quad {
namespace nodelets_ros {

class ImuInput {
 public:
  // Reads ~imu_frame; when it is neither convention, paper_frd is kept and the returned message
  // (empty otherwise) says so, for the nodelet to log under its name.
  std::string readFrame(const ros::NodeHandle& pnh) {
    std::string name;
    if (ros_conventions::readImuFrameParam(pnh, &frame_, &name)) return "";
    return "~imu_frame '" + name + "' is neither paper_frd nor rep103_flu; using paper_frd";
  }
  // False when m is no usable sample (imuSampleFromMsg). No lock: the frame is set in onInit.
  bool convert(const sensor_msgs::Imu& m, estimation::ImuSample* s) const {
    return ros_conventions::imuSampleFromMsg(m, frame_, s);
  }
  // Under the nodelet's mutex: counts a message received, and refused unless `converted`.
  bool count(bool converted) {
    ++received_;
    if (!converted) ++refused_;
    return converted;
  }
  uint64_t received() const { return received_; }
  uint64_t refused() const { return refused_; }

 private:
  ros_conventions::ImuFrame frame_ = ros_conventions::ImuFrame::kPaperFrd;
  uint64_t received_ = 0, refused_ = 0;
};

// The pose the horizontal EKF's odometry carries: x, y, their velocities, roll and pitch from
// the EKF ([x, y, vx, vy, roll, pitch, ...]); z and vz from the altitude KF's latest estimate (0,
// variance 1e6, before one arrived); yaw from the IMU. What the controller's odometry input reads
// back (control/odometry_estimate_input.h).
struct AltitudeForPose {
  bool have = false;
  double z_m = 0.0, vz_mps = 0.0, z_var = 1e6;
};
template <class State, class Covariance>
ros_conventions::PaperPose horizontalOdometryPose(const State& x, const Covariance& P,
                                                  const AltitudeForPose& alt, double imu_yaw_rad,
                                                  double yaw_var) {
  ros_conventions::PaperPose pose;
  pose.position_m << x[0], x[1], alt.have ? alt.z_m : 0.0;
  pose.velocity_mps << x[2], x[3], alt.have ? alt.vz_mps : 0.0;
  pose.attitude_rad << x[4], x[5], imu_yaw_rad;
  pose.position_cov.setZero();
  pose.position_cov.template topLeftCorner<2, 2>() = P.template topLeftCorner<2, 2>();
  pose.position_cov(2, 2) = alt.have ? alt.z_var : 1e6;
  pose.velocity_cov.setZero();
  pose.velocity_cov.template topLeftCorner<2, 2>() = P.template block<2, 2>(2, 2);
  pose.velocity_cov(2, 2) = 1e6;
  pose.attitude_var << P(4, 4), P(5, 5), yaw_var;
  return pose;
}

// The altitude KF's odometry: z, vz ([z, vz]) and the IMU's roll and pitch (no yaw); x and y
// unknown (variance 1e6), no attitude estimated.
inline ros_conventions::PaperPose altitudeOdometryPose(const Eigen::Vector2d& x,
                                                       const Eigen::Matrix2d& P,
                                                       const Eigen::Vector3d& imu_attitude_rad) {
  ros_conventions::PaperPose pose;
  pose.position_m << 0.0, 0.0, x[0];
  pose.velocity_mps << 0.0, 0.0, x[1];
  pose.attitude_rad << imu_attitude_rad.x(), imu_attitude_rad.y(), 0.0;
  pose.position_cov = Eigen::Vector3d(1e6, 1e6, P(0, 0)).asDiagonal();
  pose.velocity_cov = Eigen::Vector3d(1e6, 1e6, P(1, 1)).asDiagonal();
  pose.attitude_var << 1e6, 1e6, 1e6;
  return pose;
}

// FilterState on `topic` (frame ~paper_frame) and Odometry on `topic`/odometry (~pole_frame ->
// ~base_frame), both with the stamp of the input fused.
class FilterOutput {
 public:
  // Settings: the node's settings struct (pole_frame, paper_frame, base_frame).
  template <class Settings>
  void advertise(ros::NodeHandle& nh, const std::string& topic, const Settings& s) {
    paper_frame_ = s.paper_frame;
    pole_frame_ = s.pole_frame;
    base_frame_ = s.base_frame;
    state_pub_ = nh.advertise<FilterState>(topic, 5);
    odom_pub_ = nh.advertise<nav_msgs::Odometry>(topic + "/odometry", 5);
  }

  // Returns the odometry, whose header and child frame a tf of the same pose takes.
  template <int N>
  nav_msgs::OdometryConstPtr publish(const ros::Time& stamp, const std::vector<std::string>& names,
                                     const Eigen::Matrix<double, N, 1>& x,
                                     const Eigen::Matrix<double, N, N>& P,
                                     const estimation::OutcomeCounters& counters,
                                     const ros_conventions::PaperPose& pose) {
    state_pub_.publish(makeFilterState(stamp, paper_frame_, names, x, P, counters));
    nav_msgs::OdometryPtr o(new nav_msgs::Odometry);
    o->header.stamp = stamp;
    o->header.frame_id = pole_frame_;
    o->child_frame_id = base_frame_;
    ros_conventions::fillOdometry(pose, o.get());
    odom_pub_.publish(o);
    return o;
  }

 private:
  std::string paper_frame_ = "pole_ned", pole_frame_ = "pole", base_frame_ = "base_link";
  ros::Publisher state_pub_, odom_pub_;
};

// The delayed core's states (FilterState on `topic`, frame ~paper_frame), stamped with the input
// each was fused at: what a replay reproduces bit for bit (horizontal_estimator.h). Not for the
// controller: they are a horizon old.
class DelayedStateOutput {
 public:
  void advertise(ros::NodeHandle& nh, const std::string& topic, const std::string& paper_frame) {
    paper_frame_ = paper_frame;
    pub_ = nh.advertise<FilterState>(topic, 10);
  }
  template <int N>
  void publish(double stamp_s, const std::vector<std::string>& names,
               const Eigen::Matrix<double, N, 1>& x, const Eigen::Matrix<double, N, N>& P,
               std::uint64_t updates, std::uint64_t rejections) {
    const FilterStatePtr s = makeFilterState(ros::Time(stamp_s), paper_frame_, names, x, P,
                                             estimation::OutcomeCounters());
    s->updates = static_cast<uint32_t>(updates);
    s->rejections = static_cast<uint32_t>(rejections);
    pub_.publish(s);
  }

 private:
  std::string paper_frame_ = "pole_ned";
  ros::Publisher pub_;
};

}  // namespace nodelets_ros
}  // namespace pole_quad
