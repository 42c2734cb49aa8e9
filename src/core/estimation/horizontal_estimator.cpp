#include "pole_quad/estimation/horizontal_estimator.h"

#include <array>

#include "pole_quad/util/enum_name.h"

namespace pole_quad {
namespace estimation {

HorizontalEstimator::HorizontalEstimator(const HorizontalEkfParams& ekf,
                                         const HorizontalCycleParams& cycle)
    : ekf_params_(ekf), cycle_params_(cycle), horizon_(cycle.horizon_s) {
  delayed_.ekf = HorizontalEkf(ekf);
  output_ = delayed_;
}

void HorizontalEstimator::setParams(const HorizontalEkfParams& ekf,
                                    const HorizontalCycleParams& cycle) {
  ekf_params_ = ekf;
  cycle_params_ = cycle;
  params_pending_ = true;
  output_carried_ = false;  // what the output ran was run with the old parameters
}

void HorizontalEstimator::applyPendingParams() {
  if (!params_pending_) return;
  delayed_.ekf.setParams(ekf_params_);
  output_.ekf.setParams(ekf_params_);
  horizon_.setHorizon(cycle_params_.horizon_s);
  params_pending_ = false;
}

void HorizontalEstimator::processImu(Core* c, const ImuSample& s) const {
  if (c->ekf.initialized()) {
    // Predict to the sample's own stamp and fuse its attitude there, once.
    const HorizontalEkf::CycleResult r =
        c->ekf.step(s.stamp_s, s, nullptr, cycle_params_.fuse_imu_attitude);
    if (r.predict == Outcome::kOutOfRange) {
      c->ekf.reset();
      ++c->counters.restarts_after_gap;
      c->gap_restart = true;
    } else if (r.attitude != Outcome::kNotInitialized) {
      c->attitude = r.attitude;
    }
  }
  c->imu = s;
  c->have_imu = true;
}

HorizontalEstimator::FrameResult HorizontalEstimator::processFrame(Core* c,
                                                                   const LineMeasurement& z,
                                                                   bool have_lines) const {
  FrameResult r;
  if (!c->have_imu) {
    ++c->counters.frames_without_imu;
    r.outcome = FrameOutcome::kNoImu;
    return r;
  }
  const double t = z.stamp_s;
  if (have_lines) {
    c->last_lines_s = t;
    c->have_lines_stamp = true;
  }
  if (c->gap_restart) {
    // The sample before this frame found the gap and reset the filter: restart from the next
    // lines, as when the frame itself finds it.
    c->gap_restart = false;
    r.outcome = FrameOutcome::kGapRestart;
    return r;
  }
  if (c->ekf.initialized() && !have_lines && c->have_lines_stamp &&
      t - c->last_lines_s > cycle_params_.reinit_after_lost_s) {
    // Coasting on the IMU alone drifts without bound: start again from the next lines.
    c->ekf.reset();
    ++c->counters.restarts_after_lost;
    r.restarted_after_lost = true;
    r.lost_for_s = t - c->last_lines_s;
  }
  if (!c->ekf.initialized()) {
    if (!have_lines) {
      r.outcome = FrameOutcome::kWaitingForLines;
      return r;
    }
    if (!c->ekf.initializeFromLines(z, c->imu)) {
      ++c->counters.init_failures;
      r.outcome = FrameOutcome::kInitFailed;
      return r;
    }
    ++c->counters.initialisations;
    ++c->counters.published;
    c->attitude = Outcome::kNotInitialized;
    r.outcome = FrameOutcome::kInitialized;
    return r;
  }
  // The previous sample in stamp order carries the state to the frame; its attitude was fused
  // at its own stamp.
  r.cycle = c->ekf.step(t, c->imu, have_lines ? &z : nullptr, false);
  r.cycle.attitude = c->attitude;
  c->attitude = Outcome::kNotInitialized;
  if (r.cycle.predict == Outcome::kOutOfRange) {
    c->ekf.reset();
    ++c->counters.restarts_after_gap;
    r.outcome = FrameOutcome::kGapRestart;
    return r;
  }
  if (r.cycle.predict != Outcome::kAccepted) {
    r.outcome = FrameOutcome::kRefused;
    return r;
  }
  ++c->counters.published;
  r.outcome = FrameOutcome::kStepped;
  return r;
}

HorizontalEstimator::FrameResult HorizontalEstimator::deliverDelayed(const Horizon::Entry& e) {
  // An input the output has not run: the delayed core is no longer behind the output.
  const Horizon::Key k = Horizon::keyOf(e);
  if (Horizon::after(k, output_key_)) output_carried_ = false;
  // Nor behind the output's states up to k: the inputs after them that it fuses are no longer
  // waiting to be run again (once it fuses a missed input, no state before that one is left).
  while (!output_trail_.empty() && !Horizon::after(output_trail_.front().key, k)) {
    output_trail_.pop_front();
  }
  joinIfDue(e.stamp_s);
  if (!e.value.frame) {
    processImu(&delayed_, e.value.imu);
    return FrameResult();
  }
  DelayedFrame d;
  d.stamp_s = e.stamp_s;
  d.result = processFrame(&delayed_, e.value.z, e.value.have_lines);
  if (!d.result.publish()) return d.result;
  d.x = delayed_.ekf.state();
  d.P = delayed_.ekf.covariance();
  d.line_updates = delayed_.ekf.lineCounters().count(Outcome::kAccepted);
  d.line_rejections = delayed_.ekf.lineCounters().rejected();
  delayed_frames_.push_back(d);
  return d.result;
}

void HorizontalEstimator::releaseToDelayed() {
  horizon_.release([this](const Horizon::Entry& e) { deliverDelayed(e); });
}

void HorizontalEstimator::flush() {
  horizon_.releaseAll([this](const Horizon::Entry& e) { deliverDelayed(e); });
}

std::deque<HorizontalEstimator::DelayedFrame> HorizontalEstimator::takeDelayed() {
  std::deque<DelayedFrame> out;
  out.swap(delayed_frames_);
  return out;
}

void HorizontalEstimator::syncCounters() {
  const Counters& o = output_.counters;
  counters_.frames_without_imu = o.frames_without_imu;
  counters_.frames_with_recent_imu = o.frames_with_recent_imu;
  counters_.initialisations = o.initialisations;
  counters_.init_failures = o.init_failures;
  counters_.restarts_after_lost = o.restarts_after_lost;
  counters_.restarts_after_gap = o.restarts_after_gap;
  counters_.published = o.published;
}

void HorizontalEstimator::addImu(const ImuSample& s) {
  ++counters_.imu_samples;
  applyPendingParams();
  ImuSample ruled = s;
  // The filter does not estimate yaw; the line update takes the IMU's only on request (the
  // paper holds the heading facing the pole, and a magnetometer yaw near a steel pole is poor).
  if (!cycle_params_.use_imu_yaw) ruled.attitude_rad.z() = 0.0;
  latest_imu_ = ruled;
  have_imu_ = true;
  Input in;
  in.imu = ruled;
  std::uint64_t seq = 0;
  const Horizon::Admission a = horizon_.push(s.stamp_s, kImuStream, in, &seq);
  restartIfClockStepped();
  if (a == Horizon::Admission::kPending) admitted(s.stamp_s, kImuStream, seq);
  if (a == Horizon::Admission::kTooLate) ++counters_.imu_too_late;
  if (a == Horizon::Admission::kNonFinite) ++counters_.non_finite_stamps;
  releaseToDelayed();
}

HorizontalEstimator::FrameResult HorizontalEstimator::addFrame(const LineMeasurement& z,
                                                               bool have_lines) {
  ++counters_.frames;
  applyPendingParams();
  FrameResult r;
  Input in;
  in.frame = true;
  in.z = z;
  in.have_lines = have_lines;
  std::uint64_t seq = 0;
  const Horizon::Admission a = horizon_.push(z.stamp_s, kFrameStream, in, &seq);
  restartIfClockStepped();
  if (a != Horizon::Admission::kPending) {
    ++(a == Horizon::Admission::kTooLate ? counters_.frames_too_late : counters_.non_finite_stamps);
    r.outcome = FrameOutcome::kRefused;
    return r;
  }
  admitted(z.stamp_s, kFrameStream, seq);
  bool found = false;
  horizon_.release([&](const Horizon::Entry& e) {
    if (e.value.frame && e.seq == seq) {
      // Released at once (stamped horizon_s before the newest input): the delayed core's result.
      r = deliverDelayed(e);
      found = true;
      return;
    }
    deliverDelayed(e);
  });
  // The output predictor: a copy of the delayed core through the inputs still waiting, up to
  // the newest frame. With imu_delay_s > 0 it leaves out samples younger than that (so that its
  // choice does not depend on whether they arrived before the frame), unless it has no other.
  // The copy made at the last frame, taken through the new inputs, is the same copy (the same
  // inputs in the same order from the same state); after an input stamped before what it ran,
  // so is its state after the last frame before that input, taken through the inputs since.
  if (!have_frame_ || z.stamp_s > newest_frame_s_) newest_frame_s_ = z.stamp_s;
  have_frame_ = true;
  const double target_s = newest_frame_s_;
  r.late = z.stamp_s < target_s;
  bool carry = output_carried_ && !rerun_output_;
  if (carry && have_missed_) {
    // Resume after the last frame before the missed input: the inputs since, in order.
    while (!output_trail_.empty() && !Horizon::after(missed_, output_trail_.back().key)) {
      output_trail_.pop_back();
    }
    carry = !output_trail_.empty();
    if (carry) {
      ++output_resumes_;
      output_ = output_trail_.back().core;
      output_key_ = output_trail_.back().key;
    }
  }
  have_missed_ = false;
  if (!carry) {
    ++output_copies_;
    output_trail_.clear();
    output_ = delayed_;
    if (join_pending_) {
      // Not joined yet (the delayed core has not passed t): the output starts from the estimate.
      output_.ekf.initialize(join_t_, join_x_, join_P_);
      output_.last_lines_s = join_t_;
      output_.have_lines_stamp = true;
      output_.gap_restart = false;
    }
  }
  bool ran_any = carry;
  const double newest_imu_allowed_s = target_s - cycle_params_.imu_delay_s;
  const ImuSample* oldest_left_out = nullptr;
  for (const Horizon::Entry& e : horizon_.pending()) {
    if (e.stamp_s > target_s) break;
    if (carry && !Horizon::after(Horizon::keyOf(e), output_key_)) continue;  // ran already
    output_key_ = Horizon::keyOf(e);
    ran_any = true;
    if (!e.value.frame) {
      if (cycle_params_.imu_delay_s > 0.0 && e.stamp_s > newest_imu_allowed_s) {
        if (oldest_left_out == nullptr) oldest_left_out = &e.value.imu;
        missed(output_key_);
        continue;
      }
      processImu(&output_, e.value.imu);
      continue;
    }
    if (e.stamp_s == target_s && !output_.have_imu && oldest_left_out != nullptr) {
      processImu(&output_, *oldest_left_out);
      ++output_.counters.frames_with_recent_imu;
    }
    const FrameResult fr = processFrame(&output_, e.value.z, e.value.have_lines);
    // (One after a sample left out here is dropped at the next frame, which resumes before it.)
    output_trail_.push_back({output_key_, output_});
    if (e.seq == seq) {
      const bool late = r.late;
      r = fr;
      r.late = late;
      found = true;
    }
  }
  if (!found) r.outcome = FrameOutcome::kRefused;
  // While a join is pending the output starts from the given estimate, not the delayed core's:
  // a copy at every input until the join and once after it.
  output_carried_ = ran_any && !join_pending_;
  syncCounters();
  return r;
}

// An input entered the horizon: one stamped before what the output ran is not in it.
void HorizontalEstimator::admitted(double stamp_s, int stream, std::uint64_t seq) {
  const Horizon::Key k{stamp_s, stream, seq};
  if (Horizon::after(output_key_, k)) missed(k);
}

void HorizontalEstimator::missed(const Horizon::Key& k) {
  if (!have_missed_ || Horizon::after(missed_, k)) missed_ = k;
  have_missed_ = true;
}

void HorizontalEstimator::startFrom(double t, const HorizontalEkf::State& x,
                                    const HorizontalEkf::Covariance& P) {
  applyPendingParams();
  join_pending_ = true;
  output_carried_ = false;
  join_t_ = t;
  join_x_ = x;
  join_P_ = P;
  // Inputs up to t already reached the given estimate: nothing of them is needed but the
  // memory of the cycle (the last sample, the gate), which they still build up.
}

void HorizontalEstimator::joinIfDue(double next_stamp_s) {
  if (!join_pending_ || next_stamp_s <= join_t_) return;
  join_pending_ = false;
  delayed_.ekf.initialize(join_t_, join_x_, join_P_);
  delayed_.last_lines_s = join_t_;
  delayed_.have_lines_stamp = true;
  delayed_.gap_restart = false;
}

// After a push: the horizon counts its restarts, and clock_steps is how many were handled here.
void HorizontalEstimator::restartIfClockStepped() {
  if (horizon_.clockSteps() == counters_.clock_steps) return;
  // Both filters live on the old time line: every new stamp would be stale to them. What they
  // remember (the last sample, the last lines, the newest frame) is of that line too.
  counters_.clock_steps = horizon_.clockSteps();
  for (Core* c : {&delayed_, &output_}) {
    c->ekf.reset();
    c->have_imu = false;
    c->have_lines_stamp = false;
    c->gap_restart = false;
  }
  have_frame_ = false;
  join_pending_ = false;
  output_carried_ = false;
}

const char* frameOutcomeName(HorizontalEstimator::FrameOutcome o) {
  static constexpr std::array kNames = {"no_imu",      "waiting_for_lines", "init_failed",
                                        "initialized", "stepped",           "gap_restart",
                                        "refused"};
  static_assert(kNames.size() == util::enumCount(HorizontalEstimator::FrameOutcome::kRefused),
                "a name per enumerator");
  return util::enumName(o, kNames);
}

}  // namespace estimation
}  // namespace pole_quad
