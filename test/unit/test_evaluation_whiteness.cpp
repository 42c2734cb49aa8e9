// Innovation whiteness from the NIS sequence: a white 2-dof sequence has mean 2 and its
// autocorrelation inside the 95 % band; a sequence from correlated innovations (AR(1), the
// filter fusing a wandering error as white) does not; NaN steps and bad arguments.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "pole_quad/evaluation/innovation_whiteness.h"

namespace ev = pole_quad::evaluation;

namespace {

// NIS of 2-D innovations, each component AR(1) with coefficient a and unit variance.
std::vector<double> nisSequence(int n, double a, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  const double s = std::sqrt(1.0 - a * a);
  double u = g(rng), v = g(rng);
  std::vector<double> out;
  for (int i = 0; i < n; ++i) {
    u = a * u + s * g(rng);
    v = a * v + s * g(rng);
    out.push_back(u * u + v * v);
  }
  return out;
}

}  // namespace

TEST(EvaluationWhiteness, WhiteSequenceIsInsideTheBand) {
  const ev::Whiteness w = ev::innovationWhiteness(nisSequence(20000, 0.0, 3), 2, 10);
  EXPECT_EQ(w.samples, 20000);
  EXPECT_NEAR(w.nis_mean, 2.0, 0.06);
  EXPECT_NEAR(w.within_band, 0.99, 0.003);
  EXPECT_NEAR(w.band, 1.96 / std::sqrt(20000.0), 1e-12);
  ASSERT_EQ(w.autocorrelation.size(), 10u);
  for (double r : w.autocorrelation) EXPECT_LT(std::abs(r), 0.03);
  EXPECT_LE(w.lags_outside, 2);
}

TEST(EvaluationWhiteness, CorrelatedInnovationsAreCaught) {
  // AR(1) with a = 0.9: the NIS (squares) correlate with a^(2k): 0.81 at lag 1.
  const ev::Whiteness w = ev::innovationWhiteness(nisSequence(20000, 0.9, 4), 2, 10);
  EXPECT_NEAR(w.nis_mean, 2.0, 0.3);  // the mean alone does not see it
  EXPECT_NEAR(w.autocorrelation[0], 0.81, 0.05);
  EXPECT_NEAR(w.autocorrelation[4], std::pow(0.9, 10), 0.07);
  EXPECT_EQ(w.lags_outside, 10);
}

TEST(EvaluationWhiteness, OverconfidentFilterShowsInTheMean) {
  std::vector<double> nis = nisSequence(5000, 0.0, 5);
  for (double& v : nis) v *= 4.0;  // the filter claims half the innovation's sigma
  const ev::Whiteness w = ev::innovationWhiteness(nis, 2, 3);
  EXPECT_NEAR(w.nis_mean, 8.0, 0.4);
  EXPECT_LT(w.within_band, 0.8);
}

TEST(EvaluationWhiteness, GapsAndBadArguments) {
  std::vector<double> nis = nisSequence(2000, 0.0, 6);
  for (std::size_t i = 0; i < nis.size(); i += 3) nis[i] = std::nan("");  // a third missing
  const ev::Whiteness w = ev::innovationWhiteness(nis, 2, 5);
  EXPECT_EQ(w.samples, 1333);
  for (double r : w.autocorrelation) EXPECT_LT(std::abs(r), 0.1);
  const ev::Whiteness none = ev::innovationWhiteness({std::nan(""), std::nan("")}, 2, 3);
  EXPECT_EQ(none.samples, 0);
  EXPECT_TRUE(std::isnan(none.nis_mean));
  EXPECT_TRUE(std::isnan(none.autocorrelation[0]));
  EXPECT_THROW(ev::innovationWhiteness(nis, 0, 5), std::invalid_argument);
  EXPECT_THROW(ev::innovationWhiteness(nis, 2, 0), std::invalid_argument);
  EXPECT_THROW(ev::innovationWhiteness(nis, 2, 5, 1.0), std::invalid_argument);
}
