// Braking on loss in the offline closed loop (closed_loop_sim.h: plant, tracker or perturbed
// lines, EKF, the ServoCycle the nodelet runs, its keep-out monitor on the frames' edges): a
// 3 s camera blackout while the vehicle closes on the pole at about 0.1 m/s. Hold-level brakes
// the EKF's IMU-coasted velocity to zero before levelling; levelling at once (brake_on_loss_s
// 0, the old policy) coasts on at the onset's speed. The closest approach during the blackout
// is printed per seed (docs/results.md). What braking cannot remove: once levelled, the plant's
// white disturbance (0.05 m/s^2/sqrt(Hz), section V-A) moves a free vehicle by sigma
// 0.05 t^1.5 / sqrt(3) = 0.08 m in 2 s, and the EKF stops coasting after reinit_after_lost_s
// (1 s), so the 0.15 m bound holds for some seeds only.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "pole_quad/sim/closed_loop_sim.h"

namespace sim = pole_quad::sim;

namespace {

struct Approach {
  double onset_distance_m = 0.0, onset_speed_mps = 0.0;
  double closest_m = 1e9;                // during the blackout
  double speed_after_mps = 0.0;          // towards the pole, 0.6 s after the onset
  std::uint64_t handed_back_before = 0;  // cycles handed back before the onset (must be none)
};

// Servo at 1.2 m; at 6 s a set-point at 0.6 m (approached at max_velocity_mps 0.1 m/s); the
// camera black from 8 s to 11 s.
Approach blackoutWhileApproaching(double brake_on_loss_s, sim::VisionMode vision,
                                  std::uint32_t seed) {
  sim::ClosedLoopConfig c;
  c.vision = vision;
  c.duration_s = 11.05;
  sim::TimedSetpoint near;
  near.t_s = 6.0;
  near.setpoint.x_m = -0.6;
  c.setpoints.push_back(near);
  c.blackout_start_s = 8.0;
  c.blackout_end_s = 11.0;
  c.servo.brake_on_loss_s = brake_on_loss_s;
  // Closing at the limit as these figures were taken: the set-point stepped (the default moving
  // reference closes at 0.6 x the limit, and at 0.06 m/s some seeds are momentarily still at 8 s).
  c.servo.horizontal.reference_speed_ratio = 0.0;
  const sim::ClosedLoopResult r = sim::runClosedLoop(c, seed);
  Approach a;
  bool onset = false;
  for (const sim::ClosedLoopSample& s : r.trace) {
    const double d = std::hypot(s.truth[0], s.truth[1]);
    if (s.t < c.blackout_start_s) {
      a.handed_back_before += s.mode == pole_quad::control::ServoMode::kHandedBack;
      continue;
    }
    if (!onset) {
      onset = true;
      a.onset_distance_m = d;
      a.onset_speed_mps = -(s.truth[0] * s.truth[3] + s.truth[1] * s.truth[4]) / d;
    }
    if (std::abs(s.t - (c.blackout_start_s + 0.6)) < 0.005) {
      a.speed_after_mps = -(s.truth[0] * s.truth[3] + s.truth[1] * s.truth[4]) / d;
    }
    if (s.t <= c.blackout_end_s) a.closest_m = std::min(a.closest_m, d);
  }
  std::printf(
      "brake_on_loss_s %.1f %s seed %u: onset %.3f m closing %.3f m/s; 0.6 s later %.3f m/s; "
      "closest %.3f m, %.3f m nearer\n",
      brake_on_loss_s, vision == sim::VisionMode::kRendered ? "rendered" : "lines", seed,
      a.onset_distance_m, a.onset_speed_mps, a.speed_after_mps, a.closest_m,
      a.onset_distance_m - a.closest_m);
  return a;
}

}  // namespace

TEST(BrakeOnLoss, ABlackoutWhileClosingBrakesAndHalvesTheApproach) {
  double braked_sum = 0.0, level_sum = 0.0;
  int within = 0;
  const int seeds = 8;
  for (int seed = 1; seed <= seeds; ++seed) {
    const Approach b = blackoutWhileApproaching(1.5, sim::VisionMode::kPerturbedLines, seed);
    const Approach l = blackoutWhileApproaching(0.0, sim::VisionMode::kPerturbedLines, seed);
    // The keep-out monitor never tripped in the approach (closing at 0.1 m/s, 0.15 px edges).
    EXPECT_EQ(b.handed_back_before, 0u) << "seed " << seed;
    EXPECT_GT(b.onset_speed_mps, 0.05) << "not closing at the onset: seed " << seed;
    EXPECT_GT(b.onset_distance_m, 0.9) << "seed " << seed;
    // Braked to (near) rest while the coasted velocity is still good ...
    EXPECT_LT(b.speed_after_mps, 0.07) << "seed " << seed;
    EXPECT_LT(b.speed_after_mps, l.speed_after_mps + 0.01) << "seed " << seed;
    // After the brake both level and drift under the plant's disturbance (about 0.08 m, 1
    // sigma, in 2 s), so one seed's closest approach is not the brake's alone (seed 4 braked to
    // rest in 0.6 s and still drifted 0.19 m nearer later); the distance is judged over the
    // seeds, below.
    const double bn = b.onset_distance_m - b.closest_m, ln = l.onset_distance_m - l.closest_m;
    braked_sum += bn;
    level_sum += ln;
    within += bn < 0.15;
  }
  std::printf("mean approach: braked %.3f m, levelled %.3f m; braked within 0.15 m: %d of %d\n",
              braked_sum / seeds, level_sum / seeds, within, seeds);
  EXPECT_LT(braked_sum, 0.6 * level_sum);
}

TEST(BrakeOnLoss, RenderedVisionInTheLoopToo) {
  const Approach braked = blackoutWhileApproaching(1.5, sim::VisionMode::kRendered, 2);
  const Approach level = blackoutWhileApproaching(0.0, sim::VisionMode::kRendered, 2);
  EXPECT_EQ(braked.handed_back_before, 0u);
  EXPECT_GT(braked.onset_speed_mps, 0.05);
  EXPECT_LT(braked.onset_distance_m - braked.closest_m, 0.15);
  EXPECT_LT(braked.onset_distance_m - braked.closest_m,
            level.onset_distance_m - level.closest_m - 0.05);
}
