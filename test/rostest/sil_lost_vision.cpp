// sil_lost_vision.test: the camera blanked for 1 s in the middle of a servoed hover at 1.2 m.
// The controller must go to hold_level (level attitude, altitude held) within 0.5 s, come back
// to servoing after the blank without handing back (its limit is 3 s), and the vehicle must
// stay outside a 0.6 m safety radius around the pole axis (the controller's min_standoff_m) and
// within 0.3 m of the set-point throughout; the simulator's diagnostics name the fault.
#include "sil_harness.h"

using sil_test::kHeightM;
using sil_test::kSafetyRadiusM;
using sil_test::kStandoffM;

TEST(SilLostVision, BlankCameraHoldsLevelThenRecovers) {
  sil_test::SilHarness h;
  ASSERT_TRUE(h.servoToStandoff(kStandoffM, kHeightM));
  h.sleep(2.0);
  const double t_fault = h.now();
  h.inject("blank_camera 1");
  EXPECT_TRUE(
      h.waitFor([&] { return h.diag("sil_simulator", "faults_active") == "blank_camera "; }, 2.0))
      << "diagnostics: '" << h.diag("sil_simulator", "faults_active") << "'";
  h.sleep(6.0);
  const double t_end = h.now();

  double t_hold = -1.0, t_back = -1.0;
  bool handed_back = false;
  for (const auto& m : h.modes()) {
    if (m.t < t_fault) continue;
    if (m.mode == "hold_level" && t_hold < 0.0) t_hold = m.t;
    if (m.mode == "servoing" && t_hold >= 0.0 && t_back < 0.0) t_back = m.t;
    handed_back |= m.mode == "handed_back";
  }
  const sil_test::SilHarness::Score s = h.score(t_fault, t_end);
  std::printf(
      "sil_lost_vision: hold_level %.2f s after the fault, servoing again %.2f s after "
      "it; during %.1f s: distance to the pole %.3f..%.3f m, RMS x %.3f y %.3f z %.3f m, "
      "lost frames %d\n",
      t_hold - t_fault, t_back - t_fault, t_end - t_fault, s.min_distance, s.max_distance, s.rms_x,
      s.rms_y, s.rms_z, h.linesLostBetween(t_fault, t_end));
  std::fflush(stdout);
  ASSERT_GE(t_hold, 0.0) << "never hold_level";
  EXPECT_LT(t_hold - t_fault, 0.5);
  ASSERT_GE(t_back, 0.0) << "never back to servoing";
  EXPECT_GT(t_back - t_fault, 0.9);  // not before the blank ends
  EXPECT_LT(t_back - t_fault, 3.0);
  EXPECT_FALSE(handed_back);
  // Holding level is not a hand-back: the FlightCtrl kept applying ExternControl.
  EXPECT_TRUE(h.fcExternal());
  EXPECT_EQ(h.handBacksAtEnd(), 0) << "the FlightCtrl handed back to the pilot";
  EXPECT_EQ(h.mode(), "servoing");
  EXPECT_GT(s.min_distance, kSafetyRadiusM);
  EXPECT_GT(s.min_distance, kStandoffM * -1.0 - 0.3);
  EXPECT_LT(s.max_distance, kStandoffM * -1.0 + 0.3);
  EXPECT_GT(h.linesLostBetween(t_fault, t_end), 60);  // ~100 black frames answered LOST
  EXPECT_EQ(std::stoi("0" + h.diag("sil_simulator", "images_blanked")) > 80, true)
      << h.diag("sil_simulator", "images_blanked");
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "sil_lost_vision_test");
  return RUN_ALL_TESTS();
}
