#include "pole_quad/control/odometry_estimate_input.h"

#include <cmath>
#include <utility>

#include "pole_quad/geometry/frame_conventions.h"

namespace pole_quad {
namespace control {

const char* odometryRejectionName(OdometryRejection r) {
  switch (r) {
    case OdometryRejection::kNone:
      return "none";
    case OdometryRejection::kWrongFrame:
      return "wrong_frame";
    case OdometryRejection::kNonFinite:
      return "non_finite";
    case OdometryRejection::kNonUnitQuaternion:
      return "non_unit_quaternion";
  }
  return "unknown";
}

OdometryRejection checkOdometry(const PoleFrameOdometry& o, const std::string& pole_frame,
                                const std::string& base_frame) {
  if (o.frame_id != pole_frame || o.child_frame_id != base_frame) {
    return OdometryRejection::kWrongFrame;
  }
  if (!std::isfinite(o.stamp_s) || !o.position_m.allFinite() ||
      !o.orientation.coeffs().allFinite() || !o.linear_velocity_mps.allFinite()) {
    return OdometryRejection::kNonFinite;
  }
  if (!(std::fabs(o.orientation.norm() - 1.0) <= kUnitQuaternionTolerance)) {
    return OdometryRejection::kNonUnitQuaternion;
  }
  return OdometryRejection::kNone;
}

PaperKinematics paperFromOdometry(const PoleFrameOdometry& o) {
  // fillOdometry wrote v_base = (pole R base)^T S v_W; S is its own inverse.
  const Eigen::Matrix3d pole_r_base = o.orientation.normalized().toRotationMatrix();
  PaperKinematics k;
  k.position_m = geometry::vectorToPaper(o.position_m);
  k.velocity_mps = geometry::vectorToPaper(pole_r_base * o.linear_velocity_mps);
  return k;
}

OdometryEstimateInput::OdometryEstimateInput(std::string pole_frame, std::string base_frame,
                                             double fix_window_s)
    : pole_frame_(std::move(pole_frame)),
      base_frame_(std::move(base_frame)),
      fix_window_s_(fix_window_s) {}

void OdometryEstimateInput::onLines(double stamp_s, bool tracked) {
  if (!tracked || !std::isfinite(stamp_s)) return;
  if (have_lines_ && stamp_s < newest_lines_s_ - kLinesClockStepS) {
    // The clock stepped back (a restarted simulator or bag): start over from these lines, or
    // the newest stamp would stay ahead and no frame would be a fix again.
    have_fix_ = false;
  } else if (have_lines_ && stamp_s <= newest_lines_s_) {
    return;
  }
  newest_lines_s_ = stamp_s;
  have_lines_ = true;
}

bool OdometryEstimateInput::accept(const PoleFrameOdometry& o) {
  last_rejection_ = checkOdometry(o, pole_frame_, base_frame_);
  switch (last_rejection_) {
    case OdometryRejection::kNone:
      return true;
    case OdometryRejection::kWrongFrame:
      ++counters_.refused_frame;
      break;
    case OdometryRejection::kNonFinite:
      ++counters_.refused_non_finite;
      break;
    case OdometryRejection::kNonUnitQuaternion:
      ++counters_.refused_quaternion;
      break;
  }
  return false;
}

bool OdometryEstimateInput::horizontal(const PoleFrameOdometry& o, HorizontalEstimate* out) {
  ++counters_.horizontal_received;
  if (!accept(o)) return false;
  const PaperKinematics k = paperFromOdometry(o);
  // One fix per tracked frame: lines newer than the last fix's, near this estimate's stamp.
  if (have_lines_ && (!have_fix_ || newest_lines_s_ > fix_lines_s_) &&
      std::fabs(o.stamp_s - newest_lines_s_) <= fix_window_s_) {
    fix_lines_s_ = newest_lines_s_;
    have_fix_ = true;
    ++updates_;
    ++counters_.fixes;
  }
  out->stamp_s = o.stamp_s;
  out->position_m = k.position_m.head<2>();
  out->velocity_mps = k.velocity_mps.head<2>();
  out->updates = updates_;
  return true;
}

bool OdometryEstimateInput::altitude(const PoleFrameOdometry& o, AltitudeEstimate* out) {
  ++counters_.altitude_received;
  if (!accept(o)) return false;
  const PaperKinematics k = paperFromOdometry(o);
  out->stamp_s = o.stamp_s;
  out->z_m = k.position_m.z();
  out->vz_mps = k.velocity_mps.z();
  return true;
}

}  // namespace control
}  // namespace pole_quad
