// The paper's Fig. 6 experiment (section IV-A-3): a virtual camera moved sinusoidally in
// x, y, roll and pitch in front of the pole, its two edge lines perturbed with
// sigma_alpha = 1 deg and sigma_beta = 4 px, the horizontal EKF run at the camera rate
// for 10 s. Monte-Carlo over seeds, it reports per-state RMS error, the fraction of
// samples inside +-3 sigma and the filter's consistency (NEES against its chi-square band).
#pragma once

#include <Eigen/Dense>
#include <array>
#include <cstdint>
#include <vector>

#include "pole_quad/estimation/estimation_params.h"
#include "pole_quad/estimation/measurement_outcome.h"

namespace pole_quad {
namespace sim {

struct Fig6Config {
  double duration_s = 10.0;            // [s], the paper's 10 s
  double rate_hz = 100.0;              // camera and filter rate [Hz]
  double alpha_sigma_rad = 0.0174533;  // line angle noise, 1 deg [rad]
  double beta_sigma_px = 4.0;          // line column noise [px]
  // IMU noise as densities; per-sample sigma = density / sqrt(dt).
  double accel_noise_density = 0.05;       // [m/s^2/sqrt(Hz)]
  double euler_rate_noise_density = 0.01;  // [rad/s/sqrt(Hz)]
  double attitude_sigma_rad = 0.0087;      // IMU attitude noise when fused [rad]
  // "Vision only" as in the paper: the IMU drives the prediction, only the lines correct.
  bool fuse_imu_attitude = false;
  // Sinusoidal motion about (x_center, 0, 0, 0): amplitude and frequency per state.
  double x_center_m = -1.2;
  Eigen::Vector4d amplitude = Eigen::Vector4d(0.2, 0.2, 0.1, 0.1);      // [m, m, rad, rad]
  Eigen::Vector4d frequency_hz = Eigen::Vector4d(0.2, 0.25, 0.5, 0.4);  // [Hz]
  estimation::HorizontalEkfParams ekf;  // camera, pole, gate; noises are set from the above
};

// One run's time series, for plotting.
struct Fig6Trace {
  std::vector<double> t;
  std::vector<Eigen::Matrix<double, 6, 1>> truth, estimate, sigma;
};

struct Fig6Summary {
  int runs = 0;
  int steps_per_run = 0;
  std::array<double, 6> rms{};            // per state [m, m, m/s, m/s, rad, rad]
  std::array<double, 6> within_3sigma{};  // fraction of samples, per state
  double mean_nees = 0.0;                 // over runs and steps; expected 6
  double nees_band_low = 0.0;             // 95% band of the run-averaged NEES
  double nees_band_high = 0.0;
  double steps_nees_in_band = 0.0;            // fraction of steps whose run average is in band
  estimation::OutcomeCounters line_outcomes;  // over all runs
};

// Runs `runs` Monte-Carlo runs with seeds seed, seed+1, ...; fills `first_trace` (when
// not null) with run 0.
Fig6Summary runFig6(const Fig6Config& config, int runs, std::uint32_t seed, Fig6Trace* first_trace);

// State names with units, in state order, for tables and JSON.
const std::array<const char*, 6>& horizontalStateNames();

}  // namespace sim
}  // namespace pole_quad
