// The pole controller's estimate messages into the core's inputs (servo_cycle.h): FilterState
// (the paper's W, ~estimate_input "filter_state") or nav_msgs/Odometry (REP-103, "odometry";
// the frame math and the checks are control/odometry_estimate_input.h's). Pure field copies,
// shared by the nodelet and the tests.
#pragma once

#include <nav_msgs/Odometry.h>

#include "pole_quad/FilterState.h"
#include "pole_quad/control/odometry_estimate_input.h"
#include "pole_quad/control/servo_cycle.h"

namespace pole_quad {
namespace nodelets_ros {

// [x, y, vx, vy, ...] and the line-update count; false for fewer than 4 states.
inline bool horizontalFromFilterState(const FilterState& m, control::HorizontalEstimate* h) {
  if (m.state.size() < 4) return false;
  h->stamp_s = m.header.stamp.toSec();
  h->position_m << m.state[0], m.state[1];
  h->velocity_mps << m.state[2], m.state[3];
  h->updates = m.updates;
  return true;
}

// [z, vz]; false for fewer than 2 states.
inline bool altitudeFromFilterState(const FilterState& m, control::AltitudeEstimate* a) {
  if (m.state.size() < 2) return false;
  a->stamp_s = m.header.stamp.toSec();
  a->z_m = m.state[0];
  a->vz_mps = m.state[1];
  return true;
}

inline control::PoleFrameOdometry poleFrameOdometryFromMsg(const nav_msgs::Odometry& m) {
  control::PoleFrameOdometry o;
  o.stamp_s = m.header.stamp.toSec();
  o.frame_id = m.header.frame_id;
  o.child_frame_id = m.child_frame_id;
  const geometry_msgs::Point& p = m.pose.pose.position;
  const geometry_msgs::Quaternion& q = m.pose.pose.orientation;
  const geometry_msgs::Vector3& v = m.twist.twist.linear;
  o.position_m = Eigen::Vector3d(p.x, p.y, p.z);
  o.orientation = Eigen::Quaterniond(q.w, q.x, q.y, q.z);  // not normalised: checked in the core
  o.linear_velocity_mps = Eigen::Vector3d(v.x, v.y, v.z);
  return o;
}

}  // namespace nodelets_ros
}  // namespace pole_quad
