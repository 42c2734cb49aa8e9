#include "pole_quad/camera/frame_stamper.h"

namespace pole_quad {
namespace camera {

FrameStamper::FrameStamper(double max_age_s, double max_future_s)
    : max_age_s_(max_age_s), max_future_s_(max_future_s) {}

FrameStamper::Result FrameStamper::stamp(const FrameInfo& info, double mono_before_s,
                                         double ros_now_s, double mono_after_s) {
  clock_.addSample(mono_before_s, ros_now_s, mono_after_s);
  Result r;
  if (info.clock == StampClock::kMonotonic && clock_.valid()) {
    r.stamp_s = clock_.toRos(info.stamp_s);
    r.latency_s = ros_now_s - r.stamp_s;
    if (r.latency_s >= -max_future_s_ && r.latency_s <= max_age_s_) {
      r.from_capture = true;
      return r;
    }
  }
  ++fallbacks_;
  r.stamp_s = ros_now_s;
  r.latency_s = 0.0;
  return r;
}

}  // namespace camera
}  // namespace pole_quad
