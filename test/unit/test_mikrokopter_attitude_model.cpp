// Eq. 23 attitude model: the continuous equivalent stepped at other sample times reproduces
// eq. 23's own difference equation at multiples of 0.0135 s, and the step response has the
// figures DESIGN.md states for eq. 23 as printed (rise 0.20 s, not the text's 0.461 s).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "pole_quad/sim/attitude_model.h"

using pole_quad::sim::AttitudeModel;
using pole_quad::sim::AttitudeModelParams;

namespace {
// y[k] = 1.784 y[k-1] - 0.804 y[k-2] + 8.75e-5 u[k-1], u a step of height u0 at k = 0.
std::vector<double> differenceEquation(double u0, int n) {
  std::vector<double> y(n, 0.0);
  for (int k = 1; k < n; ++k) {
    y[k] = 1.784 * y[k - 1] - (k >= 2 ? 0.804 * y[k - 2] : 0.0) + 8.75e-5 * u0;
  }
  return y;
}
constexpr double kTs = 0.0135;
}  // namespace

TEST(MikroKopterAttitudeModel, ContinuousPolesFromTheDiscreteOnes) {
  AttitudeModel m;
  const Eigen::Vector2cd s = m.continuousA().eigenvalues();
  // z = 0.892 +- 0.0913j -> s = log(z) / Ts.
  const std::complex<double> z(0.892, std::sqrt(4 * 0.804 - 1.784 * 1.784) / 2.0);
  const std::complex<double> expected = std::log(z) / kTs;
  EXPECT_NEAR(s(0).real(), expected.real(), 1e-9);
  EXPECT_NEAR(std::abs(s(0).imag()), std::abs(expected.imag()), 1e-9);
  EXPECT_NEAR(m.dcGain(), 8.75e-5 / 0.02, 1e-15);
}

TEST(MikroKopterAttitudeModel, ResampledStepMatchesEq23AtMultiplesOfTs) {
  const double u0 = 300.0;  // stick units
  const int n = 150;        // 2 s
  const std::vector<double> ref = differenceEquation(u0, n);
  const double tol = 1e-9 * 8.75e-5 / 0.02 * u0;
  for (int sub : {1, 3, 10, 27}) {
    AttitudeModel m;
    for (int k = 1; k < n; ++k) {
      double y = 0.0;
      for (int i = 0; i < sub; ++i) y = m.step(kTs / sub, u0).angle_rad;
      ASSERT_NEAR(y, ref[k], tol) << "substeps " << sub << " k " << k;
    }
  }
  // Irregular steps that add up to Ts.
  AttitudeModel m;
  for (int k = 1; k < n; ++k) {
    m.step(0.004, u0);
    m.step(0.0055, u0);
    const double y = m.step(kTs - 0.004 - 0.0055, u0).angle_rad;
    ASSERT_NEAR(y, ref[k], tol) << "irregular, k " << k;
  }
}

TEST(MikroKopterAttitudeModel, StepResponseFiguresOfEq23AsPrinted) {
  AttitudeModel m;
  const double dt = 1e-4;
  const double yf = m.dcGain();
  double t10 = -1, t90 = -1, t_reach = -1, t_settle = 0, peak = 0;
  for (int i = 1; i <= 30000; ++i) {
    const double t = i * dt;
    const double y = m.step(dt, 1.0).angle_rad;
    if (t10 < 0 && y >= 0.1 * yf) t10 = t;
    if (t90 < 0 && y >= 0.9 * yf) t90 = t;
    if (t_reach < 0 && y >= yf) t_reach = t;
    if (std::abs(y - yf) > 0.02 * yf) t_settle = t;
    peak = std::max(peak, y);
  }
  EXPECT_NEAR(m.output().angle_rad, yf, 1e-9);
  EXPECT_NEAR(t90 - t10, 0.20, 0.01);  // the text's 0.461 s does not hold for eq. 23 as printed
  EXPECT_NEAR(t_reach, 0.31, 0.015);
  EXPECT_NEAR(t_settle, 0.53, 0.02);
  EXPECT_NEAR(peak / yf - 1.0, 0.035, 0.003);  // overshoot
}

TEST(MikroKopterAttitudeModel, RateIsTheDerivativeOfTheAngle) {
  AttitudeModel m;
  const double dt = 1e-4;
  double max_err = 0.0, max_rate = 0.0;
  for (int i = 0; i < 5000; ++i) {
    const double u = i < 2500 ? 200.0 : -100.0;  // input switch at 0.25 s
    const auto before = m.output();
    const auto after = m.step(dt, u);
    const double fd = (after.angle_rad - before.angle_rad) / dt;
    // Mean rate over the step: trapezoid of the two ends, except where the input switched
    // (the rate before the step was reported for the old input).
    const double mid = 0.5 * (after.rate_radps + before.rate_radps);
    if (i != 2500 && i != 0) max_err = std::max(max_err, std::abs(fd - mid));
    max_rate = std::max(max_rate, std::abs(after.rate_radps));
  }
  EXPECT_GT(max_rate, 0.5);
  EXPECT_LT(max_err, 1e-3 * max_rate);
}

TEST(MikroKopterAttitudeModel, ResetHoldsAnAngleAtEquilibrium) {
  AttitudeModel m;
  m.reset(0.1);
  EXPECT_NEAR(m.output().angle_rad, 0.1, 1e-12);
  EXPECT_NEAR(m.output().rate_radps, 0.0, 1e-12);
  const auto o = m.step(2.0, 0.1 / m.dcGain());
  EXPECT_NEAR(o.angle_rad, 0.1, 1e-9);
  m.reset();
  EXPECT_NEAR(m.output().angle_rad, 0.0, 1e-15);
}

TEST(MikroKopterAttitudeModel, BadInputsLeaveTheStateUnchanged) {
  AttitudeModel m;
  m.step(0.1, 100.0);
  const double y = m.output().angle_rad;
  EXPECT_EQ(m.step(0.0, 100.0).angle_rad, y);    // dt = 0
  EXPECT_EQ(m.step(-0.01, 100.0).angle_rad, y);  // negative dt
  EXPECT_EQ(m.step(0.01, std::numeric_limits<double>::quiet_NaN()).angle_rad, y);
  EXPECT_EQ(m.step(std::numeric_limits<double>::infinity(), 1.0).angle_rad, y);
  EXPECT_TRUE(std::isfinite(m.output().rate_radps));
}

TEST(MikroKopterAttitudeModel, ModelsWithoutARealContinuousEquivalentAreRefused) {
  AttitudeModelParams p;
  p.a1 = -1.5;
  p.a2 = 0.5;  // poles 1 and 0.5
  EXPECT_THROW(AttitudeModel{p}, std::invalid_argument);
  p = AttitudeModelParams();
  p.sample_s = 0.0;
  EXPECT_THROW(AttitudeModel{p}, std::invalid_argument);
  p = AttitudeModelParams();
  p.a1 = 1.0;
  p.a2 = 0.21;  // poles -0.3 and -0.7
  EXPECT_THROW(AttitudeModel{p}, std::invalid_argument);
}
