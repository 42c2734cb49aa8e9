// Offset between the kernel's CLOCK_MONOTONIC (on which V4L2 stamps a buffer at capture) and
// ROS time, so that an image carries its capture time rather than its publish time: the
// EKF (eq. 10-20) fuses 100 Hz vision with 70 Hz IMU, where 10 ms of stamp error is a sample.
#pragma once

#include <cstddef>
#include <deque>

namespace pole_quad {
namespace camera {

// Each sample brackets one reading of ROS time between two monotonic readings; the offset is
// taken from the sample with the narrowest bracket in a sliding window (the minimum-delay
// filter NTP uses: a reading delayed by preemption has a wide bracket and loses). A change of
// the offset beyond `jump_threshold_s` (the wall clock was set) restarts the window at once.
// Times are passed in as seconds; this class reads no clock.
class ClockOffsetEstimator {
 public:
  // window: samples kept [-]; jump_threshold_s: offset step treated as a clock jump [s].
  explicit ClockOffsetEstimator(size_t window = 64, double jump_threshold_s = 0.05);

  // Adds one bracketed reading (mono_before_s <= mono_after_s). Returns false and ignores
  // the sample when the bracket is inverted or a value is not finite.
  bool addSample(double mono_before_s, double ros_s, double mono_after_s);

  bool valid() const { return !samples_.empty(); }
  // ros - monotonic [s] (0 before the first sample).
  double offsetS() const;
  // Half width of the bracket of the sample in use: a bound on the offset's error [s].
  double uncertaintyS() const;
  // Converts a monotonic time to ROS time [s].
  double toRos(double mono_s) const { return mono_s + offsetS(); }
  // Number of clock jumps seen since construction.
  int jumps() const { return jumps_; }
  size_t sampleCount() const { return samples_.size(); }
  void reset();

 private:
  struct Sample {
    double offset_s;
    double half_bracket_s;
  };
  size_t best() const;

  size_t window_;
  double jump_threshold_s_;
  std::deque<Sample> samples_;
  int jumps_ = 0;
};

}  // namespace camera
}  // namespace pole_quad
