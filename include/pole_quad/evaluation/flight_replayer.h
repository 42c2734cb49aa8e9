// Deterministic replay of a recorded flight (DESIGN.md "Replay against Vicon"): the core
// tracker (on recorded images, when re-tracking) and the onboard estimation cycles
// (estimation::HorizontalEstimator, section IV-A; estimation::AltitudeEstimator, section IV-B;
// the same objects the nodelets run) fed the recorded sensor data in recorded order: one
// thread, no clock, so a replay is bit-identical run to run. Their delayed cores depend on the
// inputs' stamps only, so on recorded lines they reproduce the onboard delayed states. The bag side
// is src/tools/replay_flight.cpp.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <opencv2/core.hpp>

#include "pole_quad/estimation/altitude_estimator.h"
#include "pole_quad/estimation/horizontal_estimator.h"
#include "pole_quad/estimation/imu_sample.h"
#include "pole_quad/evaluation/replay_config.h"
#include "pole_quad/vision/pole_tracking_cycle.h"
#include "pole_quad/vision/track_result.h"

namespace pole_quad {
namespace evaluation {

// The tracker's output for one frame, as pole/lines carries it.
struct ReplayLines {
  double t = 0.0;  // image stamp [s]
  vision::TrackResult result;
};

struct ReplayHorizontal {
  double t = 0.0;  // image stamp of the cycle [s]
  estimation::HorizontalEkf::State x;
  estimation::HorizontalEkf::Covariance P;
  std::uint64_t updates = 0, rejections = 0;  // line updates, as FilterState counts them
  // NIS (2 dof) of this cycle's left and right edge updates; NaN where the edge was not
  // fused (missing, gated, a start from the lines). For innovationWhiteness().
  std::array<double, 2> line_nis = {std::nan(""), std::nan("")};
};

struct ReplayAltitude {
  double t = 0.0;  // IMU or sonar stamp [s]
  estimation::AltitudeKf::State x;
  estimation::AltitudeKf::Covariance P;
  std::uint64_t updates = 0, rejections = 0;  // sonar echoes
};

struct ReplayCounters {
  std::uint64_t images = 0, lines = 0, imu = 0, sonar = 0;
  std::uint64_t horizontal_published = 0, altitude_published = 0;
  std::uint64_t horizontal_inits = 0, horizontal_resets = 0, init_failures = 0;
  std::uint64_t cycles_without_imu = 0, sonar_without_imu = 0, altitude_resets = 0;
};

class FlightReplayer {
 public:
  // Throws std::invalid_argument when the tracker cannot be built (bad camera, no ViSP).
  explicit FlightReplayer(const ReplayParams& params);

  std::function<void(const ReplayLines&)> on_lines;
  std::function<void(const ReplayHorizontal&)> on_horizontal;
  std::function<void(const ReplayAltitude&)> on_altitude;
  // The delayed cores' states (estimation/horizontal_delayed, estimation/altitude_delayed):
  // what the onboard filters' delayed cores published, bit for bit, from the same inputs.
  std::function<void(const ReplayHorizontal&)> on_horizontal_delayed;
  std::function<void(const ReplayAltitude&)> on_altitude_delayed;

  // mikrokopter/imu, already converted to the paper's frames (ros_conventions.h).
  void imu(const estimation::ImuSample& s);
  // mikrokopter/sonar: raw range along body z [m].
  void sonar(double t, double raw_range_m);
  // camera/image_raw (CV_8UC1; anything else is counted by the tracker as a bad image):
  // re-tracks (vision::PoleTrackingCycle, with the replay's own latest horizontal estimate as
  // the filter's lines, as estimation/horizontal reaches the onboard tracker), then runs the
  // EKF cycle on the new lines.
  void image(double t, const cv::Mat& mono8);
  // pole/lines as recorded (no re-tracking): the EKF cycle on them.
  void lines(const estimation::LineMeasurement& z, bool have_lines);
  // The end of the recording: the inputs still waiting reach the delayed cores.
  void finish();
  // Join the recorded flight: continue from an onboard estimate (estimation/horizontal or
  // estimation/altitude as recorded) instead of from the replay's own start, so that the
  // replay can reproduce the onboard estimates from there on.
  void startHorizontalFrom(double t, const estimation::HorizontalEkf::State& x,
                           const estimation::HorizontalEkf::Covariance& P) {
    horizontal_.startFrom(t, x, P);
  }
  void startAltitudeFrom(double t, const estimation::AltitudeKf::State& x,
                         const estimation::AltitudeKf::Covariance& P) {
    altitude_.startFrom(t, x, P);
  }

  const ReplayCounters& counters() const { return counters_; }
  const estimation::HorizontalEkf& horizontal() const { return horizontal_.filter(); }
  const estimation::AltitudeKf& altitude() const { return altitude_.filter(); }
  const estimation::HorizontalEstimator& horizontalEstimator() const { return horizontal_; }
  const estimation::AltitudeEstimator& altitudeEstimator() const { return altitude_; }
  const vision::LineTracker& tracker() const { return tracking_->tracker(); }
  const vision::PoleTrackingCycle& trackingCycle() const { return *tracking_; }

 private:
  void horizontalCycle(const estimation::LineMeasurement& z, bool have_lines);
  void publishAltitude(const std::deque<estimation::AltitudeEstimator::Update>& updates);
  void publishDelayed();

  ReplayParams params_;
  std::unique_ptr<vision::PoleTrackingCycle> tracking_;
  estimation::HorizontalEstimator horizontal_;
  estimation::AltitudeEstimator altitude_;
  ReplayCounters counters_;
};

}  // namespace evaluation
}  // namespace pole_quad
