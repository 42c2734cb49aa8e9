// sil_mavlink.test: the software-in-the-loop flight with ~autopilot mavlink. The simulator plays
// a PX4 (sim::SimulatedMavlinkAutopilot) over UDP on loopback (sil_mavlink_pty.test: on a
// pseudo-terminal, the bridge's serial transport), the onboard stack flies it through
// the real MAVLink bridge with the filters on its REP-103 IMU. Asserted from the autopilot's own
// counters (sil_simulator's diagnostics), not only from what the bridge believed:
//  1. engage: the set-points streamed first and OFFBOARD entered no sooner than 1 s after they
//     began, never refused; the vehicle servos to the 1.2 m stand-off; three corrupted frames
//     and 50 noise bytes from the autopilot are exactly what the bridge counts; no hand-back;
//  2. the pilot flips his mode switch during servoing (rc_mode_switch 1): one hand-back, and it
//     stays handed back after he lets go, until the operator enables again; then OFFBOARD again;
//  3. the link dropped for 2 s (disconnect 2): no set-point for COM_OF_LOSS_T (1 s), the
//     autopilot's offboard-loss failsafe hands back to the pilot; still the pilot's afterwards.
// Throughout the vehicle stays outside the 0.6 m safety radius.
#include <cstdlib>

#include "sil_harness.h"

using sil_test::kHeightM;
using sil_test::kSafetyRadiusM;
using sil_test::kStandoffM;

namespace {

const char* kBridgeEnable = "mikrokopter/mavlink_bridge/enable_external_control";

double num(sil_test::SilHarness& h, const std::string& key) {
  const std::string v = h.diag("sil_simulator", key);
  return v.empty() ? -1.0 : std::atof(v.c_str());
}

// Both switches, retried while the bridge's pre-flight checks (TIMESYNC, fresh samples) or the
// controller's still refuse.
bool enable(double retry_s = 10.0) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(retry_s);
  for (;;) {
    if (ros_test::callSetBool("pole_controller/enable", true) &&
        ros_test::callSetBool(kBridgeEnable, true)) {
      return true;
    }
    if (ros::WallTime::now() > end) return false;
    ros::WallDuration(0.2).sleep();
  }
}

}  // namespace

TEST(SilMavlink, EngagesAfterTheStreamServosAndHandsBackOnTheModeSwitchAndTheOffboardLoss) {
  sil_test::SilHarness h;
  ASSERT_TRUE(h.waitForTracking(25.0)) << "the tracker never tracked the simulated pole";
  ASSERT_TRUE(h.faultLinkUp(5.0));
  ASSERT_TRUE(h.waitFor([&] { return h.diag("sil_simulator", "autopilot") == "mavlink"; }, 5.0));
  EXPECT_EQ(num(h, "offboard_entries"), 0);
  h.setSetpoint(kStandoffM, 0.0, kHeightM);
  h.sleep(0.3);
  const double t_enable = h.now();
  ASSERT_TRUE(enable()) << "an enable service call failed";
  // 1. OFFBOARD after the stream: the bridge streams its 1.1 s, the HEARTBEAT (1 Hz) and the
  // diagnostics (0.5 s) report it within 1.5 s more.
  ASSERT_TRUE(h.waitFor([&] { return h.diag("sil_simulator", "offboard") == "True"; }, 5.0))
      << "never OFFBOARD: mode " << h.diag("sil_simulator", "px4_main_mode") << ", refused "
      << h.diag("sil_simulator", "offboard_refused");
  const double stream_start = num(h, "setpoint_stream_start_t_s");
  const double entry = num(h, "offboard_entry_t_s");
  EXPECT_GT(stream_start, 0.0);
  // PX4's rule, and the bridge's 1.1 s: at least 1 s of set-points before the mode.
  EXPECT_GE(entry - stream_start, 1.0) << "stream at " << stream_start << ", OFFBOARD at " << entry;
  EXPECT_EQ(num(h, "offboard_refused"), 0) << "the bridge asked before PX4 would accept";
  EXPECT_EQ(num(h, "offboard_entries"), 1);
  ASSERT_TRUE(h.waitForArrival(kStandoffM, kHeightM, 0.08, 30.0));
  const double t_arrived = h.now();
  // Three corrupted frames and 50 bytes of noise from the autopilot while holding: the bridge
  // counts exactly those three and flies on.
  const std::string bad_crc_before = h.diag("MAVLink link", "rejected_bad_crc");
  h.inject("bad_crc 3");
  h.inject("garbage 50");
  h.sleep(5.0);
  EXPECT_EQ(bad_crc_before, "0");
  EXPECT_EQ(h.diag("MAVLink link", "rejected_bad_crc"), "3");
  EXPECT_EQ(num(h, "bad_crc_frames_sent"), 3);
  EXPECT_EQ(num(h, "garbage_bytes_sent"), 50);
  const sil_test::SilHarness::Score hold = h.score(t_arrived, h.now());
  EXPECT_EQ(num(h, "hand_backs_to_pilot"), 0);
  EXPECT_EQ(h.mode(), "servoing");

  // 2. The pilot's mode switch, held 1 s.
  const double t_switch = h.now();
  h.inject("rc_mode_switch 1");
  EXPECT_TRUE(h.waitFor([&] { return num(h, "rc_mode_switch_hand_backs") == 1; }, 2.0));
  EXPECT_TRUE(h.waitFor([&] { return h.diag("sil_simulator", "offboard") == "False"; }, 1.0));
  EXPECT_EQ(num(h, "hand_backs_to_pilot"), 1);
  // The bridge sees POSCTL in the next HEARTBEAT and latches.
  EXPECT_TRUE(h.waitFor(
      [&] { return h.diag("MAVLink external control", "summary").rfind("handed_back", 0) == 0; },
      2.5))
      << h.diag("MAVLink external control", "summary");
  // He let go at t_switch + 1 s; 3 s later the vehicle is still his.
  h.sleep(std::max(0.0, t_switch + 4.0 - h.now()));
  EXPECT_EQ(h.diag("sil_simulator", "offboard"), "False");
  EXPECT_EQ(num(h, "offboard_entries"), 1);
  EXPECT_EQ(num(h, "hand_backs_to_pilot"), 1);
  const double t_reenable = h.now();
  ASSERT_TRUE(enable());
  ASSERT_TRUE(h.waitFor([&] { return num(h, "offboard_entries") == 2; }, 5.0));
  const double t_back = h.now();
  // The pilot held where he took it: back within 8 cm in 15 s.
  EXPECT_TRUE(h.waitForArrival(kStandoffM, kHeightM, 0.08, 15.0));

  // 3. The link gone for 2 s: the autopilot's failsafe after COM_OF_LOSS_T.
  ASSERT_EQ(h.diag("sil_simulator", "offboard"), "True");
  const double t_drop = h.now();
  h.inject("disconnect 2");
  EXPECT_TRUE(h.waitFor([&] { return num(h, "offboard_loss_failsafes") == 1; }, 2.5))
      << "failsafes " << h.diag("sil_simulator", "offboard_loss_failsafes");
  const double t_failsafe = h.now();
  EXPECT_EQ(h.diag("sil_simulator", "offboard"), "False");
  EXPECT_EQ(num(h, "hand_backs_to_pilot"), 2);
  // The link back, the bridge's hand-back latched: the pilot keeps it.
  h.sleep(std::max(0.0, t_drop + 4.5 - h.now()));
  const std::string link = ros::param::param<std::string>("~link", "udp");
  EXPECT_EQ(h.diag("sil_simulator", "mavlink_link"), link + " up");
  EXPECT_EQ(h.diag("sil_simulator", "offboard"), "False");
  EXPECT_EQ(num(h, "offboard_entries"), 2);
  EXPECT_EQ(num(h, "offboard_loss_failsafes"), 1);
  EXPECT_EQ(num(h, "rc_mode_switch_hand_backs"), 1);
  EXPECT_EQ(num(h, "hand_backs_to_pilot"), 2);
  EXPECT_EQ(num(h, "mavlink_rejected_bad_crc"), 0);
  EXPECT_EQ(num(h, "mavlink_rejected_unknown_id"), 0);
  EXPECT_EQ(num(h, "mavlink_rejected_bad_value"), 0);
  EXPECT_GT(std::atof(h.diag("Horizontal EKF", "x_m").c_str()), -3.0);  // the filters ran
  const sil_test::SilHarness::Score all = h.score(t_enable, h.now());
  std::printf(
      "sil_mavlink: OFFBOARD %.2f s after the stream began; stand-off held 5 s: RMS x %.4f y "
      "%.4f z %.4f m; mode switch -> re-enabled after %.1f s, OFFBOARD again %.2f s later; "
      "offboard-loss failsafe %.2f s after the link dropped; distance to the pole %.3f..%.3f m "
      "(closest: approach %.3f, after the mode switch %.3f, after the link loss %.3f m)\n",
      entry - stream_start, hold.rms_x, hold.rms_y, hold.rms_z, t_reenable - t_switch,
      t_back - t_reenable, t_failsafe - t_drop, all.min_distance, all.max_distance,
      h.minDistance(t_enable, t_switch), h.minDistance(t_switch, t_drop),
      h.minDistance(t_drop, h.now()));
  std::fflush(stdout);
  EXPECT_GT(all.min_distance, kSafetyRadiusM);
  // The 8 cm arrival bound, with the 5 s hold's disturbance: RMS within it.
  EXPECT_LT(hold.rms_x, 0.08);
  EXPECT_LT(hold.rms_z, 0.08);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "sil_mavlink_test");
  return RUN_ALL_TESTS();
}
