#include "pole_quad/control/latency_window.h"

#include <algorithm>
#include <cmath>

namespace pole_quad {
namespace control {

LatencyWindow::LatencyWindow(std::size_t capacity) : capacity_(std::max<std::size_t>(1, capacity)) {
  samples_.reserve(capacity_);
}

bool LatencyWindow::add(double latency_s) {
  if (!std::isfinite(latency_s) || latency_s < 0.0) {
    ++rejected_;
    return false;
  }
  if (samples_.size() < capacity_) {
    samples_.push_back(latency_s);
  } else {
    samples_[next_] = latency_s;
  }
  next_ = (next_ + 1) % capacity_;
  ++accepted_;
  return true;
}

double LatencyWindow::quantile(double q) const {
  if (samples_.empty()) return 0.0;
  if (!(q >= 0.0)) q = 0.0;  // also NaN
  q = std::min(q, 1.0);
  // Nearest rank: the smallest sample with at least q of the samples at or below it.
  const std::size_t n = samples_.size();
  std::size_t rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(n)));
  rank = std::min(std::max<std::size_t>(rank, 1), n) - 1;
  // A copy: 1000 doubles, selected in O(n), once per diagnostics period.
  std::vector<double> s(samples_);
  std::nth_element(s.begin(), s.begin() + static_cast<std::ptrdiff_t>(rank), s.end());
  return s[rank];
}

void LatencyWindow::clear() {
  samples_.clear();
  next_ = 0;
}

}  // namespace control
}  // namespace pole_quad
