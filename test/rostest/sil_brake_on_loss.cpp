// sil_brake_on_loss.test: a 3 s camera blackout while the vehicle closes on the pole at about
// 0.1 m/s. The controller goes to hold_level, brakes the EKF's IMU-coasted velocity to zero
// (brake_on_loss_s) and then levels; the closest approach must stay within 0.15 m of the
// distance at the onset (levelling at once would coast on: 0.3 m in 3 s at 0.1 m/s).
#include <cmath>
#include <cstdio>

#include "sil_harness.h"

using sil_test::kHeightM;
using sil_test::kStandoffM;

TEST(SilBrakeOnLoss, ABlackoutWhileClosingStopsWithinFifteenCentimetres) {
  sil_test::SilHarness h;
  ASSERT_TRUE(h.servoToStandoff(kStandoffM, kHeightM));
  h.sleep(1.0);
  h.setSetpoint(-0.6, 0.0, kHeightM);  // the envelope's closest stand-off: approached at 0.1 m/s
  // Closing: 0.15 m nearer than the stand-off and moving towards the pole at >= 0.07 m/s.
  double speed = 0.0;
  const bool closing = h.waitFor(
      [&] {
        const double t = h.now();
        const auto s = h.truthBetween(t - 0.5, t);
        if (s.size() < 10) return false;
        const double d0 = std::hypot(s.front().x, s.front().y);
        const double d1 = std::hypot(s.back().x, s.back().y);
        speed = (d0 - d1) / (s.back().t - s.front().t);
        return d1 < -kStandoffM - 0.15 && speed > 0.07;
      },
      15.0);
  ASSERT_TRUE(closing) << "never closing at 0.07 m/s (last " << speed << " m/s)";
  const sil_test::TruthSample onset = h.latestTruth();
  const double onset_d = std::hypot(onset.x, onset.y);
  const double t_fault = h.now();
  h.inject("blank_camera 3");
  h.sleep(5.0);
  const double t_end = h.now();

  double closest = 1e9, t_closest = 0.0;
  for (const auto& s : h.truthBetween(t_fault, t_end)) {
    const double d = std::hypot(s.x, s.y);
    if (d < closest) {
      closest = d;
      t_closest = s.t - t_fault;
    }
  }
  double t_hold = -1.0;
  std::string after;
  for (const auto& m : h.modes()) {
    if (m.t < t_fault) continue;
    if (m.mode == "hold_level" && t_hold < 0.0) t_hold = m.t - t_fault;
    after += m.mode + " ";
  }
  const std::string braking = h.diag("pole_controller", "braking_cycles");
  std::printf(
      "sil_brake_on_loss: onset %.3f m closing at %.3f m/s; closest %.3f m (%.3f m nearer) "
      "%.2f s after the onset; hold_level %.2f s after it; modes after: %s; braking_cycles %s; "
      "hand_back_reason %s\n",
      onset_d, speed, closest, onset_d - closest, t_closest, t_hold, after.c_str(), braking.c_str(),
      h.diag("pole_controller", "hand_back_reason").c_str());
  std::fflush(stdout);
  ASSERT_GE(t_hold, 0.0) << "never hold_level";
  EXPECT_LT(t_hold, 0.5);
  EXPECT_LT(onset_d - closest, 0.15);
  EXPECT_GT(std::stoi("0" + braking), 50) << braking;
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "sil_brake_on_loss_test");
  return RUN_ALL_TESTS();
}
