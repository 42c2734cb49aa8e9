#include "pole_quad/evaluation/time_series.h"

#include <algorithm>

namespace pole_quad {
namespace evaluation {

double medianSpacing(const std::vector<double>& t) {
  std::vector<double> d;
  d.reserve(t.size());
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (t[i] > t[i - 1]) d.push_back(t[i] - t[i - 1]);
  }
  if (d.empty()) return 0.0;
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  return d[d.size() / 2];
}

double gapThreshold(const std::vector<double>& t, double factor, double min_s) {
  return std::max(factor * medianSpacing(t), min_s);
}

std::vector<Gap> findGaps(const std::vector<double>& t, double threshold_s) {
  std::vector<Gap> gaps;
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (t[i] - t[i - 1] > threshold_s) gaps.push_back({t[i - 1], t[i]});
  }
  return gaps;
}

bool bracket(const std::vector<double>& t, double q, double max_span_s, std::size_t* i0,
             double* w) {
  if (t.size() < 2 || !(q >= t.front()) || !(q <= t.back())) return false;
  auto it = std::upper_bound(t.begin(), t.end(), q);
  std::size_t hi = static_cast<std::size_t>(it - t.begin());
  if (hi >= t.size()) hi = t.size() - 1;  // q == t.back()
  if (hi == 0) hi = 1;
  const std::size_t lo = hi - 1;
  const double span = t[hi] - t[lo];
  if (span > max_span_s) return false;
  *i0 = lo;
  *w = span > 0.0 ? (q - t[lo]) / span : 0.0;
  return true;
}

bool isSorted(const std::vector<double>& t) { return std::is_sorted(t.begin(), t.end()); }

}  // namespace evaluation
}  // namespace pole_quad
