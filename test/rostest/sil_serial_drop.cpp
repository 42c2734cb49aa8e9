// sil_serial_drop.test: the serial link gone for 2 s in the middle of a servoed hover. The
// simulated FlightCtrl's watchdog (no ExternControl for extern_timeout_s = 0.5 s) hands the
// vehicle back to the RC pilot; the bridge notices and reopens the device when it reappears.
// The controller, without IMU data its altitude estimate goes stale, hands back too, and that
// hand-back is latched (~resume_after_hand_back false): after the reconnection the pilot keeps
// the vehicle, the controller stays handed_back and says so in its diagnostics, until the
// operator enables it again; then the stack's commands take over and the vehicle returns to
// the stand-off. Throughout the vehicle stays outside the 0.6 m safety radius around the pole.
#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "sil_harness.h"

using sil_test::kHeightM;
using sil_test::kSafetyRadiusM;
using sil_test::kStandoffM;

TEST(SilSerialDrop, WatchdogHandsBackTheBridgeReconnectsAndServoResumesOnlyWhenEnabledAgain) {
  sil_test::SilHarness h;
  ASSERT_TRUE(h.servoToStandoff(kStandoffM, kHeightM));
  ASSERT_TRUE(
      h.waitFor([&] { return h.diag("sil_simulator", "external_control_active") == "True"; }, 3.0));
  const std::string disconnects_before = h.diag("MikroKopter link", "disconnects");
  const double t_fault = h.now();
  h.inject("disconnect 2");
  // The FC's watchdog (0.5 s) gives the pilot the vehicle; diagnostics every 0.5 s report it.
  EXPECT_TRUE(h.waitFor(
      [&] {
        return h.diag("sil_simulator", "external_control_active") == "False" &&
               std::atoi(h.diag("sil_simulator", "hand_backs_to_pilot").c_str()) >= 1;
      },
      2.5))
      << "external_control_active '" << h.diag("sil_simulator", "external_control_active")
      << "', hand_backs '" << h.diag("sil_simulator", "hand_backs_to_pilot") << "'";
  const double t_handback = h.now();
  EXPECT_TRUE(
      h.waitFor([&] { return h.diag("sil_simulator", "faults_active") == "disconnect "; }, 1.0));
  // The bridge noticed and reconnects after the 2 s.
  EXPECT_TRUE(h.waitFor(
      [&] { return h.diag("MikroKopter link", "disconnects") != disconnects_before; }, 2.0));
  ASSERT_TRUE(h.waitFor([&] { return h.diag("MikroKopter link", "summary") == "streaming"; }, 6.0))
      << "the bridge did not reconnect: " << h.diag("MikroKopter link", "summary");
  // Link and sensors back: the hand-back stays (latched), the pilot keeps the vehicle.
  h.sleep(3.0);
  EXPECT_EQ(h.mode(), "handed_back");
  EXPECT_EQ(h.diag("pole_controller", "hand_back_latched"), "True");
  EXPECT_EQ(h.diag("sil_simulator", "external_control_active"), "False")
      << "the stack took the vehicle back without being enabled again";
  const double t_reenable = h.now();
  ASSERT_TRUE(h.enable());
  ASSERT_TRUE(
      h.waitFor([&] { return h.diag("sil_simulator", "external_control_active") == "True"; }, 3.0))
      << "external control did not come back after enabling";
  const double t_resumed = h.now();
  // Back at the stand-off by the stack's own servo. While handed back the pilot flies towards
  // his start pose 2 m from the pole (up to 0.8 m away), and the position reference returns along
  // each axis at reference_speed_ratio x max_velocity_mps (0.06 m/s): the time allowed is the
  // farthest axis at that speed plus 10 s to settle within 8 cm.
  double max_velocity = 0.0, speed_ratio = 0.0;
  ASSERT_TRUE(ros::param::get("/pole_controller/max_velocity_mps", max_velocity));
  ASSERT_TRUE(ros::param::get("/pole_controller/reference_speed_ratio", speed_ratio));
  const sil_test::TruthSample at_resume = h.latestTruth();
  const double farthest_m = std::max({std::abs(at_resume.x - kStandoffM), std::abs(at_resume.y),
                                      std::abs(at_resume.z - kHeightM)});
  const double return_s =
      10.0 + (speed_ratio > 0.0 ? farthest_m / (speed_ratio * max_velocity) : 0.0);
  EXPECT_TRUE(h.waitFor(
      [&] {
        const sil_test::TruthSample s = h.latestTruth();
        return std::abs(s.x - kStandoffM) < 0.08 && std::abs(s.y) < 0.08 &&
               std::abs(s.z - kHeightM) < 0.08;
      },
      return_s))
      << "not back at the stand-off in " << return_s << " s from " << farthest_m << " m away: x "
      << h.latestTruth().x << " y " << h.latestTruth().y << " z " << h.latestTruth().z;
  const double t_end = h.now();
  const sil_test::SilHarness::Score s = h.score(t_fault, t_end);
  std::printf(
      "sil_serial_drop: hand-back %.2f s after the fault, still handed back at %.2f s, "
      "re-enabled then, external control again %.2f s after the fault, %.2f m off on the farthest "
      "axis, back "
      "at the stand-off %.2f s after the fault (allowed %.1f s from the re-enable); distance to "
      "the pole %.3f..%.3f m; mode %s\n",
      t_handback - t_fault, t_reenable - t_fault, t_resumed - t_fault, farthest_m, t_end - t_fault,
      return_s, s.min_distance, s.max_distance, h.mode().c_str());
  std::fflush(stdout);
  bool handed_back = false;
  for (const auto& m : h.modes()) handed_back |= m.t > t_fault && m.mode == "handed_back";
  EXPECT_TRUE(handed_back) << "the controller never reported the hand-back";
  EXPECT_EQ(h.mode(), "servoing");
  EXPECT_GT(s.min_distance, kSafetyRadiusM);
  EXPECT_LT(s.max_distance, 2.5);
  EXPECT_EQ(h.diag("MikroKopter link", "summary"), "streaming");
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "sil_serial_drop_test");
  return RUN_ALL_TESTS();
}
