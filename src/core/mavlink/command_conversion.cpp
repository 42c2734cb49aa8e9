#include "pole_quad/mavlink/command_conversion.h"

#include <algorithm>
#include <cmath>

#include "pole_quad/geometry/frame_conventions.h"

namespace pole_quad {
namespace mavlink {

bool attitudeTargetFromCommand(const AttitudeCommand& c, double heading_ned_rad,
                               const CommandLimits& l, AttitudeTarget* out) {
  if (!c.valid || !std::isfinite(c.roll_rad) || !std::isfinite(c.pitch_rad) ||
      !std::isfinite(c.yaw_rate_radps) || !std::isfinite(c.thrust) ||
      !std::isfinite(heading_ned_rad)) {
    return false;
  }
  const double roll = std::clamp(c.roll_rad, -l.max_tilt_rad, l.max_tilt_rad);
  const double pitch = std::clamp(c.pitch_rad, -l.max_tilt_rad, l.max_tilt_rad);
  out->ned_from_frd =
      Eigen::Quaterniond(geometry::worldFromTiltAndHeading(roll, pitch, heading_ned_rad));
  out->ned_from_frd.normalize();
  out->body_yaw_rate_radps =
      std::clamp(c.yaw_rate_radps, -l.max_yaw_rate_radps, l.max_yaw_rate_radps);
  out->thrust = std::clamp(c.thrust, l.thrust_min, l.thrust_max);
  return true;
}

}  // namespace mavlink
}  // namespace pole_quad
