// The offline closed loop of section V: plant physics, the step response of Fig. 10, the
// hover of Fig. 12 against the paper's Tables I and II, and a camera blackout mid-hover.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "pole_quad/sim/closed_loop_sim.h"
#include "pole_quad/sim/quadrotor_plant.h"
#include "test_sim_tool.h"

using namespace pole_quad;

TEST(QuadrotorPlant, TiltGivesTheSmallAngleAccelerationOfSectionVA) {
  sim::PlantParams p;
  p.accel_noise_density = p.vertical_accel_noise_density = 0.0;
  sim::QuadrotorPlant plant(p, 1);
  plant.reset(Eigen::Vector3d(-1.2, 0, -0.6));
  sim::StickCommand cmd;
  cmd.pitch_stick = 0.05 * plant.stickPerRadian();  // 0.05 rad
  cmd.thrust = 0.5 * std::pow(11.1 / plant.batteryVoltage(0.0), 2);
  for (int i = 0; i < 2000; ++i) plant.step(0.001, cmd);  // 2 s: attitude settled
  EXPECT_NEAR(plant.state().pitch_rad, 0.05, 1e-3);
  EXPECT_NEAR(plant.state().accel_mps2.x(), -9.81 * std::sin(0.05), 0.01);
  EXPECT_NEAR(plant.state().accel_mps2.y(), 0.0, 1e-9);
}

TEST(QuadrotorPlant, DisturbanceDoesNotDependOnTheIntegrationStep) {
  // Velocity variance after T seconds of white acceleration with density q is q T:
  // 0.0025 m^2/s^3 * 4 s = 0.01 m^2/s^2, whatever the step.
  for (double dt : {0.001, 0.005}) {
    double sum2 = 0.0;
    const int runs = 300;
    for (int r = 0; r < runs; ++r) {
      sim::PlantParams p;
      p.vertical_accel_noise_density = 0.0;
      sim::QuadrotorPlant plant(p, 100 + r);
      plant.reset(Eigen::Vector3d(-1.2, 0, -0.6));
      sim::StickCommand hover;
      hover.thrust = 0.5 * std::pow(11.1 / plant.batteryVoltage(0.0), 2);
      for (int i = 0; i < std::lround(4.0 / dt); ++i) plant.step(dt, hover);
      sum2 += std::pow(plant.state().velocity_mps.x(), 2);
    }
    // Standard error of a 300-sample variance is about 8%: allow 25%.
    EXPECT_NEAR(sum2 / runs, 0.01, 0.0025) << "dt " << dt;
  }
}

TEST(ClosedLoop, StepResponseReproducesFig10) {
  // Paper: rise time about 5 s (3-7 s accepted), std 0.031 m over 5-30 s. Over seeds 1-6
  // here: rise 3.7-4.3 s, std 0.016-0.027 m.
  for (unsigned seed = 1; seed <= 3; ++seed) {
    sim::ClosedLoopConfig c;
    c.vision = sim::VisionMode::kPerturbedLines;
    c.duration_s = 30.0;
    c.start_position_m = Eigen::Vector3d(-1.5, 0, -0.6);
    c.setpoints = {{0.0, {-1.5, 0.0, 0.6}}, {1.0, {-1.0, 0.0, 0.6}}};
    // Fig. 10 is the paper's loop on the stepped set-point (the default's moving reference
    // takes 0.5 m at 0.06 m/s: test_control_reference.cpp).
    c.servo.horizontal.reference_speed_ratio = 0.0;
    const sim::ClosedLoopResult r = sim::runClosedLoop(c, seed);
    const double rise = sim::riseTime(r.trace, 1.0, -1.5, -1.0);
    EXPECT_GE(rise, 3.0) << "seed " << seed;
    EXPECT_LE(rise, 7.0) << "seed " << seed;
    EXPECT_LE(sim::truthStd(r.trace, 0, 5.0, 30.0), 0.031) << "seed " << seed;
    EXPECT_EQ(r.frames_lost, 0u);
  }
}

// Climbing the pole in steps (the inspection's main motion; the demo mission climbs 0.4 m):
// a 0.4 m height set-point step. With eq. 24's PID on the step itself (max_climb_rate_mps 0)
// the peak was 0.07-0.11 m over the new height for seeds 1-3 (18-28%); with the trapezoidal
// reference (0.2 m/s, 0.3 m/s^2) and its acceleration fed forward it is within the hover's
// own noise. The bound, 4 cm (10% of the step), is half the best stepped run.
TEST(ClosedLoop, HeightStepClimbsWithoutMuchOvershoot) {
  for (unsigned seed = 1; seed <= 3; ++seed) {
    for (const bool stepped : {false, true}) {
      sim::ClosedLoopConfig c;
      c.vision = sim::VisionMode::kPerturbedLines;
      c.duration_s = 20.0;
      c.start_position_m = Eigen::Vector3d(-1.2, 0, -1.0);
      c.setpoints = {{0.0, {-1.2, 0.0, 1.0}}, {5.0, {-1.2, 0.0, 1.4}}};
      if (stepped) c.servo.altitude.max_climb_rate_mps = 0.0;
      const sim::ClosedLoopResult r = sim::runClosedLoop(c, seed);
      double peak = 0.0, settled = -1.0;
      for (const sim::ClosedLoopSample& s : r.trace) {
        if (s.t < 5.0) continue;
        const double h = -s.truth[2];
        peak = std::max(peak, h);
        if (std::abs(h - 1.4) > 0.04) {
          settled = -1.0;
        } else if (settled < 0.0) {
          settled = s.t - 5.0;
        }
      }
      std::printf(
          "seed %u, %s: height step 1.0 -> 1.4 m: peak %.3f m (overshoot %.0f%%), "
          "within 4 cm from %.2f s after the step\n",
          seed, stepped ? "stepped PID" : "trapezoidal reference", peak, 100.0 * (peak - 1.4) / 0.4,
          settled);
      if (stepped) {
        EXPECT_GT(peak - 1.4, 0.06) << "seed " << seed << ": the stepped PID's overshoot";
      } else {
        EXPECT_LT(peak - 1.4, 0.04) << "seed " << seed;
        EXPECT_GT(settled, 1.5) << "seed " << seed << ": 0.4 m at 0.2 m/s takes 2 s";
        EXPECT_LT(settled, 4.0) << "seed " << seed;
      }
    }
  }
}

TEST(ClosedLoop, HoverWithVisionInTheLoopBeatsThePaperAt100Hz) {
  sim::ClosedLoopConfig c;
  c.duration_s = 25.0;
  c.metrics_start_s = 5.0;
  c.metrics_end_s = 25.0;
  const sim::ClosedLoopResult r = sim::runClosedLoop(c, 1);
  EXPECT_EQ(r.frames_lost, 0u);
  EXPECT_EQ(r.ekf_reinitialisations, 1u);  // the bootstrap at start only
  // Table I, 100 Hz column (x, y, vx, vy, roll, pitch) and 70 Hz (z, vz).
  const double table1[8] = {
      0.0284, 0.0071, 0.0089, 0.0941, 0.0335, 0.0586, 1.44 * M_PI / 180, 1.38 * M_PI / 180};
  for (int i = 0; i < 8; ++i) {
    EXPECT_LT(r.estimation_rms[i], table1[i]) << sim::tableStateNames()[i];
  }
  // The filters are consistent in the loop, not only accurate: the paper's Fig. 12 bands.
  for (int i = 0; i < 8; ++i) {
    EXPECT_GE(r.within_3sigma[i], 0.95) << sim::tableStateNames()[i];
  }
  // Table II, 100 Hz (x, y, vx, vy) and 70 Hz (z, vz).
  const double table2[6] = {0.0444, 0.0232, 0.0613, 0.0522, 0.0180, 0.0278};
  for (int i = 0; i < 6; ++i) {
    if (i == 4) continue;  // vy: see below
    EXPECT_LT(r.control_rms[i], table2[i]) << sim::tableStateNames()[i];
  }
  // The paper's vy control RMS (0.018 m/s) is what an ideal, lag-free P velocity loop of
  // gain 4 /s would leave under the white disturbance of section V-A (sqrt(q / 2k) with
  // q = 0.0025 m^2/s^3): not reachable with attitude lag and delays. Held within 60%.
  EXPECT_LT(r.control_rms[4], 1.6 * table2[4]);
}

TEST(ClosedLoop, CameraBlackoutHoldsLevelStaysClearAndRecovers) {
  sim::ClosedLoopConfig c;
  c.duration_s = 16.0;
  c.blackout_start_s = 6.0;
  c.blackout_end_s = 7.0;
  c.metrics_start_s = 12.0;
  c.metrics_end_s = 16.0;
  const sim::ClosedLoopResult r = sim::runClosedLoop(c, 2);
  EXPECT_GE(r.frames_lost, 95u);             // the blanked second, at 100 Hz
  EXPECT_GT(r.hold_level_cycles, 80u);       // level attitude while blind
  EXPECT_EQ(r.handed_back_cycles, 0u);       // 1 s < the 3 s hand-back limit
  EXPECT_GT(r.min_distance_to_pole_m, 0.6);  // never inside the safety radius
  // Recovered: tracking again and back on the set-point within 5 s.
  EXPECT_LT(r.control_rms[0], 0.05);
  EXPECT_LT(r.control_rms[1], 0.05);
  EXPECT_EQ(r.trace.back().track, vision::TrackStatus::kTracking);
}

TEST(ClosedLoop, SameSeedSameNumbers) {
  sim::ClosedLoopConfig c;
  c.vision = sim::VisionMode::kPerturbedLines;
  c.duration_s = 5.0;
  c.metrics_start_s = 1.0;
  const auto a = sim::runClosedLoop(c, 9), b = sim::runClosedLoop(c, 9);
  EXPECT_EQ(a.control_rms, b.control_rms);
  EXPECT_EQ(a.estimation_rms, b.estimation_rms);
}

namespace {
// Every trace sample's estimate, truth and track status equal, and the tables equal.
void expectSameRun(const sim::ClosedLoopResult& a, const sim::ClosedLoopResult& b) {
  ASSERT_EQ(a.trace.size(), b.trace.size());
  for (std::size_t k = 0; k < a.trace.size(); ++k) {
    ASSERT_EQ(a.trace[k].estimate, b.trace[k].estimate) << "frame " << k;
    ASSERT_EQ(a.trace[k].truth, b.trace[k].truth) << "frame " << k;
    ASSERT_EQ(a.trace[k].track, b.trace[k].track) << "frame " << k;
  }
  EXPECT_EQ(a.estimation_rms, b.estimation_rms);
  EXPECT_EQ(a.control_rms, b.control_rms);
  EXPECT_EQ(a.frames_lost, b.frames_lost);
  EXPECT_EQ(a.line_outcomes.summary(), b.line_outcomes.summary());
}
}  // namespace

// Tracking frames drawn only in the tracker's search band (the simulator's default, for
// speed) give the run of whole frames bit for bit: same lines, so same estimates and control.
TEST(ClosedLoop, SearchBandRenderingGivesTheFullRendersRun) {
  sim::ClosedLoopConfig c;
  c.duration_s = 8.0;
  c.metrics_start_s = 2.0;
  c.metrics_end_s = 8.0;
  const sim::ClosedLoopResult band = sim::runClosedLoop(c, 4);
  c.render_search_band = false;
  const sim::ClosedLoopResult whole = sim::runClosedLoop(c, 4);
  EXPECT_EQ(whole.frames_rendered_band, 0u);
  EXPECT_GT(band.frames_rendered_band, band.frames - 5);  // all but the bootstrap frames
  expectSameRun(band, whole);
}

// A search that fails (here when fewer than 99 % of its samples are inliers: 3 frames of 600)
// recovers on the whole frame: the frame is completed before the tracker's recoveries read it,
// and the run is still the whole frames' run.
TEST(ClosedLoop, SearchBandFramesAreCompletedForTheTrackersRecoveries) {
  sim::ClosedLoopConfig c;
  c.duration_s = 6.0;
  c.metrics_start_s = 1.0;
  c.metrics_end_s = 6.0;
  c.vision_params.tracker.min_inlier_ratio = 0.99;
  const sim::ClosedLoopResult band = sim::runClosedLoop(c, 5);
  c.render_search_band = false;
  const sim::ClosedLoopResult whole = sim::runClosedLoop(c, 5);
  EXPECT_GT(band.frames_completed_for_recovery, 0u);
  expectSameRun(band, whole);
}

TEST(ClosedLoop, ThirtyHertzVisionIsWorseThanAHundred) {
  // The paper's Tables I and II: control and the visual states' estimation improve with the
  // visual sampling rate (fixed gains, two frames of processing delay at each rate). The
  // velocity no longer does by much: between frames the filter fuses each IMU sample (61 Hz)
  // at its own stamp, so vx at 30 Hz is ~25 % above 100 Hz (seeds 4-6: 0.0230 vs 0.0186
  // m/s), where the paper's filter, fusing the IMU at the frames only, lost a factor of 1.3 or
  // more. Means of three seeds: one 15 s run's x estimate is within its noise of the other
  // rate's (seed 4: 3.71 vs 3.72 mm; seeds 4-6: 3.89 vs 3.69 mm). Seed 4 alone passed only with
  // the background texture it happened to get from OpenCV's global generator after the
  // renderers of the tests before it.
  sim::ClosedLoopResult r[2];
  const double rates[2] = {30.0, 100.0};
  for (int i = 0; i < 2; ++i) {
    for (std::uint32_t seed = 4; seed <= 6; ++seed) {
      sim::ClosedLoopConfig c;
      c.duration_s = 20.0;
      c.metrics_start_s = 5.0;
      c.camera_rate_hz = rates[i];
      c.processing_delay_s = 2.0 / rates[i];
      const sim::ClosedLoopResult one = sim::runClosedLoop(c, seed);
      r[i].control_rms += one.control_rms / 3.0;
      r[i].estimation_rms += one.estimation_rms / 3.0;
    }
  }
  EXPECT_GT(r[0].control_rms[0], r[1].control_rms[0]);              // x
  EXPECT_GT(r[0].estimation_rms[0], r[1].estimation_rms[0]);        // x, from the lines
  EXPECT_LT(r[0].estimation_rms[3], 1.3 * r[1].estimation_rms[3]);  // vx: carried by the IMU
}

TEST(ClosedLoopTool, HoverWritesTheTablesAndTheirConsistency) {
  const std::string out = sim_tool_test::outDir("hover");
  cv::FileStorage fs;
  ASSERT_NO_FATAL_FAILURE(
      sim_tool_test::runWritingMetrics("--scenario hover --duration 12 --seed 2", out, &fs));
  EXPECT_EQ(static_cast<std::string>(fs["scenario"]), "hover");
  const double rms_y = fs["estimation_rms"]["y_m"];
  EXPECT_GT(rms_y, 0.0);
  EXPECT_LT(rms_y, 0.0071);  // the paper's Table I, 100 Hz
  const double inside = fs["within_3sigma"]["x_m"];
  EXPECT_GE(inside, 0.9);
  const double ctrl_x = fs["control_rms"]["x_m"];
  EXPECT_LT(ctrl_x, 0.0444);  // the paper's Table II, 100 Hz
  EXPECT_EQ(static_cast<int>(fs["frames_lost"]), 0);
  EXPECT_FALSE(cv::imread(out + "/hover.png").empty());
  std::system(("rm -rf " + out).c_str());
}
