#include "pole_quad/sim/fig6_scenario.h"

#include <cmath>
#include <random>

#include "pole_quad/estimation/chi_square.h"
#include "pole_quad/estimation/horizontal_ekf.h"
#include "pole_quad/geometry/pole_projection.h"
#include "pole_quad/geometry/rotations.h"

namespace pole_quad {
namespace sim {

namespace {

using estimation::HorizontalEkf;
using Vec6 = Eigen::Matrix<double, 6, 1>;

// Truth: position, velocity, acceleration of x, y; angle and rate of roll, pitch.
struct Motion {
  Eigen::Vector4d value, rate, accel;  // (x, y, roll, pitch)
};

Motion motionAt(const Fig6Config& c, double t) {
  Motion m;
  for (int i = 0; i < 4; ++i) {
    const double w = 2.0 * M_PI * c.frequency_hz[i];
    m.value[i] = c.amplitude[i] * std::sin(w * t);
    m.rate[i] = c.amplitude[i] * w * std::cos(w * t);
    m.accel[i] = -c.amplitude[i] * w * w * std::sin(w * t);
  }
  m.value[0] += c.x_center_m;
  return m;
}

}  // namespace

const std::array<const char*, 6>& horizontalStateNames() {
  static const std::array<const char*, 6> names = {"x_m",    "y_m",      "vx_mps",
                                                   "vy_mps", "roll_rad", "pitch_rad"};
  return names;
}

Fig6Summary runFig6(const Fig6Config& c, int runs, std::uint32_t seed, Fig6Trace* first_trace) {
  Fig6Summary s;
  s.runs = runs;
  const double dt = 1.0 / c.rate_hz;
  const int steps = static_cast<int>(std::lround(c.duration_s * c.rate_hz));
  s.steps_per_run = steps;
  estimation::HorizontalEkfParams p = c.ekf;
  p.accel_noise_density = c.accel_noise_density;
  p.euler_rate_noise_density = c.euler_rate_noise_density;
  p.line_alpha_sigma_rad = c.alpha_sigma_rad;
  p.line_beta_sigma_px = c.beta_sigma_px;
  p.imu_attitude_sigma_rad = c.attitude_sigma_rad;
  p.use_tracker_covariance = false;
  // The simulated truth has no unmodelled random walk; keep the filter's at zero too so
  // the NEES measures the model, not a safety margin.
  p.position_random_walk = p.velocity_random_walk = p.attitude_random_walk = 0.0;
  p.fc_attitude_bias_sigma_rad = 0.0;  // its IMU attitude error is white, as in the paper

  std::array<double, 6> sq{}, inside{};
  std::vector<double> nees_sum(steps, 0.0);
  double nees_total = 0.0;
  const double sa = c.accel_noise_density / std::sqrt(dt);
  const double sr = c.euler_rate_noise_density / std::sqrt(dt);
  const double g = p.gravity_mps2;

  for (int run = 0; run < runs; ++run) {
    std::mt19937 rng(seed + static_cast<std::uint32_t>(run));
    std::normal_distribution<double> n01(0.0, 1.0);
    HorizontalEkf ekf(p);
    const Motion m0 = motionAt(c, 0.0);
    Vec6 truth0;
    truth0 << m0.value[0], m0.value[1], m0.rate[0], m0.rate[1], m0.value[2], m0.value[3];
    Vec6 sigma0;
    sigma0 << p.initial_position_sigma_m, p.initial_position_sigma_m, p.initial_velocity_sigma_mps,
        p.initial_velocity_sigma_mps, p.initial_attitude_sigma_rad, p.initial_attitude_sigma_rad;
    Vec6 x0 = truth0;
    for (int i = 0; i < 6; ++i) x0[i] += sigma0[i] * n01(rng);
    ekf.initializePhysical(0.0, x0, sigma0.cwiseAbs2().asDiagonal());

    for (int k = 1; k <= steps; ++k) {
      const double t_prev = (k - 1) * dt, t = k * dt;
      // The IMU sample of the interval start drives the prediction (zero-order hold).
      const Motion mp = motionAt(c, t_prev);
      const double roll_p = mp.value[2], pitch_p = mp.value[3];
      estimation::ImuSample imu;
      imu.stamp_s = t_prev;
      const Eigen::Matrix3d wrb = geometry::worldFromBody(roll_p, pitch_p, 0.0);
      const Eigen::Vector3d a(mp.accel[0], mp.accel[1], 0.0);
      imu.specific_force_mps2 = wrb.transpose() * (a - Eigen::Vector3d(0, 0, g));
      imu.body_rates_radps = geometry::bodyRatesFromEulerRates(
          roll_p, pitch_p, Eigen::Vector3d(mp.rate[2], mp.rate[3], 0.0));
      for (int i = 0; i < 3; ++i) {
        imu.specific_force_mps2[i] += sa * n01(rng);
        imu.body_rates_radps[i] += sr * n01(rng);
      }
      ekf.predict(t, imu);

      const Motion m = motionAt(c, t);
      Vec6 truth;
      truth << m.value[0], m.value[1], m.rate[0], m.rate[1], m.value[2], m.value[3];
      geometry::PoleView view;
      if (geometry::projectPoleEdges(p.camera, p.pole, truth[0], truth[1], truth[4], truth[5], 0.0,
                                     &view)) {
        estimation::LineMeasurement z;
        z.stamp_s = t;
        for (int i = 0; i < 2; ++i) {
          z.lines[i].alpha = view.lines[i].alpha + c.alpha_sigma_rad * n01(rng);
          z.lines[i].beta = view.lines[i].beta + c.beta_sigma_px * n01(rng);
        }
        ekf.updateLines(z, 0.0);
      }
      if (c.fuse_imu_attitude) {
        ekf.updateAttitude(t, truth[4] + c.attitude_sigma_rad * n01(rng),
                           truth[5] + c.attitude_sigma_rad * n01(rng));
      }

      const Vec6 e = ekf.state().head<6>() - truth;
      const HorizontalEkf::PhysicalCovariance P = ekf.covariance().topLeftCorner<6, 6>();
      const double nees = e.dot(P.ldlt().solve(e));
      nees_sum[k - 1] += nees;
      nees_total += nees;
      for (int i = 0; i < 6; ++i) {
        sq[i] += e[i] * e[i];
        if (std::abs(e[i]) <= 3.0 * std::sqrt(P(i, i))) inside[i] += 1.0;
      }
      if (run == 0 && first_trace != nullptr) {
        first_trace->t.push_back(t);
        first_trace->truth.push_back(truth);
        first_trace->estimate.push_back(ekf.state().head<6>());
        first_trace->sigma.push_back(P.diagonal().cwiseSqrt());
      }
    }
    s.line_outcomes.merge(ekf.lineCounters());
  }

  const double samples = static_cast<double>(runs) * steps;
  for (int i = 0; i < 6; ++i) {
    s.rms[i] = std::sqrt(sq[i] / samples);
    s.within_3sigma[i] = inside[i] / samples;
  }
  s.mean_nees = nees_total / samples;
  const int dof = 6 * runs;
  s.nees_band_low = estimation::chiSquareQuantile(0.025, dof) / runs;
  s.nees_band_high = estimation::chiSquareQuantile(0.975, dof) / runs;
  int in_band = 0;
  for (double v : nees_sum) {
    const double avg = v / runs;
    if (avg >= s.nees_band_low && avg <= s.nees_band_high) ++in_band;
  }
  s.steps_nees_in_band = static_cast<double>(in_band) / steps;
  return s;
}

}  // namespace sim
}  // namespace pole_quad
