// The paper's Table I (estimation RMS per state x, y, z, vx, vy, vz, roll, pitch against
// aligned Vicon), Table II (control RMS against the set-point) and the filters' consistency
// (NEES, fraction inside 3 sigma) for one recorded flight, plus the gaps and missing pieces
// that limit what could be judged. Section V of the paper; DESIGN.md "Replay against Vicon".
#pragma once

#include <Eigen/Dense>
#include <array>
#include <string>
#include <vector>

#include "pole_quad/evaluation/evaluation_params.h"
#include "pole_quad/evaluation/flight_log.h"
#include "pole_quad/evaluation/time_series.h"
#include "pole_quad/evaluation/vicon_alignment.h"

namespace pole_quad {
namespace evaluation {

// Table order: x, y, z, vx, vy, vz, roll, pitch (W, z down) [m, m/s, rad].
using StateVector = Eigen::Matrix<double, 8, 1>;
enum TableState { kX = 0, kY, kZ, kVx, kVy, kVz, kRoll, kPitch };
const std::array<const char*, 8>& tableStateNames();  // "x_m", ... "pitch_rad"
// Table II order: x, y, z, vx, vy, vz.
const std::array<const char*, 6>& controlStateNames();

// One filter output judged against the truth at its stamp; NaN where there is none.
struct TraceSample {
  double t = 0.0;  // seconds from the start of the recording
  StateVector estimate = StateVector::Constant(std::nan(""));
  StateVector sigma = StateVector::Constant(std::nan(""));
  StateVector truth = StateVector::Constant(std::nan(""));
  Eigen::Vector3d setpoint = Eigen::Vector3d::Constant(std::nan(""));  // W, z down
};

struct EstimationTable {
  StateVector rms = StateVector::Constant(std::nan(""));   // Table I [m, m/s, rad]
  StateVector bias = StateVector::Constant(std::nan(""));  // mean error (estimate - truth)
  // Against sigma^2 plus the truth's own noise (FlightEvaluation::truth_sigma).
  StateVector within_3sigma = StateVector::Constant(std::nan(""));  // fraction [0..1]
  StateVector nees = StateVector::Constant(std::nan(""));  // mean of e^2 / sigma^2 (expect 1)
  Eigen::Matrix<int, 8, 1> samples = Eigen::Matrix<int, 8, 1>::Zero();
};

struct ControlTable {
  Eigen::Matrix<double, 6, 1> rms = Eigen::Matrix<double, 6, 1>::Constant(std::nan(""));
  int samples = 0;
  std::string source;              // "vicon", "ground_truth" or "estimate" (no truth)
  std::string velocity_reference;  // what vx, vy were compared with
  bool servoing_only = false;      // restricted to control/mode == servoing
};

struct Consistency {
  // Over the six physical states (x, y, vx, vy, roll, pitch), with the truth's noise added.
  double horizontal_nees_mean = std::nan("");    // expected 6 for a consistent filter
  double altitude_nees_mean = std::nan("");      // expected 2
  double horizontal_within_band = std::nan("");  // fraction under the chi-square quantile
  double altitude_within_band = std::nan("");
  int horizontal_samples = 0, altitude_samples = 0;
};

struct TrackerSummary {
  int frames = 0, tracked = 0, lost = 0;
  double longest_loss_s = 0.0;
};

struct FlightEvaluation {
  std::string name;
  std::string truth_source;  // "vicon", "ground_truth" or "" (none)
  ViconAlignment alignment;  // when truth_source == "vicon"
  // The truth's own noise per state (Vicon's; zero for the exact truth), part of the
  // consistency figures' covariance.
  StateVector truth_sigma = StateVector::Zero();
  double interval_start_s = 0.0, interval_end_s = 0.0;  // seconds from the start
  EstimationTable estimation;
  ControlTable control;
  Consistency consistency;
  TrackerSummary tracker;
  std::vector<Gap> vicon_gaps, horizontal_gaps, altitude_gaps;  // seconds from the start
  std::vector<std::string> problems;  // what is missing or suspect, one sentence each
  std::vector<TraceSample> horizontal_trace, altitude_trace;
  std::vector<TrackSample> tracks;  // seconds from the start
  bool complete() const { return problems.empty(); }
};

FlightEvaluation evaluateFlight(const FlightLog& log, const EvaluationParams& params);

}  // namespace evaluation
}  // namespace pole_quad
