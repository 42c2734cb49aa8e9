// Speed of the estimators (issue target: EKF predict + full update <= 3 us here; the paper
// took 6 us for the line model plus 30 us for its Jacobian on a 1.9 GHz Celeron).
#include <benchmark/benchmark.h>

#include "pole_quad/estimation/altitude_kf.h"
#include "pole_quad/estimation/horizontal_ekf.h"
#include "pole_quad/estimation/horizontal_estimator.h"
#include "pole_quad/geometry/pole_projection.h"

using namespace pole_quad;
using estimation::HorizontalEkf;

namespace {

HorizontalEkf filter() {
  HorizontalEkf ekf;
  HorizontalEkf::State x0;
  x0 << -1.2, 0.02, 0, 0, 0.01, -0.01, 0, 0;
  ekf.initialize(0.0, x0, HorizontalEkf::Covariance::Identity() * 1e-4);
  return ekf;
}

estimation::ImuSample imu(double t) {
  estimation::ImuSample s;
  s.stamp_s = t;
  s.specific_force_mps2 = Eigen::Vector3d(0.1, -0.05, -9.8);
  s.body_rates_radps = Eigen::Vector3d(0.01, 0.02, 0.0);
  return s;
}

estimation::LineMeasurement lines(double t) {
  geometry::PoleView view;
  geometry::projectPoleEdges(geometry::CameraIntrinsics(), geometry::PoleParams(), -1.2, 0.0, 0.0,
                             0.0, 0.0, &view);
  estimation::LineMeasurement z;
  z.stamp_s = t;
  z.lines = view.lines;
  return z;
}

void BM_EkfPredict(benchmark::State& state) {
  HorizontalEkf ekf = filter();
  double t = 0.0;
  for (auto _ : state) {
    t += 0.01;
    benchmark::DoNotOptimize(ekf.predict(t, imu(t - 0.01)));
  }
}
BENCHMARK(BM_EkfPredict);

void BM_EkfUpdateTwoLinesAndAttitude(benchmark::State& state) {
  HorizontalEkf ekf = filter();
  const HorizontalEkf::State x0 = ekf.state();
  const HorizontalEkf::Covariance P0 = ekf.covariance();
  const estimation::LineMeasurement z = lines(0.0);
  for (auto _ : state) {
    ekf.initialize(0.0, x0, P0);  // the same linearisation point every iteration
    benchmark::DoNotOptimize(ekf.updateLines(z, 0.0));
    benchmark::DoNotOptimize(ekf.updateAttitude(0.0, 0.0, 0.0));
  }
}
BENCHMARK(BM_EkfUpdateTwoLinesAndAttitude);

void BM_EkfFullCycle(benchmark::State& state) {
  HorizontalEkf ekf = filter();
  double t = 0.0;
  for (auto _ : state) {
    t += 0.01;
    const estimation::LineMeasurement z = lines(t);
    benchmark::DoNotOptimize(ekf.step(t, imu(t - 0.01), &z));
  }
}
BENCHMARK(BM_EkfFullCycle);

// One camera frame of the onboard cycle: HorizontalEstimator::addFrame and the 61 Hz IMU
// samples that arrived since, 16.5 ms after their stamps as from the FlightCtrl, so that each
// arrives after one or two frames stamped later (as on hover_100hz.bag). Arg 1: the output
// predictor re-run from the delayed core at every frame (the old path, kept for the tests).
void BM_HorizontalEstimatorFrame(benchmark::State& state) {
  estimation::HorizontalCycleParams cycle;
  cycle.imu_delay_s = 0.0;
  estimation::HorizontalEstimator h(estimation::HorizontalEkfParams(), cycle);
  h.setRerunOutputEveryFrame(state.range(0) == 1);
  const double imu_period_s = 1.0 / 61, latency_s = 0.0165;
  int next_imu = 0;
  double t = 0.0;
  for (auto _ : state) {
    t += 0.01;
    for (; next_imu * imu_period_s + latency_s <= t; ++next_imu)
      h.addImu(imu(next_imu * imu_period_s));
    benchmark::DoNotOptimize(h.addFrame(lines(t), true));
  }
  state.counters["copies"] = benchmark::Counter(static_cast<double>(h.outputCopies()));
}
BENCHMARK(BM_HorizontalEstimatorFrame)->Arg(0)->Arg(1);

void BM_LineModelAndJacobian(benchmark::State& state) {
  geometry::PoleView view;
  const geometry::CameraIntrinsics cam;
  const geometry::PoleParams pole;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        geometry::projectPoleEdges(cam, pole, -1.2, 0.01, 0.02, -0.01, 0.0, &view));
  }
}
BENCHMARK(BM_LineModelAndJacobian);

void BM_AltitudeKfStep(benchmark::State& state) {
  estimation::AltitudeKf kf;
  kf.initializeFromSonar(0.0, 0.6, 0.0, 0.0);
  double t = 0.0;
  for (auto _ : state) {
    t += 1.0 / 70;
    benchmark::DoNotOptimize(kf.predict(t, imu(t), 0.01, -0.01));
    benchmark::DoNotOptimize(kf.updateSonar(t, 0.6, 0.01, -0.01));
  }
}
BENCHMARK(BM_AltitudeKfStep);

}  // namespace

BENCHMARK_MAIN();
