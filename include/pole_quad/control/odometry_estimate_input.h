// The controller's estimates read from nav_msgs/Odometry instead of pole_quad/FilterState
// (~estimate_input "odometry"): the exact inverse of what the filters publish on
// estimation/horizontal/odometry and estimation/altitude/odometry (ros_conventions.h
// fillOdometry), so an autopilot's or another filter's odometry in the same convention can drive
// the controller. ROS-free: the adapter copies the message's fields into PoleFrameOdometry.
//
// Conventions (REP-103, as nav_msgs/Odometry specifies and fillOdometry writes):
// - pose: the position of base_link in frame_id (the z-up pole frame: origin on the pole axis at
//   the ground, x towards the side the vehicle faces) and the orientation pole R base_link;
// - twist: the linear velocity in child_frame_id (base_link, FLU), so the orientation is needed
//   to bring it back into the pole frame: v_pole = (pole R base_link) v_base;
// - to the paper's W (z down) by S = Rx(pi): p_W = S p_pole, v_W = S v_pole
//   (x kept, y and z negated; geometry/frame_conventions.h).
// Used: from the horizontal odometry W x, y of position and velocity; from the altitude odometry
// W z and vz. The orientation is used only to rotate the twist (the controller takes no
// attitude). Ignored: both covariances (the controller uses none of FilterState's either) and the
// angular twist.
//
// What FilterState has and Odometry lacks is the EKF's line-update count, whose growth is a vision
// fix (servo_cycle.h). Here a horizontal odometry is a vision fix when the tracker's newest
// tracked lines (pole/lines, status not LOST) are newer than those of the previous fix and
// stamped within fix_window_s of the odometry: one fix per tracked frame, whichever of the two
// messages arrives first. The filter's odometry is stamped with the frame's stamp, so with every
// tracked frame fused this gives FilterState's fixes; a frame whose both edges the EKF gated is
// a fix here and not there.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <string>

#include "pole_quad/control/servo_cycle.h"

namespace pole_quad {
namespace control {

// The fields of a nav_msgs/Odometry the controller reads, as plain numbers.
struct PoleFrameOdometry {
  double stamp_s = 0.0;
  std::string frame_id;        // the pose's frame: must be the pole frame
  std::string child_frame_id;  // the twist's frame: must be the vehicle frame
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();             // in frame_id, z up
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // frame_id R child_frame_id
  Eigen::Vector3d linear_velocity_mps = Eigen::Vector3d::Zero();    // in child_frame_id
};

enum class OdometryRejection : std::uint8_t {
  kNone = 0,
  kWrongFrame,         // frame_id or child_frame_id is not the pole / vehicle frame
  kNonFinite,          // a non-finite stamp, position, orientation or velocity
  kNonUnitQuaternion,  // |q| differs from 1 by more than kUnitQuaternionTolerance
};
const char* odometryRejectionName(OdometryRejection r);

// A quaternion normalised in float32 (an autopilot's) is unit to ~1e-7; one off by more than
// this is not a rotation but a publisher's bug (a zero quaternion, unnormalised components).
constexpr double kUnitQuaternionTolerance = 1e-3;

// The position and velocity in the paper's W of an odometry that passed checkOdometry.
struct PaperKinematics {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();
};

OdometryRejection checkOdometry(const PoleFrameOdometry& o, const std::string& pole_frame,
                                const std::string& base_frame);
// The inverse of fillOdometry (the quaternion normalised first). No checks: checkOdometry first.
PaperKinematics paperFromOdometry(const PoleFrameOdometry& o);

struct OdometryInputCounters {
  std::uint64_t horizontal_received = 0, altitude_received = 0;
  std::uint64_t refused_frame = 0, refused_non_finite = 0, refused_quaternion = 0;
  std::uint64_t fixes = 0;  // horizontal odometry counted as a vision fix
  std::uint64_t refused() const { return refused_frame + refused_non_finite + refused_quaternion; }
};

class OdometryEstimateInput {
 public:
  OdometryEstimateInput(std::string pole_frame = "pole", std::string base_frame = "base_link",
                        double fix_window_s = 0.05);

  // pole/lines: the newest tracked frame's stamp (the vision fixes' source). Lines more than
  // kLinesClockStepS older than the newest are a clock step back: they start over.
  static constexpr double kLinesClockStepS = 1.0;
  void onLines(double stamp_s, bool tracked);
  // False (counted, *out untouched) for a refused odometry; lastRejection() says why.
  bool horizontal(const PoleFrameOdometry& o, HorizontalEstimate* out);
  bool altitude(const PoleFrameOdometry& o, AltitudeEstimate* out);

  OdometryRejection lastRejection() const { return last_rejection_; }
  const OdometryInputCounters& counters() const { return counters_; }

 private:
  bool accept(const PoleFrameOdometry& o);

  std::string pole_frame_, base_frame_;
  double fix_window_s_;
  bool have_lines_ = false, have_fix_ = false;
  double newest_lines_s_ = 0.0, fix_lines_s_ = 0.0;
  std::uint64_t updates_ = 0;
  OdometryRejection last_rejection_ = OdometryRejection::kNone;
  OdometryInputCounters counters_;
};

}  // namespace control
}  // namespace pole_quad
