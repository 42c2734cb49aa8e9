// Parameters of the flight evaluator (DESIGN.md "Replay against Vicon"; the paper's
// Tables I and II and Fig. 12): how the estimates are aligned with Vicon in time and
// space, what counts as a gap, and the interval of the tables.
#pragma once

#include <Eigen/Dense>
#include <cmath>

namespace pole_quad {
namespace evaluation {

struct AlignmentParams {
  // Search range of the Vicon stamp offset (Vicon stamp = estimate stamp + offset) [s].
  double max_offset_s = 0.1;
  double offset_step_s = 0.001;  // grid step of the search, refined by a parabola [s]
  bool estimate_offset = true;   // false: use fixed_offset_s
  // What the offset search minimises. kAttitude: the roll/pitch residual - the IMU attitude
  // reaches the filter with little lag and the vehicle tilts all the time, so this measures
  // the Vicon latency itself; kPosition: the position residual, which also absorbs the
  // filter's own lag (and is weak in a hover).
  enum class OffsetFrom { kAttitude, kPosition };
  OffsetFrom offset_from = OffsetFrom::kAttitude;
  double fixed_offset_s = 0.0;  // [s]
  // Vicon world -> paper W (z down): estimated unless given.
  bool estimate_transform = true;
  // Vicon's world is levelled to gravity at its calibration (z up), as the pole frame is:
  // W R vicon = S Rz(yaw), only the yaw (and the translation) estimated. A free 3-D rotation
  // (false) fitted to the filter's own positions or attitudes tilts the "truth" by the
  // filter's mean attitude error (0.6 deg in pitch on the demo) and so hides it.
  bool level_vicon = true;
  Eigen::Matrix3d fixed_rotation = Eigen::Matrix3d::Identity();   // W R vicon
  Eigen::Vector3d fixed_translation_m = Eigen::Vector3d::Zero();  // [m]
  // How the rotation W R vicon is estimated. kPositions: from the trajectory (level_vicon:
  // the yaw of a 2-D Procrustes fit of the horizontal positions; else Umeyama; needs motion
  // in two directions); kAttitude: the mean of the rotations the estimated roll and pitch
  // (yaw 0, the paper's vehicle facing the pole) imply with Vicon's orientation (level_vicon:
  // only its yaw), which works in a hover; kAuto: kPositions when the trajectory's
  // second-largest extent (RMS about its mean) exceeds min_extent_for_positions_m, else
  // kAttitude.
  enum class RotationMethod { kAuto, kPositions, kAttitude };
  RotationMethod rotation_method = RotationMethod::kAuto;
  double min_extent_for_positions_m = 0.1;  // [m]
  // Body origin in the marker frame [m]; estimated unless given. Observable only through
  // attitude changes: ridge weight (per sample, on |o|^2) that keeps it near zero when the
  // attitude barely moves (hover), where it is indistinguishable from the translation.
  bool estimate_marker_offset = true;
  Eigen::Vector3d fixed_marker_offset_m = Eigen::Vector3d::Zero();
  // 1e-2: estimated where the tilt RMS exceeds ~0.1 rad; in a hover it stays near zero and
  // the translation carries it (harmless: with small tilts M o is a constant).
  double marker_offset_ridge = 1e-2;  // [rad^2 of tilt variance, dimensionless]
  int refit_iterations = 4;           // transform <-> marker-offset alternations
};

// What the estimates are judged against.
enum class TruthSource {
  kAuto,         // the simulator's exact truth when the log has it, else Vicon
  kVicon,        // Vicon, aligned in time and space (the paper's procedure)
  kGroundTruth,  // the simulator's sim/ground_truth (already in W, no alignment)
};

struct EvaluationParams {
  TruthSource truth = TruthSource::kAuto;
  AlignmentParams alignment;
  // Interval of the tables, seconds from the first message of the bag; t1 < 0 = to the end.
  double interval_start_s = 0.0;
  double interval_end_s = -1.0;
  // A series has a gap where consecutive stamps are further apart than
  // max(gap_factor * median spacing, gap_min_s).
  double gap_factor = 5.0;
  double gap_min_s = 0.05;  // [s]
  // Vicon velocity: least-squares slope of the positions over +- this half-window [s]
  // (0.05 s: 0.5 mm Vicon noise at 100 Hz gives ~5 mm/s, and a 0.2 Hz manoeuvre < 1 mm/s bias).
  double velocity_half_window_s = 0.05;
  // NEES band: fraction of samples whose NEES is below the chi-square quantile at this
  // probability (0.9973 = the 3-sigma equivalent).
  double nees_probability = 0.9973;
  // Vicon's own noise (the simulator's vicon/position_sigma_m, rotation_sigma_deg), added to
  // the filter's covariance in the consistency figures (NEES, inside 3 sigma) when Vicon is
  // the truth; its velocity's follows from the slope window. The exact truth adds none.
  double vicon_position_sigma_m = 0.0005;              // [m]
  double vicon_attitude_sigma_rad = 0.1 * M_PI / 180;  // [rad]
};

}  // namespace evaluation
}  // namespace pole_quad
