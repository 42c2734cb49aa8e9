// The altitude estimation cycle of section IV-B as it runs onboard, in replay and in the
// offline simulator: the KF (altitude_kf.h) and the decisions around it — each IMU sample
// predicts, each sonar echo corrects with the tilt of the IMU sample of its time, the filter
// starts at the first acceptable echo and restarts after a gap too long to predict over.
//
// As the horizontal cycle (horizontal_estimator.h): a delayed core fuses IMU samples and echoes
// in stamp order once they have waited horizon_s (stamp_ordered_horizon.h; an echo after the
// IMU sample of its own stamp, which the bridge publishes from one FlightCtrl frame on another
// topic), a pure function of the stamped inputs that a replay reproduces bit for bit
// (takeDelayed()); the output predictor, a copy of it taken through the inputs still waiting,
// serves the controller at every input (filter(), the updates addImu and addSonar return). As
// there, the copy is kept from input to input while it is what the copy would be again.
#pragma once

#include <cstdint>
#include <deque>

#include "pole_quad/estimation/altitude_kf.h"
#include "pole_quad/estimation/estimation_params.h"
#include "pole_quad/estimation/imu_sample.h"
#include "pole_quad/estimation/stamp_ordered_horizon.h"

namespace pole_quad {
namespace estimation {

class AltitudeEstimator {
 public:
  struct Counters {
    std::uint64_t imu_samples = 0, echoes = 0;
    std::uint64_t echoes_without_imu = 0;  // before any IMU sample: no tilt to correct with
    std::uint64_t echoes_held = 0;         // arrived before the IMU sample of their stamp: waited
    // Reached the delayed core with no IMU sample received at or after them: the IMU stopped.
    std::uint64_t echoes_dropped = 0;
    std::uint64_t initialisations = 0, restarts_after_gap = 0, published = 0;
    // Stamped before what the delayed core had already fused (later than horizon_s), or not
    // finite: refused.
    std::uint64_t too_late = 0, non_finite_stamps = 0;
    // The stamps stepped back (or one came from far ahead): the horizon and the filter
    // restarted, at the next echo (stamp_ordered_horizon.h).
    std::uint64_t clock_steps = 0;
  };

  // Every time the state moved: the stamp to publish it with [s] and the state then.
  struct Update {
    double stamp_s = 0.0;
    bool initialized = false;  // this update started the filter
    AltitudeKf::State x = AltitudeKf::State::Zero();
    AltitudeKf::Covariance P = AltitudeKf::Covariance::Identity();
  };

  explicit AltitudeEstimator(const AltitudeKfParams& params = AltitudeKfParams());

  // Takes effect at the next input, without a jump in the state.
  void setParams(const AltitudeKfParams& params);

  // Each returns the output predictor's updates for the inputs it brought in, oldest first
  // (none, one, or more when waiting echoes follow their IMU sample).
  std::deque<Update> addImu(const ImuSample& s);
  // A raw sonar range along body z [m] (the KF applies the calibration).
  std::deque<Update> addSonar(double stamp_s, double raw_range_m);
  // Releases every waiting input to the delayed core (the end of a replay).
  void flush();
  // The delayed core's updates since the last call, oldest first:
  // estimation/altitude_delayed.
  std::deque<Update> takeDelayed();
  // Continue from a given delayed-core estimate at time t (a replay joining a recorded flight),
  // taken by the delayed core at the first input stamped after t (as HorizontalEstimator).
  void startFrom(double t, const AltitudeKf::State& x, const AltitudeKf::Covariance& P);

  // The output predictor's filter.
  const AltitudeKf& filter() const { return output_.kf; }
  const AltitudeKf& delayedFilter() const { return delayed_.kf; }
  const AltitudeKfParams& params() const { return params_; }
  bool haveImu() const { return have_imu_; }
  // The newest sample received.
  const ImuSample& latestImu() const { return latest_imu_; }
  // The output predictor's view, with the arrivals counted as received.
  const Counters& counters() const { return counters_; }
  std::size_t pending() const { return horizon_.pending().size(); }
  // true: the output predictor copies the delayed core and re-runs every waiting input at each
  // input (the reference the carried output is tested against).
  void setRerunOutputEveryInput(bool rerun) { rerun_output_ = rerun; }
  // Inputs at which the output predictor copied the delayed core again.
  std::uint64_t outputCopies() const { return output_copies_; }

 private:
  struct Input {
    bool echo = false;
    ImuSample imu;
    double raw_range_m = 0.0;
  };
  using Horizon = StampOrderedHorizon<Input>;
  static constexpr int kImuStream = 0, kSonarStream = 1;
  struct Core {
    AltitudeKf kf;
    ImuSample imu;  // the last sample in stamp order
    bool have_imu = false;
    Counters counters;
  };
  // Returns whether the state moved; *init when this started the filter.
  bool process(Core* c, const Horizon::Entry& e, bool* init) const;
  void applyPendingParams();
  bool deliverDelayed(const Horizon::Entry& e);
  std::deque<Update> afterInput(std::uint64_t seq);
  static Update snapshot(const Core& c, double stamp_s, bool init);
  void syncCounters();
  void joinIfDue(double next_stamp_s);
  void restartIfClockStepped();
  void admitted(double stamp_s, int stream, std::uint64_t seq);

  AltitudeKfParams params_;
  bool params_pending_ = false;
  Horizon horizon_;
  Core delayed_, output_;
  std::deque<Update> delayed_updates_;
  ImuSample latest_imu_;
  bool have_imu_ = false;
  bool join_pending_ = false;
  double join_t_ = 0.0;
  AltitudeKf::State join_x_ = AltitudeKf::State::Zero();
  AltitudeKf::Covariance join_P_ = AltitudeKf::Covariance::Identity();
  // The last input the output predictor has reported (stamp, stream, seq): later ones are new.
  bool have_frontier_ = false;
  double frontier_s_ = 0.0;
  int frontier_stream_ = 0;
  std::uint64_t frontier_seq_ = 0;
  // output_ is the delayed core taken through every input up to output_key_ in stamp order,
  // and the delayed core has fused none after it: the next input steps it with the later ones
  // only (as HorizontalEstimator's output_carried_).
  bool output_carried_ = false;
  Horizon::Key output_key_;
  bool rerun_output_ = false;
  std::uint64_t output_copies_ = 0;
  Counters counters_;
};

}  // namespace estimation
}  // namespace pole_quad
