// Time-series helpers of the flight evaluator: gap detection on a stamp sequence and
// linear interpolation that refuses to bridge a gap or extrapolate, so that a Vicon
// dropout never turns into a made-up ground truth.
#pragma once

#include <cstddef>
#include <vector>

namespace pole_quad {
namespace evaluation {

struct Gap {
  double start_s = 0.0;  // stamp of the last sample before the gap [s]
  double end_s = 0.0;    // stamp of the first sample after it [s]
  double length() const { return end_s - start_s; }
};

// Median of the positive spacings of t (0 when fewer than two samples).
double medianSpacing(const std::vector<double>& t);

// The largest spacing that is not a gap: max(factor * median spacing, min_s).
double gapThreshold(const std::vector<double>& t, double factor, double min_s);

// Spacings of t larger than threshold_s. t must be non-decreasing.
std::vector<Gap> findGaps(const std::vector<double>& t, double threshold_s);

// Bracket of q in the non-decreasing t: t[*i0] <= q <= t[*i0 + 1], *w = the weight of
// t[*i0 + 1] in [0, 1]. False when q lies outside [t.front(), t.back()], the two samples
// are further apart than max_span_s (a gap), or t has fewer than two samples.
bool bracket(const std::vector<double>& t, double q, double max_span_s, std::size_t* i0, double* w);

// True when t is non-decreasing.
bool isSorted(const std::vector<double>& t);

}  // namespace evaluation
}  // namespace pole_quad
