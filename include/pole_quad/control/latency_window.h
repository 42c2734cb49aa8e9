// Rolling window of the end-to-end control latency: per ExternControl frame written, the time
// from the image stamp the command was computed from to the write ("Timing"; the paper
// lumps 20 ms of acquisition and processing, Sec. VI). Median, p99 and max over the last
// `capacity` samples; bad samples (non-finite, negative: a stamp from the future) are counted.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace pole_quad {
namespace control {

class LatencyWindow {
 public:
  // capacity: samples kept (1000 = 10 s of commands at 100 Hz); 0 is raised to 1.
  explicit LatencyWindow(std::size_t capacity = 1000);

  // Adds one latency [s]. Returns false, counts it in rejected() and keeps the window as it
  // was for a non-finite or negative value.
  bool add(double latency_s);

  std::size_t size() const { return samples_.size(); }
  std::size_t capacity() const { return capacity_; }
  std::uint64_t accepted() const { return accepted_; }
  std::uint64_t rejected() const { return rejected_; }

  // Nearest-rank quantile of the samples in the window, q in [0, 1] (clamped) [s]; 0 when the
  // window is empty (check size()). Never NaN.
  double quantile(double q) const;
  double median() const { return quantile(0.5); }
  double p99() const { return quantile(0.99); }
  double max() const { return quantile(1.0); }

  void clear();

 private:
  std::size_t capacity_;
  std::vector<double> samples_;  // ring buffer once full
  std::size_t next_ = 0;
  std::uint64_t accepted_ = 0, rejected_ = 0;
};

}  // namespace control
}  // namespace pole_quad
