// sil_hover.test: the software-in-the-loop flight of launch/sim.launch. From the pilot's hover
// 2 m out, enable both switches with a set-point 1.2 m from the pole axis at 1 m height; after
// the approach, 20 s of servoing scored against the simulator's exact truth: control RMS of x,
// y and height within bounds set from repeated runs, no frame lost by the tracker, never
// closer to the pole than the controller's 0.6 m envelope, the mode servoing throughout.
// sil_hover_odometry.test flies the same from nav_msgs/Odometry (~estimate_input odometry).
#include "sil_harness.h"

using sil_test::kHeightM;
using sil_test::kSafetyRadiusM;
using sil_test::kStandoffM;

TEST(SilHover, ServoHoldsTheStandoffFor20Seconds) {
  sil_test::SilHarness h;
  ASSERT_TRUE(h.waitForTracking(25.0)) << "the tracker never tracked the simulated pole";
  h.setSetpoint(kStandoffM, 0.0, kHeightM);
  h.sleep(0.3);
  ASSERT_TRUE(h.enable());
  ASSERT_TRUE(h.waitFor([&] { return h.mode() == "servoing"; }, 5.0)) << "mode " << h.mode();
  const double t_enable = h.now();
  // The approach: 0.8 m at the controller's 0.1 m/s velocity limit takes about 8 s.
  ASSERT_TRUE(h.waitForArrival(kStandoffM, kHeightM, 0.08, 30.0))
      << "no arrival at the stand-off; now at x = " << h.latestTruth().x;
  const double t0 = h.now() + 2.0;
  h.sleep(22.0);
  const double t1 = h.now();
  const sil_test::SilHarness::Score s = h.score(t0, t1);
  std::printf(
      "sil_hover: approach %.1f s; over %.1f s (%d truth samples): RMS x %.4f y %.4f "
      "z %.4f m, distance to the pole %.3f..%.3f m, lines %d (lost %d)\n",
      t0 - 2.0 - t_enable, t1 - t0, s.n, s.rms_x, s.rms_y, s.rms_z, s.min_distance, s.max_distance,
      h.linesBetween(t0, t1), h.linesLostBetween(t0, t1));
  std::fflush(stdout);
  EXPECT_GT(s.n, 1800);  // 100 Hz truth
  // Ten runs gave RMS x 0.033-0.045 m, y 0.007-0.009 m, z 0.008-0.012 m (x carries the
  // approach's residual and the 1-deg quantum of ExternControl's pitch); bounds 1.5-2.5x the worst.
  EXPECT_LT(s.rms_x, 0.070);
  EXPECT_LT(s.rms_y, 0.020);
  EXPECT_LT(s.rms_z, 0.030);
  EXPECT_GT(s.min_distance, kSafetyRadiusM);
  EXPECT_GT(s.min_distance, 1.0);
  EXPECT_EQ(h.linesLostBetween(t_enable, t1), 0);
  EXPECT_GT(h.linesBetween(t0, t1), 1800);  // 100 Hz lines
  EXPECT_EQ(h.mode(), "servoing");
  for (const auto& m : h.modes()) {
    if (m.t > t_enable) {
      EXPECT_EQ(m.mode, "servoing") << "at " << m.t;
    }
  }
  // The FlightCtrl's own view: it applied ExternControl to the end and never handed back.
  EXPECT_TRUE(h.fcExternal());
  EXPECT_EQ(h.handBacksAtEnd(), 0) << "the FlightCtrl handed back to the pilot";
  // The estimates the controller flew on (sil_hover_odometry.test: ~estimate_input odometry).
  const std::string input = ros::param::param<std::string>("~estimate_input", "filter_state");
  EXPECT_EQ(h.diag("pole_controller", "estimate_input"), input);
  if (input == "odometry") {
    EXPECT_EQ(h.diag("pole_controller", "odometry_refused_frame"), "0");
    EXPECT_EQ(h.diag("pole_controller", "odometry_refused_non_finite"), "0");
    EXPECT_EQ(h.diag("pole_controller", "odometry_refused_quaternion"), "0");
    // One vision fix per tracked frame: at least the 100 Hz lines of the scored 20 s.
    EXPECT_GT(std::atol(h.diag("pole_controller", "odometry_vision_fixes").c_str()), 1800);
  }
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "sil_hover_test");
  return RUN_ALL_TESTS();
}
