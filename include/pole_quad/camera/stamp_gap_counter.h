// Counts images missing from a stream and images delivered out of order, from their header
// stamps (the exposure times): at the paper's 100 Hz (Sec. VI) a missing frame is a missed EKF
// line update, so the tracker reports both (dropped and delayed frames).
// SequenceGapCounter does the same from V4L2 sequence numbers, which a topic does not carry.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>

namespace pole_quad {
namespace camera {

struct StampGapParams {
  // Nominal interval before enough intervals have been seen for a median; 0 = none (count
  // nothing until the median exists) [Hz]. Default 100 (the paper's camera rate). Set it to
  // the camera's rate: a wrong one can count up to min_intervals false gaps at the start.
  double expected_rate_hz = 100.0;
  // An interval longer than gap_factor x the nominal one is a gap [-]. Default 1.5.
  double gap_factor = 1.5;
  // Recent in-order intervals whose median is the nominal interval [count]. Default 31.
  std::size_t window = 31;
  // Intervals needed before the median replaces expected_rate_hz [count]. Default 5.
  std::size_t min_intervals = 5;
};

class StampGapCounter {
 public:
  // What one stamp added to the counters.
  struct Step {
    std::uint64_t missing = 0;  // frames missing before this image
    bool out_of_order = false;  // stamp not newer than the newest seen (the image is not used
                                // for the interval statistics)
    bool invalid = false;       // non-finite stamp: counted and ignored
  };

  explicit StampGapCounter(const StampGapParams& params = StampGapParams()) : params_(params) {}

  // stamp_s: the image's header stamp [s]. An interval above gap_factor x nominal adds
  // round(interval / nominal) - 1 (at least 1) missing frames.
  Step update(double stamp_s);
  // Forget the last stamp (e.g. the subscription was shut down): the next stamp counts no
  // gap. The recent intervals, i.e. the nominal rate, are kept.
  void reset();

  // Median of the recent in-order intervals, or 1/expected_rate_hz before there are enough;
  // 0 when neither is known [s].
  double nominalInterval() const;

  std::uint64_t images() const { return images_; }
  std::uint64_t framesMissing() const { return frames_missing_; }
  std::uint64_t gaps() const { return gaps_; }
  std::uint64_t outOfOrder() const { return out_of_order_; }
  std::uint64_t invalidStamps() const { return invalid_; }

 private:
  StampGapParams params_;
  bool have_last_ = false;
  double last_stamp_s_ = 0.0;
  std::deque<double> intervals_;
  std::uint64_t images_ = 0, frames_missing_ = 0, gaps_ = 0, out_of_order_ = 0, invalid_ = 0;
};

}  // namespace camera
}  // namespace pole_quad
