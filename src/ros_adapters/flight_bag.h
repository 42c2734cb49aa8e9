// Reads a recorded flight (rosbag, ROS 1 bag v2.0) into the evaluator's ROS-free FlightLog:
// estimation/{horizontal,altitude} (pole_quad/FilterState), the Vicon TransformStamped topic,
// sim/ground_truth (nav_msgs/Odometry, REP-103), control/setpoint (PointStamped in pole or
// pole_ned), control/mode (String), pole/lines (PoleLines) and, if anyone publishes it,
// control/desired_velocity (Vector3Stamped in pole_ned). Shared by evaluate_flight and its
// tests. Header stamps are used throughout; only control/mode (no header) uses record time.
#pragma once

#include <geometry_msgs/PointStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <geometry_msgs/Vector3Stamped.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <std_msgs/String.h>

#include <Eigen/Geometry>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "pole_quad/FilterState.h"
#include "pole_quad/PoleLines.h"
#include "pole_quad/bag/bag_file_check.h"
#include "pole_quad/evaluation/flight_log.h"
#include "pole_quad/evaluation/vicon_alignment.h"
#include "pole_quad/geometry/frame_conventions.h"

namespace pole_quad {
namespace tools {

struct FlightBagTopics {
  std::string horizontal = "estimation/horizontal";
  std::string altitude = "estimation/altitude";
  std::string lines = "pole/lines";
  std::string setpoint = "control/setpoint";
  std::string mode = "control/mode";
  std::string desired_velocity = "control/desired_velocity";
  std::string ground_truth = "sim/ground_truth";
  // Empty: the first geometry_msgs/TransformStamped topic under /vicon/.
  std::string vicon;
  std::string pole_frame = "pole", paper_frame = "pole_ned";
};

// Topic names without the leading slash, so that "/a/b" and "a/b" match.
inline std::string bareTopic(const std::string& t) {
  return !t.empty() && t[0] == '/' ? t.substr(1) : t;
}

namespace detail {

template <int N>
bool fillState(const FilterState& m, Eigen::Matrix<double, N, 1>* x,
               Eigen::Matrix<double, N, N>* P) {
  // A filter with more states than the N read (the horizontal EKF's b after its six) gives
  // its first N and their block of the covariance.
  const std::size_t n = m.state.size();
  if (n < static_cast<std::size_t>(N) || m.covariance.size() != n * n) return false;
  for (int i = 0; i < N; ++i) {
    (*x)[i] = m.state[i];
    for (int j = 0; j < N; ++j) (*P)(i, j) = m.covariance[n * i + j];
  }
  return true;
}

// A FilterState message as a sample of N states appended to *samples; false when it is not one.
template <int N, class Sample>
bool appendState(const rosbag::MessageInstance& mi, std::vector<Sample>* samples) {
  const FilterState::ConstPtr m = mi.instantiate<FilterState>();
  Sample s;
  if (!m || !fillState<N>(*m, &s.x, &s.P)) return false;
  s.t = m->header.stamp.toSec();
  samples->push_back(s);
  return true;
}

}  // namespace detail

// False (with *error) only when the bag cannot be opened or read; missing topics and refused
// messages become log->notes, each naming the topic.
inline bool readFlightBag(const std::string& path, const FlightBagTopics& topics,
                          evaluation::FlightLog* log, std::string* error) {
  using evaluation::FlightLog;
  // rosbag trusts the file's lengths and offsets (a corrupted bag overflows its buffers:
  // test/fuzz/fuzz_bag.cpp); refuse a malformed one with a message first. Compressed
  // chunks are checked to their outer record only.
  bag::BagCheckParams check;
  check.allow_compressed_chunks = true;
  std::string why;
  if (!bag::checkBagFile(path, &why, check)) {
    *error = "cannot open bag " + path + ": " + why;
    return false;
  }
  rosbag::Bag bag;
  try {
    bag.open(path, rosbag::bagmode::Read);
  } catch (const std::exception& e) {
    *error = "cannot open bag " + path + ": " + e.what();
    return false;
  }
  const std::size_t slash = path.find_last_of('/');
  log->name = slash == std::string::npos ? path : path.substr(slash + 1);
  if (log->name.size() > 4 && log->name.compare(log->name.size() - 4, 4, ".bag") == 0)
    log->name.resize(log->name.size() - 4);

  std::string vicon_topic = bareTopic(topics.vicon);
  std::map<std::string, std::string> types;  // bare topic -> datatype
  try {
    rosbag::View all(bag);
    for (const rosbag::ConnectionInfo* c : all.getConnections())
      types[bareTopic(c->topic)] = c->datatype;
    if (all.size() == 0) {
      *error = "bag " + path + " holds no messages";
      return false;
    }
    log->start_time_s = all.getBeginTime().toSec();
    log->end_time_s = all.getEndTime().toSec();
  } catch (const std::exception& e) {
    *error = "cannot read bag " + path + ": " + e.what();
    return false;
  }
  if (vicon_topic.empty()) {
    for (const auto& t : types) {
      if (t.first.rfind("vicon/", 0) == 0 && t.second == "geometry_msgs/TransformStamped") {
        vicon_topic = t.first;
        break;
      }
    }
  }
  struct Want {
    std::string topic, type;
  };
  const Want wanted[] = {{topics.horizontal, "pole_quad/FilterState"},
                         {topics.altitude, "pole_quad/FilterState"},
                         {topics.lines, "pole_quad/PoleLines"},
                         {topics.setpoint, "geometry_msgs/PointStamped"},
                         {topics.mode, "std_msgs/String"},
                         {vicon_topic.empty() ? "/vicon/<subject>/<segment>" : vicon_topic,
                          "geometry_msgs/TransformStamped"}};
  std::set<std::string> usable;
  for (const Want& w : wanted) {
    const auto it = types.find(bareTopic(w.topic));
    if (it == types.end()) {
      log->notes.push_back("topic " + w.topic + " (" + w.type + ") is not in the bag");
    } else if (it->second != w.type) {
      log->notes.push_back("topic " + w.topic + " has type " + it->second + ", expected " + w.type +
                           ": ignored");
    } else {
      usable.insert(bareTopic(w.topic));
    }
  }
  for (const std::string& opt : {topics.ground_truth, topics.desired_velocity}) {
    if (types.count(bareTopic(opt))) usable.insert(bareTopic(opt));
  }

  std::map<std::string, int> refused;
  try {
    rosbag::View view(bag);
    for (const rosbag::MessageInstance& mi : view) {
      const std::string topic = bareTopic(mi.getTopic());
      if (!usable.count(topic)) continue;
      if (topic == bareTopic(topics.horizontal)) {
        if (!detail::appendState<6>(mi, &log->horizontal)) ++refused[topic];
      } else if (topic == bareTopic(topics.altitude)) {
        if (!detail::appendState<2>(mi, &log->altitude)) ++refused[topic];
      } else if (topic == vicon_topic) {
        const geometry_msgs::TransformStamped::ConstPtr m =
            mi.instantiate<geometry_msgs::TransformStamped>();
        if (!m) continue;
        evaluation::PoseSample s;
        s.t = m->header.stamp.toSec();
        s.position_m << m->transform.translation.x, m->transform.translation.y,
            m->transform.translation.z;
        s.orientation = Eigen::Quaterniond(m->transform.rotation.w, m->transform.rotation.x,
                                           m->transform.rotation.y, m->transform.rotation.z);
        log->vicon.push_back(s);
      } else if (topic == bareTopic(topics.ground_truth)) {
        const nav_msgs::Odometry::ConstPtr m = mi.instantiate<nav_msgs::Odometry>();
        if (!m) continue;
        // REP-103: pose in the z-up pole frame, twist in the FLU body frame.
        const auto& q = m->pose.pose.orientation;
        const Eigen::Matrix3d pole_r_base =
            Eigen::Quaterniond(q.w, q.x, q.y, q.z).normalized().toRotationMatrix();
        const Eigen::Vector3d p(m->pose.pose.position.x, m->pose.pose.position.y,
                                m->pose.pose.position.z);
        const Eigen::Vector3d v(m->twist.twist.linear.x, m->twist.twist.linear.y,
                                m->twist.twist.linear.z);
        evaluation::TruthSample s;
        s.t = m->header.stamp.toSec();
        s.position_m = geometry::vectorToPaper(p);
        s.velocity_mps = geometry::vectorToPaper(pole_r_base * v);
        const Eigen::Vector2d rp = evaluation::rollPitchOf(geometry::rotationToPaper(pole_r_base));
        s.roll_rad = rp[0];
        s.pitch_rad = rp[1];
        log->ground_truth.push_back(s);
      } else if (topic == bareTopic(topics.setpoint)) {
        const geometry_msgs::PointStamped::ConstPtr m =
            mi.instantiate<geometry_msgs::PointStamped>();
        if (!m) continue;
        const Eigen::Vector3d p(m->point.x, m->point.y, m->point.z);
        evaluation::SetpointSample s;
        // A set-point takes effect when it is sent; an unstamped one (stamp 0) at record time.
        s.t = m->header.stamp.isZero() ? mi.getTime().toSec() : m->header.stamp.toSec();
        if (m->header.frame_id == topics.pole_frame) {
          s.position_m = geometry::vectorToPaper(p);
        } else if (m->header.frame_id == topics.paper_frame) {
          s.position_m = p;
        } else {
          ++refused[topic + " (frame '" + m->header.frame_id + "')"];
          continue;
        }
        log->setpoints.push_back(s);
      } else if (topic == bareTopic(topics.desired_velocity)) {
        const geometry_msgs::Vector3Stamped::ConstPtr m =
            mi.instantiate<geometry_msgs::Vector3Stamped>();
        if (!m) continue;
        evaluation::VelocitySetpointSample s;
        s.t = m->header.stamp.toSec();
        s.velocity_mps << m->vector.x, m->vector.y;
        log->velocity_setpoints.push_back(s);
      } else if (topic == bareTopic(topics.mode)) {
        const std_msgs::String::ConstPtr m = mi.instantiate<std_msgs::String>();
        if (!m) continue;
        log->modes.push_back({mi.getTime().toSec(), m->data});
      } else if (topic == bareTopic(topics.lines)) {
        const PoleLines::ConstPtr m = mi.instantiate<PoleLines>();
        if (!m) continue;
        log->tracks.push_back({m->header.stamp.toSec(), static_cast<int>(m->status)});
      }
    }
  } catch (const std::exception& e) {
    *error = "cannot read bag " + path + ": " + e.what();
    return false;
  }
  for (const auto& r : refused) {
    log->notes.push_back("topic " + r.first + ": " + std::to_string(r.second) +
                         " messages refused (wrong size or frame)");
  }
  // Stamps from a different clock than the recording (e.g. sim time recorded on wall time):
  // measure the interval from the first estimate instead.
  if (!log->horizontal.empty() && std::abs(log->horizontal.front().t - log->start_time_s) > 60.0) {
    log->notes.push_back(
        "header stamps are more than 60 s from the record time: the interval "
        "is measured from the first estimate");
    log->start_time_s = log->horizontal.front().t;
    log->end_time_s = log->horizontal.back().t;
  }
  return true;
}

}  // namespace tools
}  // namespace pole_quad
