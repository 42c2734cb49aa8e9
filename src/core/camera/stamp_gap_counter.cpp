#include "pole_quad/camera/stamp_gap_counter.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace pole_quad {
namespace camera {

double StampGapCounter::nominalInterval() const {
  if (intervals_.size() >= std::max<std::size_t>(1, params_.min_intervals)) {
    std::vector<double> v(intervals_.begin(), intervals_.end());
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  }
  return params_.expected_rate_hz > 0.0 ? 1.0 / params_.expected_rate_hz : 0.0;
}

StampGapCounter::Step StampGapCounter::update(double stamp_s) {
  Step s;
  if (!std::isfinite(stamp_s)) {
    ++invalid_;
    s.invalid = true;
    return s;
  }
  ++images_;
  if (!have_last_) {
    have_last_ = true;
    last_stamp_s_ = stamp_s;
    return s;
  }
  if (stamp_s <= last_stamp_s_) {
    // Older than (or as old as) an image already delivered: late, or a repeat.
    ++out_of_order_;
    s.out_of_order = true;
    return s;
  }
  const double interval = stamp_s - last_stamp_s_;
  const double nominal = nominalInterval();
  if (nominal > 0.0 && interval > params_.gap_factor * nominal) {
    // Capped so that a stamp far in the future (a clock jump) cannot overflow the counter.
    const double frames = std::min(std::round(interval / nominal) - 1.0, 1e9);
    s.missing = static_cast<std::uint64_t>(std::max(1.0, frames));
    frames_missing_ += s.missing;
    ++gaps_;
  }
  intervals_.push_back(interval);
  while (intervals_.size() > std::max<std::size_t>(1, params_.window)) intervals_.pop_front();
  last_stamp_s_ = stamp_s;
  return s;
}

void StampGapCounter::reset() {
  have_last_ = false;  // the recent intervals (the camera's rate) stay
}

}  // namespace camera
}  // namespace pole_quad
