// The controller's roll/pitch/yaw-rate/thrust -> SET_ATTITUDE_TARGET: the quaternion keeps the
// vehicle's current heading (90 deg stays 90 deg), roll and pitch are tilts relative to it, and
// limits and non-finite input are handled before anything is encoded.
#include <gtest/gtest.h>

#include <cmath>

#include "pole_quad/geometry/frame_conventions.h"
#include "pole_quad/mavlink/command_conversion.h"

using namespace pole_quad::mavlink;

namespace {
constexpr double kPi = 3.14159265358979323846;
double yawOf(const Eigen::Quaterniond& q) {
  return std::atan2(2.0 * (q.w() * q.z() + q.x() * q.y()),
                    1.0 - 2.0 * (q.y() * q.y() + q.z() * q.z()));
}
}  // namespace

TEST(MavlinkCommandConversion, TheHeadingIsKeptAt90Degrees) {
  AttitudeCommand c;
  c.valid = true;
  c.thrust = 0.5;
  AttitudeTarget t;
  ASSERT_TRUE(attitudeTargetFromCommand(c, kPi / 2, CommandLimits(), &t));
  EXPECT_NEAR(yawOf(t.ned_from_frd), kPi / 2, 1e-12);
  // Tilted: 0.1 rad roll and -0.05 rad pitch stay roll and pitch of the body, not swapped.
  c.roll_rad = 0.1;
  c.pitch_rad = -0.05;
  ASSERT_TRUE(attitudeTargetFromCommand(c, kPi / 2, CommandLimits(), &t));
  const Eigen::Vector3d tilt =
      pole_quad::geometry::tiltAndHeadingFromWorldFromBody(t.ned_from_frd.toRotationMatrix());
  EXPECT_NEAR(tilt.x(), 0.1, 1e-12);
  EXPECT_NEAR(tilt.y(), -0.05, 1e-12);
  EXPECT_NEAR(tilt.z(), kPi / 2, 1e-12);
  // Roll to the right at heading east tips the body's right (south) side down: the FRD y axis
  // gains a +z (down) component in NED.
  const Eigen::Vector3d y_body = t.ned_from_frd.toRotationMatrix().col(1);
  EXPECT_NEAR(y_body.z(), std::sin(0.1), 1e-9);  // Ry(pitch) leaves the y axis alone
  EXPECT_LT(y_body.x(), -0.99);                  // FRD y points south at heading east
}

TEST(MavlinkCommandConversion, LimitsAndInvalidInput) {
  AttitudeCommand c;
  c.valid = true;
  c.pitch_rad = 1.0;
  c.yaw_rate_radps = -3.0;
  c.thrust = 1.3;
  CommandLimits l;
  l.max_tilt_rad = 0.4;
  AttitudeTarget t;
  ASSERT_TRUE(attitudeTargetFromCommand(c, 0.0, l, &t));
  const Eigen::Vector3d tilt =
      pole_quad::geometry::tiltAndHeadingFromWorldFromBody(t.ned_from_frd.toRotationMatrix());
  EXPECT_NEAR(tilt.y(), 0.4, 1e-12);
  EXPECT_DOUBLE_EQ(t.body_yaw_rate_radps, -1.0);
  EXPECT_DOUBLE_EQ(t.thrust, 1.0);
  AttitudeTarget untouched;
  untouched.thrust = 0.123;
  c.roll_rad = std::nan("");
  EXPECT_FALSE(attitudeTargetFromCommand(c, 0.0, l, &untouched));
  c.roll_rad = 0.0;
  EXPECT_FALSE(attitudeTargetFromCommand(c, std::nan(""), l, &untouched));
  c.valid = false;
  EXPECT_FALSE(attitudeTargetFromCommand(c, 0.0, l, &untouched));
  EXPECT_DOUBLE_EQ(untouched.thrust, 0.123);
}
