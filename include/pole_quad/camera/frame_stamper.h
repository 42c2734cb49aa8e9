// Stamps a frame with its capture time on the ROS clock: the driver's CLOCK_MONOTONIC capture
// stamp plus the measured monotonic->ROS offset. The EKF (eq. 10-20) fuses each image with the
// IMU sample of its own time, so the stamp must be the capture time, not the publish time.
#pragma once

#include <cstdint>

#include "pole_quad/camera/clock_offset_estimator.h"
#include "pole_quad/camera/frame_source.h"

namespace pole_quad {
namespace camera {

class FrameStamper {
 public:
  struct Result {
    double stamp_s = 0.0;       // ROS time of the frame [s]
    bool from_capture = false;  // false: the receipt time was used (see fallbacks())
    double latency_s = 0.0;     // receipt minus stamp [s]
  };

  // A converted stamp later than the receipt by more than max_future_s, or older than
  // max_age_s, is not a capture time of this frame: the receipt time is used and counted.
  explicit FrameStamper(double max_age_s = 1.0, double max_future_s = 0.005);

  // Called on receipt of a frame with one bracketed clock reading taken at receipt: the
  // monotonic clock before and after reading the ROS clock.
  Result stamp(const FrameInfo& info, double mono_before_s, double ros_now_s, double mono_after_s);

  const ClockOffsetEstimator& clock() const { return clock_; }
  // Frames stamped on receipt: no monotonic driver stamp, or one out of bounds.
  uint64_t fallbacks() const { return fallbacks_; }
  void reset() { clock_.reset(); }

 private:
  double max_age_s_, max_future_s_;
  ClockOffsetEstimator clock_;
  uint64_t fallbacks_ = 0;
};

}  // namespace camera
}  // namespace pole_quad
