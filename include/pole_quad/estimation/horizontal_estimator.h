// The horizontal estimation cycle of section IV-A as it runs onboard, in replay and in the
// offline simulator: the EKF (horizontal_ekf.h) and every decision around it — the yaw rule,
// starting from the lines, restarting after vision has been lost too long or after a gap too
// long to predict over. One object per flight, no clock: every input carries its stamp.
//
// Two estimates (PX4 EKF2's structure). The delayed core fuses every input at its own stamp:
// IMU samples and camera frames wait horizon_s in stamp order (stamp_ordered_horizon.h), then
// each IMU sample predicts to its stamp and fuses its attitude, each frame predicts to its stamp
// with the previous sample and fuses its lines. It is a pure function of the stamped inputs, so
// a replay reproduces it bit for bit (takeDelayed()). The output predictor serves the
// controller at every frame without that delay: a copy of the delayed core taken through the
// inputs still waiting, up to the frame (filter(), the FrameResult of addFrame). That copy is
// kept from frame to frame and stepped with the new inputs only, as long as it is what the
// copy would be again: see addFrame.
#pragma once

#include <cstdint>
#include <deque>

#include "pole_quad/estimation/estimation_params.h"
#include "pole_quad/estimation/horizontal_ekf.h"
#include "pole_quad/estimation/imu_sample.h"
#include "pole_quad/estimation/stamp_ordered_horizon.h"

namespace pole_quad {
namespace estimation {

class HorizontalEstimator {
 public:
  // What one camera frame did to the estimate.
  enum class FrameOutcome {
    kNoImu,            // no IMU sample stamped before it: nothing to predict with (counted)
    kWaitingForLines,  // not started, and the tracker has no lines
    kInitFailed,       // not started: these lines admit no pose (counted)
    kInitialized,      // started from this frame's lines
    kStepped,          // predicted to the frame, fused what the gates accepted
    kGapRestart,       // a gap too long to integrate over: restarts from the next lines
    kRefused,          // stamped before the horizon, or non-finite: counted, state unchanged
  };

  struct FrameResult {
    FrameOutcome outcome = FrameOutcome::kNoImu;
    // Meaningful for kStepped. Its attitude: the last IMU attitude update since the previous
    // frame (the attitude is fused at each sample's own stamp, not at the frame).
    HorizontalEkf::CycleResult cycle;
    bool restarted_after_lost = false;  // vision lost longer than reinit_after_lost_s
    double lost_for_s = 0.0;            // how long, when restarted_after_lost
    // Stamped before a newer frame already received (within the horizon): fused where it
    // belongs, and the output brought again to the newer frame, which was published already.
    bool late = false;
    // The state moved to this frame's stamp: publish it.
    bool publish() const {
      return !late && (outcome == FrameOutcome::kInitialized || outcome == FrameOutcome::kStepped);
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
    // Output frames for which no sample was imu_delay_s old: the oldest waiting one was used.
    std::uint64_t frames_with_recent_imu = 0;
    std::uint64_t initialisations = 0, init_failures = 0;
    std::uint64_t restarts_after_lost = 0, restarts_after_gap = 0;
    std::uint64_t published = 0;
    // Inputs stamped before what the delayed core had already fused (later than horizon_s):
    // refused. Non-finite stamps: refused.
    std::uint64_t frames_too_late = 0, imu_too_late = 0, non_finite_stamps = 0;
    // The stamps stepped back (or one came from far ahead): the horizon and both filters
    // restarted, from the next lines (stamp_ordered_horizon.h).
    std::uint64_t clock_steps = 0;
  };

  // One frame as the delayed core fused it: what estimation/horizontal_delayed publishes.
  struct DelayedFrame {
    double stamp_s = 0.0;
    FrameResult result;
    HorizontalEkf::State x = HorizontalEkf::State::Zero();
    HorizontalEkf::Covariance P = HorizontalEkf::Covariance::Identity();
    std::uint64_t line_updates = 0, line_rejections = 0;  // as FilterState counts them
  };

  explicit HorizontalEstimator(const HorizontalEkfParams& ekf = HorizontalEkfParams(),
                               const HorizontalCycleParams& cycle = HorizontalCycleParams());

  // New parameters take effect at the next input, without a jump in the state (as a
  // reconfigure does in flight).
  void setParams(const HorizontalEkfParams& ekf, const HorizontalCycleParams& cycle);

  // An IMU sample in the paper's frames (with the flight controller's attitude); its yaw is
  // replaced by 0 unless use_imu_yaw.
  void addImu(const ImuSample& s);
  // One camera frame: the tracker's two edges, or have_lines false when it lost the pole (an
  // IMU-only step once started). Returns the output predictor's result for this frame; the
  // output is at the newest frame's stamp.
  FrameResult addFrame(const LineMeasurement& z, bool have_lines);
  // Releases every waiting input to the delayed core (the end of a replay).
  void flush();
  // The frames the delayed core has fused since the last call, oldest first.
  std::deque<DelayedFrame> takeDelayed();
  // Continue from a given delayed-core estimate at time t (a replay joining a recorded flight
  // where the onboard filter was; not a start from the lines, not counted as one): the delayed
  // core takes it when it reaches the first input stamped after t, whenever that is; until
  // then inputs build up the cycle's memory (the last sample, the IMU gate) as onboard. Given
  // before the replay passes t, the delayed states from t on are the onboard ones.
  void startFrom(double t, const HorizontalEkf::State& x, const HorizontalEkf::Covariance& P);

  // The output predictor's filter: what the last frame published.
  const HorizontalEkf& filter() const { return output_.ekf; }
  // The delayed core's filter.
  const HorizontalEkf& delayedFilter() const { return delayed_.ekf; }
  const HorizontalEkfParams& ekfParams() const { return ekf_params_; }
  const HorizontalCycleParams& cycleParams() const { return cycle_params_; }
  bool haveImu() const { return have_imu_; }
  // The newest sample received (yaw already ruled); a zero sample before the first.
  const ImuSample& latestImu() const { return latest_imu_; }
  // The sample the last output frame was predicted with.
  const ImuSample& frameImu() const { return output_.imu; }
  // The output predictor's view, with the arrivals (imu_samples, too late) counted as received.
  const Counters& counters() const { return counters_; }
  // Inputs waiting for the delayed core.
  std::size_t pending() const { return horizon_.pending().size(); }
  // true: the output predictor copies the delayed core and re-runs every waiting input at each
  // frame, never carrying its state forward (the reference the carried output is tested
  // against; the same outputs to the last bit, 1.8x the EKF steps on hover_100hz.bag).
  void setRerunOutputEveryFrame(bool rerun) { rerun_output_ = rerun; }
  // Frames at which the output predictor copied the delayed core again, and at which it resumed
  // from its state after an earlier frame (the rest carried it on).
  std::uint64_t outputCopies() const { return output_copies_; }
  std::uint64_t outputResumes() const { return output_resumes_; }

 private:
  struct Input {
    bool frame = false;
    ImuSample imu;
    LineMeasurement z;
    bool have_lines = false;
  };
  using Horizon = StampOrderedHorizon<Input>;
  static constexpr int kImuStream = 0, kFrameStream = 1;
  // One filter and the decisions' memory: the delayed core, and the output copy of it.
  struct Core {
    HorizontalEkf ekf;
    ImuSample imu;  // the last sample in stamp order
    bool have_imu = false;
    bool have_lines_stamp = false;
    double last_lines_s = 0.0;
    bool gap_restart = false;  // an IMU sample found a gap: the next frame reports it
    Outcome attitude = Outcome::kNotInitialized;  // since the last frame
    Counters counters;
  };

  void applyPendingParams();
  void processImu(Core* c, const ImuSample& s) const;
  FrameResult processFrame(Core* c, const LineMeasurement& z, bool have_lines) const;
  void releaseToDelayed();
  FrameResult deliverDelayed(const Horizon::Entry& e);
  void syncCounters();
  void joinIfDue(double next_stamp_s);
  void restartIfClockStepped();
  void admitted(double stamp_s, int stream, std::uint64_t seq);
  void missed(const Horizon::Key& k);

  HorizontalEkfParams ekf_params_;
  HorizontalCycleParams cycle_params_;
  bool params_pending_ = false;
  Horizon horizon_;
  Core delayed_, output_;
  std::deque<DelayedFrame> delayed_frames_;
  ImuSample latest_imu_;
  bool have_imu_ = false;
  bool join_pending_ = false;
  double join_t_ = 0.0;
  HorizontalEkf::State join_x_ = HorizontalEkf::State::Zero();
  HorizontalEkf::Covariance join_P_ = HorizontalEkf::Covariance::Identity();
  bool have_frame_ = false;
  double newest_frame_s_ = 0.0;
  // output_ is the delayed core taken through every input up to output_key_ in stamp order
  // but the missed ones, and the delayed core has fused none after output_key_: the next frame
  // steps it with the later inputs only. Missed: an input that arrived stamped before
  // output_key_ (the IMU samples arrive after a frame or two stamped later), a sample left out
  // under imu_delay_s; the next frame resumes from the output after the last frame before the
  // earliest one (output_trail_), or copies the delayed core when there is none. Anything else
  // (the delayed core passing the output, a restart, a join, new parameters) clears
  // output_carried_: that frame copies the delayed core and re-runs the waiting inputs.
  bool output_carried_ = false;
  Horizon::Key output_key_;
  bool have_missed_ = false;
  Horizon::Key missed_;  // the earliest
  // The output after each frame it ran that the delayed core has not fused yet, stamp order.
  struct Checkpoint {
    Horizon::Key key;
    Core core;
  };
  std::deque<Checkpoint> output_trail_;
  bool rerun_output_ = false;
  std::uint64_t output_copies_ = 0, output_resumes_ = 0;
  Counters counters_;
};

const char* frameOutcomeName(HorizontalEstimator::FrameOutcome o);

}  // namespace estimation
}  // namespace pole_quad
