#include "pole_quad/evaluation/flight_replayer.h"

namespace pole_quad {
namespace evaluation {

namespace est = pole_quad::estimation;

FlightReplayer::FlightReplayer(const ReplayParams& params)
    : params_(params), horizontal_(params.ekf, params.cycle), altitude_(params.altitude) {
  geometry::PoleParams pole;
  pole.diameter_m = params.pole_diameter_m;
  tracking_.reset(
      new vision::PoleTrackingCycle(params.vision, params.prediction, params.camera, pole));
  tracking_->setUsePrediction(params.use_prediction);
}

void FlightReplayer::imu(const est::ImuSample& s) {
  ++counters_.imu;
  horizontal_.addImu(s);
  publishAltitude(altitude_.addImu(s));
  publishDelayed();
}

void FlightReplayer::sonar(double t, double raw_range_m) {
  ++counters_.sonar;
  publishAltitude(altitude_.addSonar(t, raw_range_m));
  publishDelayed();
}

void FlightReplayer::finish() {
  horizontal_.flush();
  altitude_.flush();
  publishDelayed();
}

void FlightReplayer::publishDelayed() {
  for (const est::HorizontalEstimator::DelayedFrame& d : horizontal_.takeDelayed()) {
    if (!on_horizontal_delayed) continue;
    ReplayHorizontal h;
    h.t = d.stamp_s;
    h.x = d.x;
    h.P = d.P;
    h.updates = d.line_updates;
    h.rejections = d.line_rejections;
    on_horizontal_delayed(h);
  }
  const est::OutcomeCounters& sonar = altitude_.delayedFilter().sonarCounters();
  for (const est::AltitudeEstimator::Update& u : altitude_.takeDelayed()) {
    if (!on_altitude_delayed) continue;
    ReplayAltitude a;
    a.t = u.stamp_s;
    a.x = u.x;
    a.P = u.P;
    a.updates = sonar.count(est::Outcome::kAccepted);
    a.rejections = sonar.rejected();
    on_altitude_delayed(a);
  }
}

void FlightReplayer::image(double t, const cv::Mat& mono8) {
  ++counters_.images;
  ReplayLines out;
  out.t = t;
  out.result = tracking_->process(t, mono8).track;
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
  const est::HorizontalEstimator::FrameResult r = horizontal_.addFrame(z, have_lines);
  const est::HorizontalEstimator::Counters& n = horizontal_.counters();
  counters_.cycles_without_imu = n.frames_without_imu;
  counters_.horizontal_inits = n.initialisations;
  counters_.horizontal_resets = n.restarts_after_lost + n.restarts_after_gap;
  counters_.init_failures = n.init_failures;
  counters_.horizontal_published = n.published;
  publishDelayed();
  if (!r.publish()) return;
  const est::HorizontalEkf& ekf = horizontal_.filter();
  // What estimation/horizontal carries to the tracker: the estimate at this frame's stamp.
  tracking_->setEstimate(vision::PredictorEstimate::fromState(z.stamp_s, ekf.state().data()));
  if (!on_horizontal) return;
  ReplayHorizontal h;
  h.t = z.stamp_s;
  h.x = ekf.state();
  h.P = ekf.covariance();
  h.updates = ekf.lineCounters().count(est::Outcome::kAccepted);
  h.rejections = ekf.lineCounters().rejected();
  if (r.outcome == est::HorizontalEstimator::FrameOutcome::kStepped && !r.cycle.reinitialized) {
    for (int i = 0; i < 2; ++i)
      if (r.cycle.lines[i] == est::Outcome::kAccepted) h.line_nis[i] = ekf.lastLineNis()[i];
  }
  on_horizontal(h);
}

void FlightReplayer::publishAltitude(const std::deque<est::AltitudeEstimator::Update>& updates) {
  const est::AltitudeEstimator::Counters& n = altitude_.counters();
  counters_.sonar_without_imu = n.echoes_without_imu;
  counters_.altitude_resets = n.restarts_after_gap;
  counters_.altitude_published = n.published;
  if (!on_altitude) return;
  const est::AltitudeKf& kf = altitude_.filter();
  for (const est::AltitudeEstimator::Update& u : updates) {
    ReplayAltitude a;
    a.t = u.stamp_s;
    a.x = u.x;
    a.P = u.P;
    a.updates = kf.sonarCounters().count(est::Outcome::kAccepted);
    a.rejections = kf.sonarCounters().rejected();
    on_altitude(a);
  }
}

}  // namespace evaluation
}  // namespace pole_quad
