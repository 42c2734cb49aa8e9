// Where the paper's frames meet ROS's messages: the paper's world W and body B are
// z-down (eq. 1, W origin on the pole axis, B x forward / y right / z down); REP-103 wants
// z-up frames (x forward / y left / z up). The two are related by a rotation of pi about x,
// S = Rx(pi) = diag(1, -1, -1), its own inverse (geometry/frame_conventions.h). Every nodelet
// converts through here.
//
// Frames published (REP-105 style, the pole frame playing "odom"/"map"): "pole" = W turned
// by S (x towards the pole's side the vehicle faces, z up, origin on the pole axis at the
// ground), "base_link" = B turned by S (FLU). FilterState stays in the paper's W.
#pragma once

#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/node_handle.h>
#include <sensor_msgs/Imu.h>

#include <Eigen/Geometry>
#include <cmath>
#include <string>

#include "pole_quad/estimation/imu_sample.h"
#include "pole_quad/geometry/frame_conventions.h"
#include "pole_quad/geometry/rotations.h"

namespace pole_quad {
namespace ros_conventions {

// Which convention an incoming sensor_msgs/Imu follows.
enum class ImuFrame {
  kPaperFrd,  // the MikroKopter bridge: orientation = WRB of eq. 1 (W z-down), body FRD,
              // specific force (level at rest: (0, 0, -g))
  kRep103Flu  // REP-103: orientation of a FLU body in a z-up world of any heading (ENU, or
              // where an autopilot started), at rest (0, 0, +g)
};

// "paper_frd" | "rep103_flu"; false (out untouched) for anything else.
inline bool parseImuFrame(const std::string& name, ImuFrame* out) {
  if (name == "paper_frd") {
    *out = ImuFrame::kPaperFrd;
    return true;
  }
  if (name == "rep103_flu") {
    *out = ImuFrame::kRep103Flu;
    return true;
  }
  return false;
}

// Reads ~imu_frame (default paper_frd). False, with *frame left at paper_frd and *name
// holding the refused value, when it is neither convention.
inline bool readImuFrameParam(const ros::NodeHandle& pnh, ImuFrame* frame, std::string* name) {
  *frame = ImuFrame::kPaperFrd;
  *name = "paper_frd";
  pnh.param<std::string>("imu_frame", *name, *name);
  return parseImuFrame(*name, frame);
}

// S and eq. 1's inverse are defined once, in the core (geometry/frame_conventions.h), so the
// nodelets, the simulators and the evaluator cannot disagree about them.
using geometry::covarianceToPaper;
using geometry::covarianceToRep;
using geometry::eulerFromWorldFromBody;
using geometry::paperToRep;
using geometry::rotationToPaper;
using geometry::rotationToRep;
using geometry::vectorToPaper;
using geometry::vectorToRep;

// sensor_msgs/Imu -> the estimators' ImuSample (paper B, specific force, attitude of eq. 1).
// False, with *out untouched, when the message has a non-finite or zero-norm orientation,
// no acceleration (covariance[0] == -1, as sensor_msgs/Imu marks "no data") or any
// non-finite value.
inline bool imuSampleFromMsg(const sensor_msgs::Imu& m, ImuFrame frame,
                             estimation::ImuSample* out) {
  const Eigen::Quaterniond q(m.orientation.w, m.orientation.x, m.orientation.y, m.orientation.z);
  const double n = q.norm();
  if (!std::isfinite(n) || n < 1e-6) return false;
  if (m.linear_acceleration_covariance[0] == -1.0) return false;
  Eigen::Matrix3d r = q.normalized().toRotationMatrix();
  Eigen::Vector3d w(m.angular_velocity.x, m.angular_velocity.y, m.angular_velocity.z);
  Eigen::Vector3d f(m.linear_acceleration.x, m.linear_acceleration.y, m.linear_acceleration.z);
  if (frame == ImuFrame::kRep103Flu) {
    r = rotationToPaper(r);
    w = vectorToPaper(w);
    f = vectorToPaper(f);
  }
  estimation::ImuSample s;
  s.stamp_s = m.header.stamp.toSec();
  // The bridge composes its orientation by eq. 1 from the FlightCtrl's angles and the compass
  // (so eq. 1's inverse gives those angles back); an autopilot's world has an arbitrary heading,
  // so its tilt is taken relative to the heading (yaw = that heading, in the paper's sign).
  s.attitude_rad = frame == ImuFrame::kRep103Flu ? geometry::tiltAndHeadingFromWorldFromBody(r)
                                                 : eulerFromWorldFromBody(r);
  s.body_rates_radps = w;
  s.specific_force_mps2 = f;
  if (!s.finite()) return false;
  *out = s;
  return true;
}

// The vehicle's state in the paper's W (z-down) as Odometry in REP-103 frames: pose in
// header.frame_id (pole, z-up), twist in child_frame_id (base_link, FLU) as nav_msgs/Odometry
// specifies. Variances: position and attitude (roll, pitch, yaw) in W, velocity in W; an
// unknown element is given a large variance by the caller (e.g. 1e6).
struct PaperPose {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d attitude_rad = Eigen::Vector3d::Zero();  // roll, pitch, yaw of eq. 1
  Eigen::Matrix3d position_cov = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d velocity_cov = Eigen::Matrix3d::Identity();
  Eigen::Vector3d attitude_var = Eigen::Vector3d::Ones();  // roll, pitch, yaw [rad^2]
};

inline Eigen::Matrix3d repWorldFromBase(const PaperPose& p) {
  const Eigen::Vector3d& a = p.attitude_rad;
  return rotationToRep(geometry::worldFromBody(a.x(), a.y(), a.z()));
}

inline void fillOdometry(const PaperPose& p, nav_msgs::Odometry* odom) {
  const Eigen::Matrix3d r = repWorldFromBase(p);
  const Eigen::Quaterniond q(r);
  const Eigen::Vector3d pos = vectorToRep(p.position_m);
  odom->pose.pose.position.x = pos.x();
  odom->pose.pose.position.y = pos.y();
  odom->pose.pose.position.z = pos.z();
  odom->pose.pose.orientation.w = q.w();
  odom->pose.pose.orientation.x = q.x();
  odom->pose.pose.orientation.y = q.y();
  odom->pose.pose.orientation.z = q.z();
  const Eigen::Matrix3d pc = covarianceToRep(p.position_cov);
  odom->pose.covariance.fill(0.0);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) odom->pose.covariance[6 * i + j] = pc(i, j);
    // Small-angle variances; S flips the sign of pitch and yaw, not their variance.
    odom->pose.covariance[6 * (i + 3) + (i + 3)] = p.attitude_var(i);
  }
  // Twist in the body (child) frame: v_base = (pole R base)^T v_pole.
  const Eigen::Vector3d v = r.transpose() * vectorToRep(p.velocity_mps);
  const Eigen::Matrix3d vc = r.transpose() * covarianceToRep(p.velocity_cov) * r;
  odom->twist.twist.linear.x = v.x();
  odom->twist.twist.linear.y = v.y();
  odom->twist.twist.linear.z = v.z();
  odom->twist.twist.angular.x = odom->twist.twist.angular.y = odom->twist.twist.angular.z = 0.0;
  odom->twist.covariance.fill(0.0);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) odom->twist.covariance[6 * i + j] = vc(i, j);
    odom->twist.covariance[6 * (i + 3) + (i + 3)] = 1e6;  // angular rates not estimated
  }
}

inline void fillTransform(const PaperPose& p, geometry_msgs::TransformStamped* t) {
  const Eigen::Quaterniond q(repWorldFromBase(p));
  const Eigen::Vector3d pos = vectorToRep(p.position_m);
  t->transform.translation.x = pos.x();
  t->transform.translation.y = pos.y();
  t->transform.translation.z = pos.z();
  t->transform.rotation.w = q.w();
  t->transform.rotation.x = q.x();
  t->transform.rotation.y = q.y();
  t->transform.rotation.z = q.z();
}

// Given parent -> child and frame -> child at one stamp (two trees' views of the same child),
// the transform parent -> frame that joins them: parent_T_frame = parent_T_child
// (frame_T_child)^-1. Header: parent's frame and the stamp of frame_to_child.
inline geometry_msgs::TransformStamped parentOfSibling(
    const geometry_msgs::TransformStamped& parent_to_child,
    const geometry_msgs::TransformStamped& frame_to_child) {
  const auto iso = [](const geometry_msgs::Transform& t) {
    Eigen::Isometry3d i = Eigen::Isometry3d::Identity();
    i.translate(Eigen::Vector3d(t.translation.x, t.translation.y, t.translation.z));
    i.rotate(
        Eigen::Quaterniond(t.rotation.w, t.rotation.x, t.rotation.y, t.rotation.z).normalized());
    return i;
  };
  const Eigen::Isometry3d joined =
      iso(parent_to_child.transform) * iso(frame_to_child.transform).inverse();
  geometry_msgs::TransformStamped out;
  out.header.stamp = frame_to_child.header.stamp;
  out.header.frame_id = parent_to_child.header.frame_id;
  out.child_frame_id = frame_to_child.header.frame_id;
  out.transform.translation.x = joined.translation().x();
  out.transform.translation.y = joined.translation().y();
  out.transform.translation.z = joined.translation().z();
  const Eigen::Quaterniond q(joined.rotation());
  out.transform.rotation.w = q.w();
  out.transform.rotation.x = q.x();
  out.transform.rotation.y = q.y();
  out.transform.rotation.z = q.z();
  return out;
}

}  // namespace ros_conventions
}  // namespace pole_quad
