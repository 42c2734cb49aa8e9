// Speed of the flight evaluation core: the deterministic replay with re-tracking (the target
// is >= 100x real time for a 60 s flight: 6000 frames, 4200 IMU samples, 1200 sonar echoes)
// and the Vicon alignment of a 60 s flight (offset search + transform + marker offset).
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "../test/unit/test_sway_trajectory.h"
#include "pole_quad/evaluation/flight_evaluation.h"
#include "pole_quad/evaluation/flight_replayer.h"
#include "pole_quad/geometry/frame_conventions.h"
#include "pole_quad/geometry/rotations.h"
#include "pole_quad/sim/closed_loop_sim.h"
#include "pole_quad/sim/pole_renderer.h"
#include "pole_quad/sim/sensor_models.h"

namespace ev = pole_quad::evaluation;
namespace sim = pole_quad::sim;
using sway_test::stateAt;

namespace {

// 60 s of recorded sensor data. Rendering 6000 frames would dominate the set-up: 2 s of
// frames (one period of the sway's 0.5 Hz term) are rendered and played 30 times.
struct Recording {
  std::vector<cv::Mat> frames;
  std::vector<pole_quad::estimation::ImuSample> imu;
  std::vector<std::pair<double, double>> sonar;
  Recording() {
    const sim::ClosedLoopConfig cfg;
    sim::SensorModels sensors(cfg.imu, cfg.sonar, cfg.plant.battery, cfg.plant.gravity_mps2, 11);
    sim::PoleRenderer renderer(cfg.camera, cfg.pole, cfg.render, 3);
    std::mt19937 rng(5);
    for (int k = 0; k < 200; ++k) {
      const sim::PlantState s = stateAt(k * 0.01);
      sim::RenderedFrame f;
      renderer.render(sim::PoleRenderer::cameraPoseFromVehicle(s.position_m.x(), s.position_m.y(),
                                                               s.position_m.z(), 0, 0, 0),
                      rng, &f);
      frames.push_back(f.image);
    }
    for (int k = 0; k < 4200; ++k) {
      pole_quad::estimation::ImuSample s = sensors.imu(stateAt(k / 70.0));
      s.stamp_s = k / 70.0;
      imu.push_back(s);
    }
    for (int k = 0; k < 1200; ++k) sonar.push_back({k / 20.0, sensors.sonarRaw(stateAt(k / 20.0))});
  }
};

const Recording& recording() {
  static const Recording r;
  return r;
}

void BM_ReplayRetrack60s(benchmark::State& state) {
  const Recording& r = recording();
  for (auto _ : state) {
    ev::FlightReplayer rep{ev::ReplayParams()};
    std::size_t ii = 0, si = 0;
    for (int k = 0; k < 6000; ++k) {
      const double t = k * 0.01;
      while (ii < r.imu.size() && r.imu[ii].stamp_s <= t) rep.imu(r.imu[ii++]);
      while (si < r.sonar.size() && r.sonar[si].first <= t) {
        rep.sonar(r.sonar[si].first, r.sonar[si].second);
        ++si;
      }
      rep.image(t, r.frames[k % r.frames.size()]);
    }
    benchmark::DoNotOptimize(rep.horizontal().state());
  }
  // Real-time factor: 60 s of flight per iteration.
  state.counters["realtime_x"] =
      benchmark::Counter(60.0 * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ReplayRetrack60s)->Unit(benchmark::kMillisecond);

void BM_ViconAlignment60s(benchmark::State& state) {
  // 60 s at 100 Hz of estimates and Vicon with a 17 ms latency, a yaw and a marker offset.
  ev::FlightLog log;
  std::mt19937 rng(1);
  std::normal_distribution<double> n(0.0, 0.01);
  const Eigen::Matrix3d S = pole_quad::geometry::paperToRep();
  const Eigen::Matrix3d R = S * Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  for (int k = 0; k < 6000; ++k) {
    const double t = k * 0.01;
    const Eigen::Vector3d p(-1.2 + 0.3 * std::sin(1.3 * t), 0.2 * std::sin(0.8 * t), -1.0);
    const double roll = 0.1 * std::sin(1.9 * t), pitch = 0.08 * std::sin(1.4 * t);
    ev::HorizontalSample h;
    h.t = t;
    h.x << p.x() + n(rng), p.y() + n(rng), 0, 0, roll, pitch;
    h.P = Eigen::Matrix<double, 6, 6>::Identity() * 1e-4;
    log.horizontal.push_back(h);
    ev::AltitudeSample a;
    a.t = t;
    a.x << p.z() + n(rng), 0;
    log.altitude.push_back(a);
    const Eigen::Matrix3d M =
        R.transpose() * pole_quad::geometry::worldFromBody(roll, pitch, 0) * S;
    ev::PoseSample v;
    v.t = t + 0.017;
    v.position_m = R.transpose() * p - M * Eigen::Vector3d(0.03, 0, 0.05);
    v.orientation = Eigen::Quaterniond(M);
    log.vicon.push_back(v);
  }
  log.end_time_s = 60.0;
  for (auto _ : state) {
    const ev::FlightEvaluation e = ev::evaluateFlight(log, ev::EvaluationParams());
    benchmark::DoNotOptimize(e.alignment.time_offset_s);
  }
}
BENCHMARK(BM_ViconAlignment60s)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
