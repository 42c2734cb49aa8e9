// The pole controller driven from nav_msgs/Odometry (~estimate_input odometry): the conversion
// back from what the filters publish (control/odometry_estimate_input.h, the inverse of
// ros_conventions.h fillOdometry), the vision fixes taken from pole/lines, the same commands as
// from FilterState, and each refused input. No master: the messages are built in memory and
// converted by the helpers the nodelet uses (ros_adapters/controller_estimate_msgs.h).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "pole_quad/control/odometry_estimate_input.h"
#include "pole_quad/control/servo_cycle.h"
#include "pole_quad/estimation/horizontal_ekf.h"
#include "ros_adapters/controller_estimate_msgs.h"
#include "ros_adapters/filter_nodelet_io.h"
#include "ros_adapters/filter_state_msg.h"
#include "ros_adapters/ros_conventions.h"

namespace ctl = pole_quad::control;
namespace rc = pole_quad::ros_conventions;
namespace nr = pole_quad::nodelets_ros;
using pole_quad::estimation::HorizontalEkf;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// One instant of both filters, in the paper's W, as their nodelets hold it.
struct FilterTruth {
  ros::Time stamp;
  HorizontalEkf::State h = HorizontalEkf::State::Zero();  // x y vx vy roll pitch (biases 0)
  double z_m = -0.6, vz_mps = 0.0, imu_yaw_rad = 0.0;
  std::uint32_t line_updates = 0;
  bool tracked = true;
};

// The poses the horizontal EKF and altitude KF nodelets give fillOdometry (filter_nodelet_io.h),
// with an altitude estimate at hand; the IMU's roll and pitch taken equal to the EKF's.
HorizontalEkf::Covariance covariance() { return HorizontalEkf::Covariance::Identity() * 1e-3; }
rc::PaperPose horizontalPose(const FilterTruth& t) {
  nr::AltitudeForPose alt;
  alt.have = true;
  alt.z_m = t.z_m;
  alt.vz_mps = t.vz_mps;
  alt.z_var = 1e-3;
  return nr::horizontalOdometryPose(t.h, covariance(), alt, t.imu_yaw_rad, 0.01);
}
rc::PaperPose altitudePose(const FilterTruth& t) {
  return nr::altitudeOdometryPose(Eigen::Vector2d(t.z_m, t.vz_mps), Eigen::Matrix2d::Identity(),
                                  Eigen::Vector3d(t.h[4], t.h[5], t.imu_yaw_rad));
}

nav_msgs::Odometry odometryMsg(const ros::Time& stamp, const rc::PaperPose& p) {
  nav_msgs::Odometry o;
  o.header.stamp = stamp;
  o.header.frame_id = "pole";  // FilterOutput's frames
  o.child_frame_id = "base_link";
  rc::fillOdometry(p, &o);
  return o;
}

pole_quad::FilterState horizontalState(const FilterTruth& t) {
  pole_quad::FilterStatePtr s = nr::makeFilterState<HorizontalEkf::kStateSize>(
      t.stamp, "pole_ned", HorizontalEkf::stateNames(), t.h, covariance(),
      pole_quad::estimation::OutcomeCounters());
  s->updates = t.line_updates;
  return *s;
}
pole_quad::FilterState altitudeState(const FilterTruth& t) {
  const Eigen::Vector2d x(t.z_m, t.vz_mps);
  return *nr::makeFilterState<2>(t.stamp, "pole_ned", {"z_m", "vz_mps"}, x,
                                 Eigen::Matrix2d::Identity() * 1e-3,
                                 pole_quad::estimation::OutcomeCounters());
}

// A plausible flight at 100 Hz near the stand-off: position and velocity a random walk, tilt
// within +-0.2 rad, the heading stepping through several values (a full turn's worth), vision lost
// for 0.6 s (hold level, then back) and for 2 s at the end (hand back).
std::vector<FilterTruth> flight(unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> tilt(-0.2, 0.2);
  const double headings[] = {0.0, 0.7, -1.9, 3.1, -3.1, 1.5707963};
  std::vector<FilterTruth> out;
  FilterTruth t;
  t.h << -1.25, 0.05, 0.0, 0.0, 0.0, 0.0;
  t.z_m = -0.65;
  double stamp = 100.0;
  for (int k = 0; k < 900; ++k) {
    stamp += 0.01;
    t.stamp = ros::Time(stamp);
    t.h[2] = std::clamp(t.h[2] + 0.02 * n(rng), -0.3, 0.3);
    t.h[3] = std::clamp(t.h[3] + 0.02 * n(rng), -0.3, 0.3);
    t.h[0] = std::clamp(t.h[0] + 0.01 * t.h[2], -1.5, -1.0);
    t.h[1] = std::clamp(t.h[1] + 0.01 * t.h[3], -0.3, 0.3);
    t.h[4] = tilt(rng);
    t.h[5] = tilt(rng);
    t.vz_mps = std::clamp(t.vz_mps + 0.02 * n(rng), -0.2, 0.2);
    t.z_m = std::clamp(t.z_m + 0.01 * t.vz_mps, -0.9, -0.4);
    t.imu_yaw_rad = headings[(k / 120) % 6] + 0.01 * n(rng);
    t.tracked = !((k >= 300 && k < 360) || k >= 700);
    if (t.tracked) ++t.line_updates;
    out.push_back(t);
  }
  return out;
}

// Enabled at now_s (the enable expires without a fix within enable_timeout_s of it).
ctl::ServoCycle makeCycle(double now_s) {
  ctl::ServoParams servo;
  // The keep-out monitor's edges are the same for both inputs; off, the comparison is of the
  // estimates alone.
  servo.keep_out.enabled = false;
  ctl::ServoCycle c(ctl::ServoCycleParams(), servo);
  c.enable(true, now_s);
  return c;
}

}  // namespace

TEST(ControllerOdometryInput, ConversionIsTheInverseOfFillOdometry) {
  // Position and velocity back in W, for poses at any heading and tilt (including velocity
  // along z, which the twist in base_link mixes into x and y). The round trip is q -> R -> q
  // and one rotation each way: a few ulps of |v| <= 2 m/s and |p| <= 3 m, so 1e-14.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 500; ++i) {
    rc::PaperPose p;
    p.position_m << 3.0 * u(rng), 3.0 * u(rng), -1.5 + u(rng);
    p.velocity_mps << 2.0 * u(rng), 2.0 * u(rng), 2.0 * u(rng);
    p.attitude_rad << 0.5 * u(rng), 0.5 * u(rng), M_PI * u(rng);
    const ctl::PoleFrameOdometry o =
        nr::poleFrameOdometryFromMsg(odometryMsg(ros::Time(50.0 + i), p));
    ASSERT_EQ(ctl::checkOdometry(o, "pole", "base_link"), ctl::OdometryRejection::kNone);
    const ctl::PaperKinematics k = ctl::paperFromOdometry(o);
    EXPECT_LT((k.position_m - p.position_m).norm(), 1e-14) << i;
    EXPECT_LT((k.velocity_mps - p.velocity_mps).norm(), 1e-14) << i;
  }
  // The signs by hand: W (x, y, z down) = (-1, 0.2, -0.6) is pole (-1, -0.2, 0.6); a level body
  // facing W's x has base_link = pole, so W vy 0.1 is twist y -0.1.
  rc::PaperPose p;
  p.position_m << -1.0, 0.2, -0.6;
  p.velocity_mps << 0.0, 0.1, 0.0;
  const nav_msgs::Odometry m = odometryMsg(ros::Time(1.0), p);
  EXPECT_DOUBLE_EQ(m.pose.pose.position.y, -0.2);
  EXPECT_DOUBLE_EQ(m.pose.pose.position.z, 0.6);
  EXPECT_DOUBLE_EQ(m.twist.twist.linear.y, -0.1);
  ctl::OdometryEstimateInput in;
  ctl::HorizontalEstimate h;
  ASSERT_TRUE(in.horizontal(nr::poleFrameOdometryFromMsg(m), &h));
  EXPECT_DOUBLE_EQ(h.position_m.y(), 0.2);
  EXPECT_DOUBLE_EQ(h.velocity_mps.y(), 0.1);
  ctl::AltitudeEstimate a;
  ASSERT_TRUE(in.altitude(nr::poleFrameOdometryFromMsg(m), &a));
  EXPECT_DOUBLE_EQ(a.z_m, -0.6);
}

TEST(ControllerOdometryInput, SameCommandsAsFromFilterState) {
  for (unsigned seed : {1u, 2u, 3u}) {
    const std::vector<FilterTruth> truth = flight(seed);
    ctl::ServoCycle via_state = makeCycle(100.0);
    ctl::ServoCycle via_odom = makeCycle(100.0);
    ctl::OdometryEstimateInput odom("pole", "base_link", via_odom.params().horizontal_timeout_s);
    double max_diff = 0.0;
    int servoing = 0, holding = 0, handed_back = 0, fixes = 0;
    for (const FilterTruth& t : truth) {
      const double now = t.stamp.toSec() + 0.012;  // arrival, the same for both
      ctl::AltitudeEstimate a_state, a_odom;
      ASSERT_TRUE(nr::altitudeFromFilterState(altitudeState(t), &a_state));
      ASSERT_TRUE(odom.altitude(nr::poleFrameOdometryFromMsg(odometryMsg(t.stamp, altitudePose(t))),
                                &a_odom));
      via_state.onAltitude(a_state);
      via_odom.onAltitude(a_odom);

      // The tracker's lines reach the controller before the EKF's estimate of that frame.
      odom.onLines(t.stamp.toSec(), t.tracked);
      ctl::HorizontalEstimate h_state, h_odom;
      ASSERT_TRUE(nr::horizontalFromFilterState(horizontalState(t), &h_state));
      ASSERT_TRUE(odom.horizontal(
          nr::poleFrameOdometryFromMsg(odometryMsg(t.stamp, horizontalPose(t))), &h_odom));
      const ctl::CycleTrigger ts = via_state.onHorizontal(h_state, now);
      const ctl::CycleTrigger to = via_odom.onHorizontal(h_odom, now);
      ASSERT_EQ(ts.run, to.run);
      ASSERT_EQ(ts.vision_fix, to.vision_fix) << t.stamp;
      fixes += ts.vision_fix;
      const ctl::CycleResult rs = via_state.cycle(ts, now);
      const ctl::CycleResult ro = via_odom.cycle(to, now);
      ASSERT_EQ(rs.publish, ro.publish);
      ASSERT_EQ(rs.command.valid, ro.command.valid);
      ASSERT_EQ(rs.command.mode, ro.command.mode) << t.stamp;
      ASSERT_TRUE(std::isfinite(ro.command.roll_rad) && std::isfinite(ro.command.pitch_rad) &&
                  std::isfinite(ro.command.thrust));
      max_diff = std::max({max_diff, std::fabs(rs.command.roll_rad - ro.command.roll_rad),
                           std::fabs(rs.command.pitch_rad - ro.command.pitch_rad),
                           std::fabs(rs.command.thrust - ro.command.thrust),
                           (rs.command.velocity_setpoint_mps - ro.command.velocity_setpoint_mps)
                               .cwiseAbs()
                               .maxCoeff()});
      servoing += rs.command.mode == ctl::ServoMode::kServoing;
      holding += rs.command.mode == ctl::ServoMode::kHoldLevel;
      handed_back += rs.command.mode == ctl::ServoMode::kHandedBack;
    }
    // The estimates differ by a few ulps (the conversion test); the loops' gains and
    // integrators over 900 cycles carry that to far below 1e-9 (the bound asked for).
    EXPECT_LE(max_diff, 1e-9) << "seed " << seed;
    std::printf("seed %u: max |command difference| %.3g over %zu cycles\n", seed, max_diff,
                truth.size());
    // The flight went through every mode, so the fixes and the lost-vision policy were compared.
    EXPECT_GT(servoing, 500);
    EXPECT_GT(holding, 10);
    EXPECT_GT(handed_back, 10);
    EXPECT_EQ(static_cast<std::uint64_t>(fixes) + 1, odom.counters().fixes);  // not the first
  }
}

TEST(ControllerOdometryInput, OneFixPerTrackedFrameWhicheverArrivesFirst) {
  ctl::OdometryEstimateInput in("pole", "base_link", 0.05);
  rc::PaperPose p;
  p.position_m << -1.2, 0.0, -0.6;
  ctl::HorizontalEstimate h;
  std::vector<std::uint64_t> updates;
  // Frame 1's lines first, then the estimates of 1 and 2, then frame 2's lines late, then 3 with
  // its lines lost, then 4 tracked.
  in.onLines(1.00, true);
  ASSERT_TRUE(in.horizontal(nr::poleFrameOdometryFromMsg(odometryMsg(ros::Time(1.00), p)), &h));
  updates.push_back(h.updates);
  ASSERT_TRUE(in.horizontal(nr::poleFrameOdometryFromMsg(odometryMsg(ros::Time(1.01), p)), &h));
  updates.push_back(h.updates);  // frame 2's lines not yet here: no new fix
  in.onLines(1.01, true);
  in.onLines(1.02, false);
  ASSERT_TRUE(in.horizontal(nr::poleFrameOdometryFromMsg(odometryMsg(ros::Time(1.02), p)), &h));
  updates.push_back(h.updates);  // frame 2's late lines count here, once
  ASSERT_TRUE(in.horizontal(nr::poleFrameOdometryFromMsg(odometryMsg(ros::Time(1.03), p)), &h));
  updates.push_back(h.updates);  // lost: none
  // Lines older than the window (a stalled tracker's last ones) are no fix.
  in.onLines(1.04, true);
  ASSERT_TRUE(in.horizontal(nr::poleFrameOdometryFromMsg(odometryMsg(ros::Time(1.10), p)), &h));
  updates.push_back(h.updates);
  // The stalled tracker's 1.04 lines still make the next estimate near them a fix, once; a
  // reordered older frame's lines (1.035) are no second one.
  in.onLines(1.035, true);
  for (double t : {1.05, 1.06}) {
    ASSERT_TRUE(in.horizontal(nr::poleFrameOdometryFromMsg(odometryMsg(ros::Time(t), p)), &h));
    updates.push_back(h.updates);
  }
  // Bad input: a clock stepped back by more than 1 s (a restarted simulator) starts over instead
  // of waiting for the old time to come again.
  in.onLines(0.01, true);
  ASSERT_TRUE(in.horizontal(nr::poleFrameOdometryFromMsg(odometryMsg(ros::Time(0.01), p)), &h));
  updates.push_back(h.updates);
  EXPECT_EQ(updates, (std::vector<std::uint64_t>{1, 1, 2, 2, 2, 3, 3, 4}));
  EXPECT_EQ(in.counters().fixes, 4u);
}

TEST(ControllerOdometryInput, BadInputIsACountedRejectionNeverANaNCommand) {
  ctl::ServoCycle c = makeCycle(200.0);
  ctl::OdometryEstimateInput in("pole", "base_link", c.params().horizontal_timeout_s);
  rc::PaperPose p;
  p.position_m << -1.2, 0.0, -0.6;
  double stamp = 200.0;
  // A good start: altitude and a few tracked frames, servoing.
  for (int k = 0; k < 5; ++k) {
    stamp += 0.01;
    ctl::AltitudeEstimate a;
    ASSERT_TRUE(in.altitude(nr::poleFrameOdometryFromMsg(odometryMsg(ros::Time(stamp), p)), &a));
    c.onAltitude(a);
    in.onLines(stamp, true);
    ctl::HorizontalEstimate h;
    ASSERT_TRUE(in.horizontal(nr::poleFrameOdometryFromMsg(odometryMsg(ros::Time(stamp), p)), &h));
    c.cycle(c.onHorizontal(h, stamp + 0.01), stamp + 0.01);
  }
  ASSERT_EQ(c.mode(), ctl::ServoMode::kServoing);
  const std::uint64_t cycles = c.counters().cycles;

  struct Case {
    const char* what;
    ctl::OdometryRejection why;
    void (*spoil)(nav_msgs::Odometry*);
  };
  const Case cases[] = {
      {"frame_id pole_ned (the paper's frame)", ctl::OdometryRejection::kWrongFrame,
       [](nav_msgs::Odometry* m) { m->header.frame_id = "pole_ned"; }},
      {"empty frame_id", ctl::OdometryRejection::kWrongFrame,
       [](nav_msgs::Odometry* m) { m->header.frame_id = ""; }},
      {"child_frame_id odom", ctl::OdometryRejection::kWrongFrame,
       [](nav_msgs::Odometry* m) { m->child_frame_id = "odom"; }},
      {"NaN position", ctl::OdometryRejection::kNonFinite,
       [](nav_msgs::Odometry* m) { m->pose.pose.position.x = kNaN; }},
      {"infinite velocity", ctl::OdometryRejection::kNonFinite,
       [](nav_msgs::Odometry* m) {
         m->twist.twist.linear.z = std::numeric_limits<double>::infinity();
       }},
      {"NaN quaternion", ctl::OdometryRejection::kNonFinite,
       [](nav_msgs::Odometry* m) { m->pose.pose.orientation.w = kNaN; }},
      {"zero quaternion (an unset message)", ctl::OdometryRejection::kNonUnitQuaternion,
       [](nav_msgs::Odometry* m) {
         m->pose.pose.orientation.w = m->pose.pose.orientation.x = 0.0;
         m->pose.pose.orientation.y = m->pose.pose.orientation.z = 0.0;
       }},
      {"quaternion of norm 1.01", ctl::OdometryRejection::kNonUnitQuaternion,
       [](nav_msgs::Odometry* m) { m->pose.pose.orientation.w *= 1.01; }},
  };
  std::uint64_t refused = 0;
  for (const Case& k : cases) {
    stamp += 0.01;
    nav_msgs::Odometry m = odometryMsg(ros::Time(stamp), p);
    k.spoil(&m);
    ctl::HorizontalEstimate h;
    h.position_m << 9.0, 9.0;
    EXPECT_FALSE(in.horizontal(nr::poleFrameOdometryFromMsg(m), &h)) << k.what;
    EXPECT_EQ(in.lastRejection(), k.why) << k.what;
    EXPECT_DOUBLE_EQ(h.position_m.x(), 9.0) << k.what;  // untouched
    ctl::AltitudeEstimate a;
    a.z_m = 9.0;
    EXPECT_FALSE(in.altitude(nr::poleFrameOdometryFromMsg(m), &a)) << k.what;
    EXPECT_DOUBLE_EQ(a.z_m, 9.0) << k.what;
    refused += 2;
    EXPECT_EQ(in.counters().refused(), refused) << k.what;
  }
  EXPECT_EQ(in.counters().refused_frame, 6u);
  EXPECT_EQ(in.counters().refused_non_finite, 6u);
  EXPECT_EQ(in.counters().refused_quaternion, 4u);
  EXPECT_EQ(c.counters().cycles, cycles);  // a refused odometry runs no cycle
  // A float32-normalised quaternion (|q| - 1 ~ 1e-7) is a rotation: accepted, and the next
  // cycle's command is finite.
  stamp += 0.01;
  nav_msgs::Odometry m = odometryMsg(ros::Time(stamp), p);
  m.pose.pose.orientation.w *= 1.0 + 1e-7;
  in.onLines(stamp, true);
  ctl::HorizontalEstimate h;
  ASSERT_TRUE(in.horizontal(nr::poleFrameOdometryFromMsg(m), &h));
  const ctl::CycleResult r = c.cycle(c.onHorizontal(h, stamp + 0.01), stamp + 0.01);
  EXPECT_TRUE(r.publish && r.command.valid);
  EXPECT_TRUE(std::isfinite(r.command.roll_rad) && std::isfinite(r.command.pitch_rad) &&
              std::isfinite(r.command.thrust));
}
