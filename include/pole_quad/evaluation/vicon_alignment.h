// Alignment of Vicon ground truth with the onboard estimates (DESIGN.md "Replay against
// Vicon", the procedure behind the paper's Tables I and II): the Vicon stamp offset (a
// least-squares fit of the roll/pitch residual - or the position residual - over a grid of
// offsets with parabolic sub-sample refinement), the rigid
// transform Vicon world -> paper W (Eigen::umeyama without scale, or the mean of the
// attitude-implied rotations in a hover) and the body-to-marker offset, jointly.
// Model: p_W(t) = R (m(t + offset) + M(t + offset) o) + T, with m, M the marker's position
// and orientation in the Vicon world and o the body origin in the marker frame; the marker
// frame is taken to be the body's FLU frame (REP-103 base_link).
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "pole_quad/evaluation/evaluation_params.h"
#include "pole_quad/evaluation/flight_log.h"

namespace pole_quad {
namespace evaluation {

// An estimated pose at an estimate stamp: position in W (z down), roll and pitch of eq. 1.
struct EstimatePose {
  double t = 0.0;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  double roll_rad = 0.0, pitch_rad = 0.0;
};

struct ViconAlignment {
  bool ok = false;
  std::string message;           // why the alignment failed, or what to be careful about
  double time_offset_s = 0.0;    // Vicon stamp = estimate stamp + offset [s]
  bool offset_at_limit = false;  // the minimum sat at the edge of the search range
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();     // W R vicon
  Eigen::Vector3d translation_m = Eigen::Vector3d::Zero();    // [m]
  Eigen::Vector3d marker_offset_m = Eigen::Vector3d::Zero();  // body origin in the marker frame
  std::string rotation_method;                                // "umeyama", "attitude" or "given"
  double residual_rms_m = 0.0;  // position residual at the solution [m]
  int samples = 0;              // estimate samples used in the fit
  // The search (cost in m^2 or rad^2, per AlignmentParams::offset_from), for reports.
  std::vector<double> offset_grid_s, offset_cost;
};

// The paper's W from eq. 1's inverse: roll and pitch of W R B (pitch in [-pi/2, pi/2]).
Eigen::Vector2d rollPitchOf(const Eigen::Matrix3d& world_from_body);

// Marker pose at stamp q (position linear, orientation slerp); false outside the series or
// across a gap longer than max_span_s.
bool interpolatePose(const std::vector<PoseSample>& vicon, const std::vector<double>& stamps,
                     double q, double max_span_s, PoseSample* out);

ViconAlignment alignVicon(const std::vector<EstimatePose>& estimates,
                          const std::vector<PoseSample>& vicon, const EvaluationParams& params);

// The body's position and attitude (W R B, B = FRD) in W from one marker pose.
Eigen::Vector3d bodyPosition(const PoseSample& s, const ViconAlignment& a);
Eigen::Matrix3d bodyRotation(const PoseSample& s, const ViconAlignment& a);

// Vicon turned into truth in W at estimate time (stamp - offset): positions, roll, pitch and
// velocities by a least-squares slope over +-params.velocity_half_window_s (not across gaps).
std::vector<TruthSample> viconTruth(const std::vector<PoseSample>& vicon, const ViconAlignment& a,
                                    const EvaluationParams& params);

}  // namespace evaluation
}  // namespace pole_quad
