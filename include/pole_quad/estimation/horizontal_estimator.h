// The horizontal estimation cycle of section IV-A as it runs onboard, in replay and in the
// offline simulator: the EKF (horizontal_ekf.h) and every decision around it — which IMU sample
// a camera frame is fused with, the yaw rule, starting from the lines, restarting after vision
// has been lost too long or after a gap too long to predict over. One object per flight, no
// clock: every input carries its stamp, so the same inputs in the same order give the same
// estimates wherever the object runs.
#pragma once

#include <cstdint>
#include <deque>

#include "pole_quad/estimation/estimation_params.h"
#include "pole_quad/estimation/horizontal_ekf.h"
#include "pole_quad/estimation/imu_sample.h"

namespace pole_quad {
namespace estimation {

class HorizontalEstimator {
 public:
  // What one camera frame did to the estimate.
  enum class FrameOutcome {
    kNoImu,            // no IMU sample yet: nothing to predict with (counted)
    kWaitingForLines,  // not started, and the tracker has no lines
    kInitFailed,       // not started: these lines admit no pose (counted)
    kInitialized,      // started from this frame's lines
    kStepped,          // predicted to the frame, fused what the gates accepted
    kGapRestart,       // a gap too long to integrate over: restarts from the next lines
    kRefused,          // stale or non-finite stamp: counted by the filter, state unchanged
  };

  struct FrameResult {
    FrameOutcome outcome = FrameOutcome::kNoImu;
    HorizontalEkf::CycleResult cycle;   // meaningful for kStepped
    bool restarted_after_lost = false;  // vision lost longer than reinit_after_lost_s
    double lost_for_s = 0.0;            // how long, when restarted_after_lost
    // The state moved to this frame's stamp: publish it.
    bool publish() const {
      return outcome == FrameOutcome::kInitialized || outcome == FrameOutcome::kStepped;
    }
    // This frame's lines reached the state (a start or restart from them, or at least one
    // edge accepted): a vision fix.
    bool linesFused() const {
      return outcome == FrameOutcome::kInitialized ||
             (outcome == FrameOutcome::kStepped &&
              (cycle.reinitialized || cycle.lines[0] == Outcome::kAccepted ||
               cycle.lines[1] == Outcome::kAccepted));
    }
  };

  struct Counters {
    std::uint64_t frames = 0, frames_without_imu = 0, imu_samples = 0;
    // Frames for which no kept sample was imu_delay_s old: the oldest kept one was used.
    std::uint64_t frames_with_recent_imu = 0;
    std::uint64_t initialisations = 0, init_failures = 0;
    std::uint64_t restarts_after_lost = 0, restarts_after_gap = 0;
    std::uint64_t published = 0;
  };

  explicit HorizontalEstimator(const HorizontalEkfParams& ekf = HorizontalEkfParams(),
                               const HorizontalCycleParams& cycle = HorizontalCycleParams());

  // New parameters take effect at the next frame, without a jump in the state (as a
  // reconfigure does in flight).
  void setParams(const HorizontalEkfParams& ekf, const HorizontalCycleParams& cycle);

  // An IMU sample in the paper's frames, kept for the frames to come; its yaw is replaced by 0
  // unless use_imu_yaw. A frame predicts with the newest sample stamped imu_delay_s before it.
  void addImu(const ImuSample& s);
  // One camera frame: the tracker's two edges, or have_lines false when it lost the pole (an
  // IMU-only step once started).
  FrameResult addFrame(const LineMeasurement& z, bool have_lines);
  // Continue from a given estimate at time t (a replay joining a recorded flight where the
  // onboard filter was; not a start from the lines, not counted as one).
  void startFrom(double t, const HorizontalEkf::State& x, const HorizontalEkf::Covariance& P);

  const HorizontalEkf& filter() const { return ekf_; }
  const HorizontalEkfParams& ekfParams() const { return ekf_params_; }
  const HorizontalCycleParams& cycleParams() const { return cycle_params_; }
  bool haveImu() const { return have_imu_; }
  // The newest sample received (yaw already ruled); a zero sample before the first.
  const ImuSample& latestImu() const { return recent_.empty() ? frame_imu_ : recent_.back(); }
  // The sample the last frame was fused with.
  const ImuSample& frameImu() const { return frame_imu_; }
  const Counters& counters() const { return counters_; }

  // Samples kept for the choice (at 61-200 Hz, well over any imu_delay_s worth having).
  static constexpr std::size_t kKeptImuSamples = 32;

 private:
  void applyPendingParams();
  const ImuSample& imuFor(double frame_stamp_s) const;

  HorizontalEkfParams ekf_params_;
  HorizontalCycleParams cycle_params_;
  bool params_pending_ = false;
  HorizontalEkf ekf_;
  std::deque<ImuSample> recent_;  // arrival order, newest last
  ImuSample frame_imu_;
  bool have_imu_ = false;
  bool have_lines_stamp_ = false;
  double last_lines_s_ = 0.0;
  Counters counters_;
};

const char* frameOutcomeName(HorizontalEstimator::FrameOutcome o);

}  // namespace estimation
}  // namespace pole_quad
