#include "pole_quad/evaluation/flight_replayer.h"

namespace pole_quad {
namespace evaluation {

namespace est = pole_quad::estimation;

FlightReplayer::FlightReplayer(const ReplayParams& params)
    : params_(params),
      tracker_(new vision::LineTracker(params.vision, params.camera, params.pole_diameter_m)),
      ekf_(params.ekf),
      kf_(params.altitude) {}

void FlightReplayer::imu(const est::ImuSample& in) {
  ++counters_.imu;
  // The horizontal EKF nodelet keeps the latest sample for its next cycle.
  est::ImuSample s = in;
  if (!params_.use_imu_yaw) s.attitude_rad.z() = 0.0;
  latest_imu_h_ = s;
  latest_imu_a_ = in;
  have_imu_ = true;
  // The altitude KF nodelet predicts at every sample once started.
  if (!kf_.initialized()) return;
  const est::Outcome o = kf_.predict(in.stamp_s, in, in.attitude_rad.x(), in.attitude_rad.y());
  if (o == est::Outcome::kOutOfRange) {
    kf_.reset();
    ++counters_.altitude_resets;
    return;
  }
  if (o == est::Outcome::kAccepted) publishAltitude(in.stamp_s);
}

void FlightReplayer::sonar(double t, double raw_range_m) {
  ++counters_.sonar;
  if (!have_imu_) {
    ++counters_.sonar_without_imu;
    return;
  }
  const double roll = latest_imu_a_.attitude_rad.x(), pitch = latest_imu_a_.attitude_rad.y();
  if (!kf_.initialized()) {
    if (kf_.initializeFromSonar(t, raw_range_m, roll, pitch)) publishAltitude(t);
    return;
  }
  if (kf_.updateSonar(t, raw_range_m, roll, pitch) == est::Outcome::kAccepted) publishAltitude(t);
}

void FlightReplayer::image(double t, const cv::Mat& mono8) {
  ++counters_.images;
  ReplayLines out;
  out.t = t;
  out.result = tracker_->update(mono8);
  if (on_lines) on_lines(out);
  est::LineMeasurement z;
  z.stamp_s = t;
  for (int i = 0; i < 2; ++i) {
    z.lines[i] = out.result.lines[i].line;
    z.covariance[i] = out.result.lines[i].covariance;
  }
  horizontalCycle(z, out.result.valid());
}

void FlightReplayer::lines(const est::LineMeasurement& z, bool have_lines) {
  horizontalCycle(z, have_lines);
}

void FlightReplayer::horizontalCycle(const est::LineMeasurement& z, bool have_lines) {
  ++counters_.lines;
  if (!have_imu_) {
    ++counters_.cycles_without_imu;
    return;
  }
  const double t = z.stamp_s;
  if (have_lines) last_lines_t_ = t;
  if (ekf_.initialized() && !have_lines && t - last_lines_t_ > params_.reinit_after_lost_s) {
    ekf_.reset();
    ++counters_.horizontal_resets;
  }
  if (!ekf_.initialized()) {
    if (!have_lines) return;
    if (!ekf_.initializeFromLines(z, latest_imu_h_)) {
      ++counters_.init_failures;
      return;
    }
    ++counters_.horizontal_inits;
  } else {
    const est::HorizontalEkf::CycleResult r =
        ekf_.step(t, latest_imu_h_, have_lines ? &z : nullptr, params_.fuse_imu_attitude);
    if (r.predict == est::Outcome::kOutOfRange) {
      ekf_.reset();
      ++counters_.horizontal_resets;
      return;
    }
    if (r.predict != est::Outcome::kAccepted) return;
  }
  ++counters_.horizontal_published;
  if (!on_horizontal) return;
  ReplayHorizontal h;
  h.t = t;
  h.x = ekf_.state();
  h.P = ekf_.covariance();
  h.updates = ekf_.lineCounters().count(est::Outcome::kAccepted);
  h.rejections = ekf_.lineCounters().rejected();
  on_horizontal(h);
}

void FlightReplayer::publishAltitude(double t) {
  ++counters_.altitude_published;
  if (!on_altitude) return;
  ReplayAltitude a;
  a.t = t;
  a.x = kf_.state();
  a.P = kf_.covariance();
  a.updates = kf_.sonarCounters().count(est::Outcome::kAccepted);
  a.rejections = kf_.sonarCounters().rejected();
  on_altitude(a);
}

}  // namespace evaluation
}  // namespace pole_quad
