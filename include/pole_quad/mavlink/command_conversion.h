// The controller's attitude/thrust set-point (roll and pitch of Sec. V's attitude loop, in the
// paper's FRD sense, yaw rate, normalised thrust) -> SET_ATTITUDE_TARGET's quaternion. The
// autopilot holds the attitude it is given, heading included, so the quaternion keeps the
// vehicle's current heading (from its own ATTITUDE): roll and pitch are tilts relative to the
// heading, WRB = Rz(heading) Rx(roll) Ry(pitch) as geometry::worldFromTiltAndHeading, and
// the yaw rate turns it. Heading 0 would yaw every vehicle to north.
#pragma once

#include "pole_quad/mavlink/codec.h"
#include "pole_quad/mavlink/mavlink_params.h"

namespace pole_quad {
namespace mavlink {

struct AttitudeCommand {
  double roll_rad = 0.0;
  double pitch_rad = 0.0;
  double yaw_rate_radps = 0.0;
  double thrust = 0.0;
  bool valid = false;
};

// false (and *out untouched) for an invalid or non-finite command or heading: such a command
// is a release, never a set-point. Angles, rate and thrust are clamped to `limits`.
bool attitudeTargetFromCommand(const AttitudeCommand& c, double heading_ned_rad,
                               const CommandLimits& limits, AttitudeTarget* out);

}  // namespace mavlink
}  // namespace pole_quad
