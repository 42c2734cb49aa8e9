// The one definition of how the paper's frames meet REP-103's, and of eq. 1's inverse. The
// paper's world W and body B are z-down (W origin on the pole axis, B x forward / y right /
// z down); REP-103 frames are z-up (x forward / y left / z up). The two are related by a
// rotation of pi about x, S = Rx(pi) = diag(1, -1, -1), which is its own inverse: the same map
// takes paper to REP and back. The ROS adapters (src/ros_adapters/ros_conventions.h), the
// simulators' Vicon model and the evaluator all go through these functions.
#pragma once

#include <Eigen/Dense>

namespace pole_quad {
namespace geometry {

// S = Rx(pi) = diag(1, -1, -1), exact (no cos(pi) round-off). S = S^T = S^-1.
Eigen::Matrix3d paperToRep();

// A vector (position, velocity, rate, force) between the z-down and z-up versions of the same
// frame: S v, the same map both ways.
Eigen::Vector3d vectorToRep(const Eigen::Vector3d& v);
Eigen::Vector3d vectorToPaper(const Eigen::Vector3d& v);

// aRb between the z-down pair (W, B) and the z-up pair (pole, base_link): S R S. Keeps roll,
// flips the signs of pitch and yaw: S Rx(r) Ry(p) Rz(y) S = Rx(r) Ry(-p) Rz(-y).
Eigen::Matrix3d rotationToRep(const Eigen::Matrix3d& r);
Eigen::Matrix3d rotationToPaper(const Eigen::Matrix3d& r);

// The covariance of a 3-vector carried by vectorToRep / vectorToPaper: S P S.
Eigen::Matrix3d covarianceToRep(const Eigen::Matrix3d& p);
Eigen::Matrix3d covarianceToPaper(const Eigen::Matrix3d& p);

// Inverse of eq. 1 (WRB = Rx(roll) Ry(pitch) Rz(yaw)): (roll, pitch, yaw), roll and yaw in
// (-pi, pi], pitch in [-pi/2, pi/2]. The third column of WRB is (sin p, -sin r cos p,
// cos r cos p) and the first row (cos p cos y, -cos p sin y, sin p): pitch comes from
// atan2(R02, |(R12, R22)|), well conditioned up to +-90 deg (asin(R02) would lose half the
// digits there); roll and yaw from those entries divided by cos p, so near +-90 deg their error
// grows as (rounding of R) / cos p, about 1e-10 rad at 1e-6 rad from +-90 deg.
// Within 1e-8 rad of +-90 deg (|cos p| < 1e-8) only roll +- yaw is defined (gimbal lock): yaw
// is returned as 0 and roll as atan2(R21, R11), which is roll + yaw at +90 deg and roll - yaw
// at -90 deg, so that worldFromBody() of the result reproduces R to ~1e-8. The threshold
// balances the two errors (rounding / cos p in the regular branch, cos p in this one). Flight
// stays within +-80 deg (eulerRateMatrix), far from either.
Eigen::Vector3d eulerFromWorldFromBody(const Eigen::Matrix3d& world_from_body);

// The tilt of a body relative to its own heading, for an attitude given in a world that is not
// the pole frame (an autopilot's REP-103 IMU: its world is ENU or wherever it started, so its
// heading is arbitrary). Eq. 1's roll and pitch are about the world's axes, which are the body's
// only when the vehicle faces the world's x axis (the pole frame, yaw ~ 0); taken from such an
// attitude at a 90 deg heading they would swap (a 0.1 rad roll reads as a 0.1 rad pitch). Here
// WRB = Rz(heading) Rx(roll) Ry(pitch): the world turned by the heading is one the vehicle faces,
// and in it eq. 1 holds with yaw 0, which is what the filters assume. Returns (roll, pitch,
// heading); for a level heading-0 body or heading 0 the same as eulerFromWorldFromBody. Rolls
// of +-90 deg (never flown) leave the heading undefined: 0 is returned.
Eigen::Vector3d tiltAndHeadingFromWorldFromBody(const Eigen::Matrix3d& world_from_body);
// Its inverse: Rz(heading) Rx(roll) Ry(pitch).
Eigen::Matrix3d worldFromTiltAndHeading(double roll_rad, double pitch_rad, double heading_rad);

}  // namespace geometry
}  // namespace pole_quad
