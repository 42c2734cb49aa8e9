// The approach keeps its speed limit: the PI position loop tracks a reference moving to the
// set-point at reference_speed_ratio x max_velocity_mps (its rate fed forward), not the
// set-point itself. In the SIL the EKF's velocity was 30-90 mm/s slow for seconds while its
// position was within 2 cm of the truth; on the set-point the velocity set-point sat at the limit
// for the whole approach, the inner loop held the ESTIMATE to it and the truth ran 1.1-2.2 x the
// limit. These tests fly the controller against a small plant (eq. 23's attitude lag as a
// first-order lag) with such a biased velocity estimate and an exact position.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "pole_quad/control/pole_servo_controller.h"
#include "pole_quad/sim/closed_loop_sim.h"

using namespace pole_quad::control;

namespace {

constexpr double kDt = 0.01;  // 100 Hz, the camera rate

struct Flight {
  double peak_1s_speed_mps = 0.0;  // true displacement over any 1 s window
  double max_abs_vsp_mps = 0.0;    // largest velocity set-point component
  double arrival_s = -1.0;         // first time within 8 cm of the set-point
  double final_error_m = 0.0;      // |x - set-point| at the end
  double max_ref_rate_mps = 0.0;   // the reference's speed
  double overshoot_m = 0.0;        // beyond the set-point (towards the pole)
};

// x from x0 to the set-point x1 (y = 0); the estimate's velocity is the truth's minus
// velocity_bias (slow when positive), its position exact.
Flight fly(const ServoParams& p, double x0, double x1, double velocity_bias, double duration_s) {
  PoleServoController servo(p);
  servo.setSetpoint({x1, 0.0, 0.6});
  servo.enable(true);
  double x = x0, v = 0.0, a = 0.0;
  const double tau = 0.1;  // eq. 23 settles in about 0.3-0.5 s; with the command link's delay
  std::vector<double> xs;
  Flight f;
  for (int k = 0; k * kDt <= duration_s; ++k) {
    const double t = k * kDt;
    ServoInput in;
    in.stamp_s = t;
    in.horizontal_valid = true;
    in.position_m = Eigen::Vector2d(x, 0.0);
    in.velocity_mps = Eigen::Vector2d(v - velocity_bias, 0.0);
    in.altitude_valid = true;
    in.height_m = 0.6;
    in.battery_voltage_v = 11.1;
    const ServoCommand c = servo.update(in);
    EXPECT_TRUE(c.valid);
    f.max_abs_vsp_mps = std::max(f.max_abs_vsp_mps, c.velocity_setpoint_mps.cwiseAbs().maxCoeff());
    f.max_ref_rate_mps = std::max(f.max_ref_rate_mps, servo.positionReferenceRate().norm());
    const double a_cmd = -p.horizontal.gravity_mps2 * std::sin(c.pitch_rad);
    xs.push_back(x);
    if (f.arrival_s < 0.0 && std::abs(x - x1) < 0.08) f.arrival_s = t;
    f.overshoot_m = std::max(f.overshoot_m, (x - x1) * (x1 > x0 ? 1.0 : -1.0));
    a += (a_cmd - a) * kDt / tau;
    v += a * kDt;
    x += v * kDt;
  }
  const int w = static_cast<int>(std::lround(1.0 / kDt));
  for (std::size_t i = w; i < xs.size(); ++i)
    f.peak_1s_speed_mps = std::max(f.peak_1s_speed_mps, std::abs(xs[i] - xs[i - w]));
  f.final_error_m = std::abs(x - x1);
  return f;
}

}  // namespace

// The cause, reproduced: on the set-point (ratio 0, the old controller) a 50 mm/s slow estimate
// gives a true speed of the limit + 50 mm/s for the whole approach; on the moving reference
// the position loop takes the bias out and the 1 s speed stays under 1.3 x the limit.
TEST(PositionReference, ASlowVelocityEstimateNoLongerOverspeedsTheApproach) {
  const HorizontalControlParams h;
  const double limit = h.max_velocity_mps, cruise = h.reference_speed_ratio * limit;
  for (const double bias : {0.0, 0.03, 0.05}) {
    ServoParams stepped;
    stepped.horizontal.reference_speed_ratio = 0.0;
    const Flight old = fly(stepped, -2.0, -1.2, bias, 25.0);
    const Flight now = fly(ServoParams(), -2.0, -1.2, bias, 25.0);
    std::printf(
        "velocity estimate %.0f mm/s slow: 1 s speed peak %.3f m/s on the set-point, %.3f on the "
        "reference; arrival %.1f / %.1f s; beyond the set-point %.3f / %.3f m\n",
        1000 * bias, old.peak_1s_speed_mps, now.peak_1s_speed_mps, old.arrival_s, now.arrival_s,
        old.overshoot_m, now.overshoot_m);
    if (bias >= 0.05) {
      EXPECT_GT(old.peak_1s_speed_mps, 1.4 * limit) << "the old controller's overspeed";
    }
    EXPECT_LE(now.peak_1s_speed_mps, 1.3 * limit) << "bias " << bias;
    EXPECT_LE(now.max_abs_vsp_mps, limit + 1e-12);
    EXPECT_LE(now.max_ref_rate_mps, cruise + 1e-12);  // y stays at 0
    // 0.72 m (to within 8 cm) at the cruise, less what the bias adds; the campaign's bar is 15 s.
    EXPECT_GT(now.arrival_s, 0.72 / (cruise + bias) - 0.5) << "bias " << bias;
    EXPECT_LT(now.arrival_s, 0.72 / cruise + 1.0) << "bias " << bias;
    EXPECT_LT(now.final_error_m, 0.02) << "bias " << bias;
    // Beyond the set-point: the bias's own offset (bias / position_kp until the integral takes
    // it out) and the inner loop's lag behind the braking reference (1.6 cm without a bias).
    EXPECT_LT(now.overshoot_m, bias / h.position_kp + 0.02) << "bias " << bias;
  }
}

// The reference alone (the estimate held still): each axis at reference_speed_ratio x the
// limit (the velocity set-point's limit is per axis too), braking at reference_decel_mps2 onto
// the set-point.
TEST(PositionReference, MovesAtTheRatioOfTheLimitAndBrakesOntoTheSetpoint) {
  const HorizontalControlParams h;
  const double cruise = h.reference_speed_ratio * h.max_velocity_mps;
  PoleServoController servo;
  servo.setSetpoint({-1.2, 0.0, 0.6});
  servo.enable(true);
  ServoInput in;
  in.horizontal_valid = true;
  in.altitude_valid = true;
  in.height_m = 0.6;
  in.battery_voltage_v = 11.1;
  in.position_m = Eigen::Vector2d(-2.0, 0.3);  // held still: only the reference moves
  double reached_x = -1.0, reached_y = -1.0, peak_x = 0.0, peak_y = 0.0;
  for (int k = 0; k <= 2000; ++k) {
    in.stamp_s = k * kDt;
    servo.update(in);
    const Eigen::Vector2d& rate = servo.positionReferenceRate();
    peak_x = std::max(peak_x, rate.x());
    peak_y = std::max(peak_y, -rate.y());
    EXPECT_GE(rate.x(), 0.0);
    EXPECT_LE(rate.y(), 0.0);
    if (reached_x < 0.0 && servo.positionReference().x() == -1.2) reached_x = in.stamp_s;
    if (reached_y < 0.0 && servo.positionReference().y() == 0.0) reached_y = in.stamp_s;
    if (k == 100) {
      EXPECT_NEAR(rate.x(), cruise, 1e-9);
      EXPECT_NEAR(rate.y(), -cruise, 1e-9);
    }
  }
  EXPECT_NEAR(peak_x, cruise, 1e-9);
  EXPECT_NEAR(peak_y, cruise, 1e-9);
  // At the cruise but for the braking distance v^2 / 2a, covered in v / a.
  const double brake_m = cruise * cruise / (2 * h.reference_decel_mps2);
  EXPECT_NEAR(reached_x, (0.8 - brake_m) / cruise + cruise / h.reference_decel_mps2, 0.05);
  EXPECT_NEAR(reached_y, (0.3 - brake_m) / cruise + cruise / h.reference_decel_mps2, 0.05);
  EXPECT_EQ(servo.positionReferenceRate().norm(), 0.0);
  // The set-point moved back behind the (stopped) reference: it turns towards it at once.
  servo.setSetpoint({-1.5, 0.0, 0.6});
  in.stamp_s += kDt;
  servo.update(in);
  EXPECT_NEAR(servo.positionReferenceRate().x(), -cruise, 1e-9);
}

// ratio 0: the set-point is the reference at once (the paper's loop as before).
TEST(PositionReference, RatioZeroStepsTheSetpointAsThePaper) {
  ServoParams p;
  p.horizontal.reference_speed_ratio = 0.0;
  PoleServoController servo(p);
  servo.setSetpoint({-1.2, 0.0, 0.6});
  servo.enable(true);
  ServoInput in;
  in.horizontal_valid = true;
  in.altitude_valid = true;
  in.height_m = 0.6;
  in.battery_voltage_v = 11.1;
  in.position_m = Eigen::Vector2d(-2.0, 0.0);
  in.stamp_s = 0.0;
  servo.update(in);
  in.stamp_s = kDt;
  const ServoCommand c = servo.update(in);
  EXPECT_NEAR(c.velocity_setpoint_mps.x(), 0.1, 1e-12);  // saturated at the limit at once
  EXPECT_EQ(servo.positionReference(), Eigen::Vector2d(-1.2, 0.0));
}

// The feedforward counts against the output limit: behind the reference and saturated, the
// integral does not wind up.
TEST(PiController, FeedforwardSaturatingTheOutputStopsTheIntegral) {
  PiController pi({1.0, 1.0, 0.0, 0.1, 1.0});
  for (int i = 0; i < 100; ++i) EXPECT_NEAR(pi.update(0.05, 0.0, kDt, 0.08), 0.1, 1e-12);
  EXPECT_NEAR(pi.integralTerm(), 0.0, 1e-12);
  // Unsaturated, the feedforward passes and the integral runs.
  PiController free({1.0, 1.0, 0.0, 1.0, 1.0});
  EXPECT_NEAR(free.update(0.01, 0.0, kDt, 0.05), 0.05 + 0.01 + 0.0001, 1e-12);
  EXPECT_NEAR(free.integralTerm(), 0.0001, 1e-12);
  EXPECT_NEAR(free.update(0.0, 0.0, kDt, NAN), 0.0601, 1e-12);  // non-finite: the last output
}

// The offline closed loop (plant, perturbed lines, EKF, the servo cycle): the campaign's 0.8 m
// approach, judged as the campaign judges it (the truth's displacement over 1 s, the first
// time within 8 cm).
TEST(PositionReference, ClosedLoopApproachKeepsTheLimit) {
  namespace sim = pole_quad::sim;
  const double cruise =
      ServoParams().horizontal.reference_speed_ratio * ServoParams().horizontal.max_velocity_mps;
  for (unsigned seed = 1; seed <= 3; ++seed) {
    for (const bool stepped : {true, false}) {
      const double ratio = stepped ? 0.0 : ServoParams().horizontal.reference_speed_ratio;
      sim::ClosedLoopConfig c;
      c.vision = sim::VisionMode::kPerturbedLines;
      c.duration_s = c.metrics_end_s = 20.0;
      c.start_position_m = Eigen::Vector3d(-2.0, 0.0, -1.0);
      c.setpoints = {{0.0, {-1.2, 0.0, 1.0}}};
      c.servo.horizontal.reference_speed_ratio = ratio;
      const sim::ClosedLoopResult r = sim::runClosedLoop(c, seed);
      double peak = 0.0, arrival = -1.0;
      for (std::size_t i = 0, j = 0; i < r.trace.size(); ++i) {
        const sim::ClosedLoopSample& s = r.trace[i];
        if (arrival < 0.0 && std::hypot(s.truth[0] + 1.2, s.truth[1]) < 0.08) arrival = s.t;
        while (j < r.trace.size() && r.trace[j].t < s.t + 1.0) ++j;
        if (j == r.trace.size()) break;
        const sim::ClosedLoopSample& e = r.trace[j];
        peak = std::max(peak,
                        std::hypot(e.truth[0] - s.truth[0], e.truth[1] - s.truth[1]) / (e.t - s.t));
      }
      std::printf("seed %u, reference_speed_ratio %.1f: 1 s speed peak %.3f m/s, arrival %.1f s\n",
                  seed, ratio, peak, arrival);
      EXPECT_EQ(r.frames_lost, 0u);
      EXPECT_GT(arrival, 0.0) << "seed " << seed;
      EXPECT_LT(arrival, 15.0) << "seed " << seed;
      if (!stepped) {
        EXPECT_LE(peak, 1.3 * c.servo.horizontal.max_velocity_mps) << "seed " << seed;
        EXPECT_GT(arrival, 0.72 / cruise - 1.0) << "seed " << seed << ": 0.72 m at the cruise";
      }
    }
  }
}
