#include "pole_quad/camera/clock_offset_estimator.h"

#include <cmath>

namespace pole_quad {
namespace camera {

ClockOffsetEstimator::ClockOffsetEstimator(size_t window, double jump_threshold_s)
    : window_(window == 0 ? 1 : window), jump_threshold_s_(jump_threshold_s) {}

bool ClockOffsetEstimator::addSample(double mono_before_s, double ros_s, double mono_after_s) {
  if (!std::isfinite(mono_before_s) || !std::isfinite(ros_s) || !std::isfinite(mono_after_s) ||
      mono_after_s < mono_before_s) {
    return false;
  }
  const Sample s{ros_s - 0.5 * (mono_before_s + mono_after_s),
                 0.5 * (mono_after_s - mono_before_s)};
  if (!samples_.empty()) {
    const Sample& b = samples_[best()];
    // Both samples' errors are bounded by their half brackets; a larger disagreement is a step.
    if (std::abs(s.offset_s - b.offset_s) >
        jump_threshold_s_ + s.half_bracket_s + b.half_bracket_s) {
      samples_.clear();
      ++jumps_;
    }
  }
  samples_.push_back(s);
  while (samples_.size() > window_) samples_.pop_front();
  return true;
}

size_t ClockOffsetEstimator::best() const {
  size_t i_best = 0;
  for (size_t i = 1; i < samples_.size(); ++i) {
    if (samples_[i].half_bracket_s <= samples_[i_best].half_bracket_s) i_best = i;
  }
  return i_best;
}

double ClockOffsetEstimator::offsetS() const {
  return samples_.empty() ? 0.0 : samples_[best()].offset_s;
}

double ClockOffsetEstimator::uncertaintyS() const {
  return samples_.empty() ? 0.0 : samples_[best()].half_bracket_s;
}

void ClockOffsetEstimator::reset() { samples_.clear(); }

}  // namespace camera
}  // namespace pole_quad
