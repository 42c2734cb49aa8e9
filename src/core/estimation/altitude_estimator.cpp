#include "pole_quad/estimation/altitude_estimator.h"

#include "pole_quad/estimation/time_policy.h"

namespace pole_quad {
namespace estimation {

AltitudeEstimator::AltitudeEstimator(const AltitudeKfParams& params)
    : params_(params), horizon_(params.horizon_s) {
  delayed_.kf = AltitudeKf(params);
  output_ = delayed_;
}

void AltitudeEstimator::setParams(const AltitudeKfParams& params) {
  params_ = params;
  params_pending_ = true;
  output_carried_ = false;
}

void AltitudeEstimator::applyPendingParams() {
  if (!params_pending_) return;
  delayed_.kf.setParams(params_);
  output_.kf.setParams(params_);
  horizon_.setHorizon(params_.horizon_s);
  params_pending_ = false;
}

bool AltitudeEstimator::process(Core* c, const Horizon::Entry& e, bool* init) const {
  *init = false;
  if (!e.value.echo) {
    const ImuSample& s = e.value.imu;
    c->imu = s;
    c->have_imu = true;
    if (!c->kf.initialized()) return false;
    const Outcome o = c->kf.predict(s.stamp_s, s, s.attitude_rad.x(), s.attitude_rad.y());
    if (o == Outcome::kOutOfRange) {
      // A gap too long to integrate over: restart from the next echo.
      c->kf.reset();
      ++c->counters.restarts_after_gap;
      return false;
    }
    return o == Outcome::kAccepted;
  }
  if (!c->have_imu) {
    ++c->counters.echoes_without_imu;  // the tilt correction needs the attitude
    return false;
  }
  // The tilt of the last sample at or before the echo.
  const double roll = c->imu.attitude_rad.x(), pitch = c->imu.attitude_rad.y();
  if (!c->kf.initialized()) {
    if (!c->kf.initializeFromSonar(e.stamp_s, e.value.raw_range_m, roll, pitch)) return false;
    ++c->counters.initialisations;
    *init = true;
    return true;
  }
  return c->kf.updateSonar(e.stamp_s, e.value.raw_range_m, roll, pitch) == Outcome::kAccepted;
}

AltitudeEstimator::Update AltitudeEstimator::snapshot(const Core& c, double stamp_s, bool init) {
  Update u;
  u.stamp_s = stamp_s;
  u.initialized = init;
  u.x = c.kf.state();
  u.P = c.kf.covariance();
  return u;
}

void AltitudeEstimator::syncCounters() {
  const Counters& o = output_.counters;
  counters_.echoes_without_imu = o.echoes_without_imu;
  counters_.initialisations = o.initialisations;
  counters_.restarts_after_gap = o.restarts_after_gap;
}

bool AltitudeEstimator::deliverDelayed(const Horizon::Entry& e) {
  // An input the output has not run: the delayed core is no longer behind the output.
  if (Horizon::after(Horizon::keyOf(e), output_key_)) output_carried_ = false;
  joinIfDue(e.stamp_s);
  if (e.value.echo && latest_imu_.stamp_s < e.stamp_s - kSameTimeS) {
    // No sample at or after it has come in a whole horizon: the IMU stopped.
    ++counters_.echoes_dropped;
    return false;
  }
  bool init = false;
  if (!process(&delayed_, e, &init)) return false;
  delayed_updates_.push_back(snapshot(delayed_, e.stamp_s, init));
  return true;
}

std::deque<AltitudeEstimator::Update> AltitudeEstimator::afterInput(std::uint64_t seq) {
  bool this_moved = false;
  horizon_.release([&](const Horizon::Entry& e) {
    const bool moved = deliverDelayed(e);
    if (e.seq == seq) this_moved = moved;
  });
  // The output predictor. An echo newer than every sample received waits for the sample of its
  // stamp (it would be corrected with an older tilt, predicted over with an older input), and
  // so does everything after it. Usually the copy made at the last input, taken through the
  // new ones, is the same copy.
  const bool carry = output_carried_ && !rerun_output_;
  if (!carry) {
    ++output_copies_;
    output_ = delayed_;
    if (join_pending_) output_.kf.initialize(join_t_, join_x_, join_P_);
  }
  bool ran_any = carry;
  std::deque<Update> out;
  bool reported_this = false;
  for (const Horizon::Entry& e : horizon_.pending()) {
    if (e.value.echo && latest_imu_.stamp_s < e.stamp_s - kSameTimeS) break;
    if (carry && !Horizon::after(Horizon::keyOf(e), output_key_)) continue;  // ran already
    output_key_ = Horizon::keyOf(e);
    ran_any = true;
    bool init = false;
    const bool moved = process(&output_, e, &init);
    if (e.seq == seq) this_moved = moved;
    const bool is_new =
        !have_frontier_ || e.stamp_s > frontier_s_ ||
        (e.stamp_s == frontier_s_ &&
         (e.stream > frontier_stream_ || (e.stream == frontier_stream_ && e.seq > frontier_seq_)));
    if (!is_new) continue;
    have_frontier_ = true;
    frontier_s_ = e.stamp_s;
    frontier_stream_ = e.stream;
    frontier_seq_ = e.seq;
    if (e.seq == seq) reported_this = true;
    if (moved) out.push_back(snapshot(output_, e.stamp_s, init));
  }
  if (!reported_this && this_moved && out.empty()) {
    // A late input (stamped before the newest already reported) moved the estimate: report it
    // now, at the output's time.
    out.push_back(snapshot(output_, output_.kf.time(), false));
  }
  // While a join is pending the output starts from the given estimate, not the delayed core's:
  // a copy at every input until the join and once after it.
  output_carried_ = ran_any && !join_pending_;
  counters_.published += out.size();
  syncCounters();
  return out;
}

// An input entered the horizon: one stamped before what the output ran is not in it.
void AltitudeEstimator::admitted(double stamp_s, int stream, std::uint64_t seq) {
  if (Horizon::after(output_key_, {stamp_s, stream, seq})) output_carried_ = false;
}

// After a push: the horizon counts its restarts, and clock_steps is how many were handled here.
void AltitudeEstimator::restartIfClockStepped() {
  if (horizon_.clockSteps() == counters_.clock_steps) return;
  // The filter, the last sample and the output's frontier are of the old time line.
  counters_.clock_steps = horizon_.clockSteps();
  for (Core* c : {&delayed_, &output_}) {
    c->kf.reset();
    c->have_imu = false;
  }
  have_imu_ = false;
  have_frontier_ = false;
  join_pending_ = false;
  output_carried_ = false;
}

std::deque<AltitudeEstimator::Update> AltitudeEstimator::addImu(const ImuSample& s) {
  ++counters_.imu_samples;
  applyPendingParams();
  Input in;
  in.imu = s;
  std::uint64_t seq = 0;
  const Horizon::Admission a = horizon_.push(s.stamp_s, kImuStream, in, &seq);
  restartIfClockStepped();
  if (!have_imu_ || s.stamp_s > latest_imu_.stamp_s) latest_imu_ = s;
  have_imu_ = true;
  if (a == Horizon::Admission::kTooLate) ++counters_.too_late;
  if (a == Horizon::Admission::kNonFinite) ++counters_.non_finite_stamps;
  if (a != Horizon::Admission::kPending) return {};
  admitted(s.stamp_s, kImuStream, seq);
  return afterInput(seq);
}

std::deque<AltitudeEstimator::Update> AltitudeEstimator::addSonar(double stamp_s,
                                                                  double raw_range_m) {
  ++counters_.echoes;
  applyPendingParams();
  if (have_imu_ && stamp_s > latest_imu_.stamp_s + kSameTimeS) ++counters_.echoes_held;
  Input in;
  in.echo = true;
  in.raw_range_m = raw_range_m;
  std::uint64_t seq = 0;
  const Horizon::Admission a = horizon_.push(stamp_s, kSonarStream, in, &seq);
  restartIfClockStepped();
  if (a == Horizon::Admission::kTooLate) ++counters_.too_late;
  if (a == Horizon::Admission::kNonFinite) ++counters_.non_finite_stamps;
  if (a != Horizon::Admission::kPending) return {};
  admitted(stamp_s, kSonarStream, seq);
  return afterInput(seq);
}

void AltitudeEstimator::flush() {
  horizon_.releaseAll([this](const Horizon::Entry& e) { deliverDelayed(e); });
}

std::deque<AltitudeEstimator::Update> AltitudeEstimator::takeDelayed() {
  std::deque<Update> out;
  out.swap(delayed_updates_);
  return out;
}

void AltitudeEstimator::startFrom(double t, const AltitudeKf::State& x,
                                  const AltitudeKf::Covariance& P) {
  applyPendingParams();
  join_pending_ = true;
  output_carried_ = false;
  join_t_ = t;
  join_x_ = x;
  join_P_ = P;
}

void AltitudeEstimator::joinIfDue(double next_stamp_s) {
  if (!join_pending_ || next_stamp_s <= join_t_) return;
  join_pending_ = false;
  delayed_.kf.initialize(join_t_, join_x_, join_P_);
}

}  // namespace estimation
}  // namespace pole_quad
