// The offline closed loop (section V, Figs. 9, 10, 12; Tables I and II): plant and sensors
// at their own rates, the camera rendered from the true pose and tracked (or, for the
// controller-only Fig. 10 study, the true lines perturbed with the tracker's noise), the
// horizontal EKF and altitude KF, the pole servo, and the delays of Fig. 9 (20 ms from
// exposure to estimate, 8.3 ms command link). One thread, simulated time, deterministic
// for a seed, much faster than real time. The controller sees only the estimators.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <cstdint>
#include <vector>

#include "pole_quad/control/control_params.h"
#include "pole_quad/control/pole_servo_controller.h"
#include "pole_quad/estimation/estimation_params.h"
#include "pole_quad/estimation/measurement_outcome.h"
#include "pole_quad/sim/plant_params.h"
#include "pole_quad/sim/pole_renderer_params.h"
#include "pole_quad/vision/track_result.h"
#include "pole_quad/vision/vision_params.h"

namespace pole_quad {
namespace sim {

enum class VisionMode {
  kRendered,        // renderer -> line tracker: the full vision pipeline in the loop
  kPerturbedLines,  // exact silhouette lines + white noise (no images)
};

struct TimedSetpoint {
  double t_s = 0.0;  // from this time on
  control::Setpoint setpoint;
};

struct ClosedLoopConfig {
  double duration_s = 60.0;
  double sim_step_s = 0.001;          // plant integration step [s]
  double camera_rate_hz = 100.0;      // [Hz]
  double processing_delay_s = 0.020;  // exposure to estimate: 2 frames (Fig. 9) [s]
  double command_delay_s = 0.0083;    // onboard computer to FlightCtrl (Fig. 9) [s]
  VisionMode vision = VisionMode::kRendered;
  double perturbed_alpha_sigma_rad = 0.0017;  // kPerturbedLines noise [rad]
  double perturbed_beta_sigma_px = 0.15;      // [px]
  Eigen::Vector3d start_position_m = Eigen::Vector3d(-1.2, 0.0, -0.6);  // W, z down
  std::vector<TimedSetpoint> setpoints = {TimedSetpoint()};
  double blackout_start_s = -1.0;  // camera blanked (black frames) in [start, end) [s]
  double blackout_end_s = -1.0;
  double metrics_start_s = 10.0;  // interval of the tables [s]
  double metrics_end_s = 70.0;

  PlantParams plant;
  ImuModelParams imu;
  SonarModelParams sonar;
  // camera.distortion set: frames are rendered through that lens (sim/lens_distortion.h), and
  // the tracker is given it (the camera_info's D) unless tracker_ignores_distortion.
  geometry::CameraIntrinsics camera;
  bool tracker_ignores_distortion = false;
  // A tracking frame drawn only in the columns the tracker will search
  // (LineTracker::nextSearchColumns), a bootstrap frame whole, and a frame whose search failed
  // completed before the tracker's recoveries read it: the results are the full render's,
  // bit for bit. No band through a lens. false: every frame drawn whole.
  bool render_search_band = true;
  geometry::PoleParams pole;
  RenderParams render = fastRenderParams();
  vision::VisionParams vision_params;
  estimation::HorizontalEkfParams ekf = defaultEkfParams();
  estimation::HorizontalCycleParams cycle;  // the onboard cycle's start and restart rules
  estimation::AltitudeKfParams altitude;
  control::ServoParams servo;

  // EKF noise matched to the simulated sensors: the IMU's noise at 70 Hz and the tracker's
  // sub-pixel lines, with a margin for the rolling shutter and blur of real frames.
  static estimation::HorizontalEkfParams defaultEkfParams();
  // The renderer's defaults with the cheaper nearest-neighbour background.
  static RenderParams fastRenderParams();
};

// States in the order of the paper's tables: x, y, z, vx, vy, vz, roll, pitch.
using TableVector = Eigen::Matrix<double, 8, 1>;
const std::array<const char*, 8>& tableStateNames();

struct ClosedLoopSample {
  double t = 0.0;
  TableVector truth, estimate, sigma;
  Eigen::Vector3d setpoint;  // x, y, z (z down)
  Eigen::Vector2d velocity_setpoint;
  control::ServoMode mode = control::ServoMode::kIdle;
  vision::TrackStatus track = vision::TrackStatus::kLost;
};

struct ClosedLoopResult {
  std::vector<ClosedLoopSample> trace;               // one per processed camera frame
  TableVector estimation_rms = TableVector::Zero();  // Table I, over the metrics interval
  TableVector within_3sigma = TableVector::Zero();   // fraction of estimates inside 3 sigma
  // Table II: truth against the set-point: positions against the position set-point,
  // vx and vy against the position loop's velocity output (the paper's desired velocity,
  // Fig. 12b), vz against zero.
  Eigen::Matrix<double, 6, 1> control_rms = Eigen::Matrix<double, 6, 1>::Zero();
  double min_distance_to_pole_m = 1e9;  // closest approach of the vehicle to the pole axis
  std::uint64_t frames = 0, frames_tracked = 0, frames_lost = 0;
  std::uint64_t ekf_reinitialisations = 0;
  std::uint64_t handed_back_cycles = 0, hold_level_cycles = 0;
  estimation::OutcomeCounters line_outcomes, sonar_outcomes;
  double simulated_s = 0.0;
  std::uint64_t frames_rendered_band = 0;           // drawn in the tracker's search band only
  std::uint64_t frames_completed_for_recovery = 0;  // of those, drawn whole for a recovery
};

ClosedLoopResult runClosedLoop(const ClosedLoopConfig& config, std::uint32_t seed);

// Step-response figures of Fig. 10 from a trace: 10-90% rise time of truth x for a step
// from x0 to x1 starting at t_step, and the standard deviation of truth x in [t0, t1].
double riseTime(const std::vector<ClosedLoopSample>& trace, double t_step, double x0, double x1);
double truthStd(const std::vector<ClosedLoopSample>& trace, int state, double t0, double t1);

}  // namespace sim
}  // namespace pole_quad
