#include "pole_quad/estimation/sonar_calibration.h"

#include <algorithm>
#include <cmath>

namespace pole_quad {
namespace estimation {

namespace {

// Ordinary least squares of t = scale * r + offset over the samples flagged in use.
bool fitLine(const std::vector<double>& r, const std::vector<double>& t,
             const std::vector<bool>& use, double* scale, double* offset, int* n) {
  double sr = 0, st = 0, srr = 0, srt = 0;
  *n = 0;
  for (size_t i = 0; i < r.size(); ++i) {
    if (!use[i]) continue;
    sr += r[i];
    st += t[i];
    srr += r[i] * r[i];
    srt += r[i] * t[i];
    ++*n;
  }
  if (*n < 2) return false;
  const double det = *n * srr - sr * sr;
  // The raw ranges must spread: a fit over one height cannot separate scale from offset.
  if (!(det > 1e-6 * *n * *n)) return false;
  *scale = (*n * srt - sr * st) / det;
  *offset = (st - *scale * sr) / *n;
  return std::isfinite(*scale) && std::isfinite(*offset);
}

}  // namespace

SonarCalibration fitSonarCalibration(const std::vector<double>& raw,
                                     const std::vector<double>& truth) {
  SonarCalibration c;
  if (raw.size() != truth.size()) {
    c.error = "raw and true ranges differ in length";
    return c;
  }
  std::vector<bool> use(raw.size());
  for (size_t i = 0; i < raw.size(); ++i) use[i] = std::isfinite(raw[i]) && std::isfinite(truth[i]);
  for (int pass = 0; pass < 2; ++pass) {
    if (!fitLine(raw, truth, use, &c.scale, &c.offset_m, &c.used)) {
      c.error = "need at least two finite samples over more than one height";
      return c;
    }
    double ss = 0;
    for (size_t i = 0; i < raw.size(); ++i) {
      if (!use[i]) continue;
      const double e = truth[i] - (c.scale * raw[i] + c.offset_m);
      ss += e * e;
    }
    c.rms_m = std::sqrt(ss / c.used);
    if (pass == 1) break;
    // Drop residuals beyond 3 sigma, but never below 1 cm so a clean log keeps everything.
    const double limit = std::max(3.0 * c.rms_m, 0.01);
    for (size_t i = 0; i < raw.size(); ++i) {
      if (use[i] && std::abs(truth[i] - (c.scale * raw[i] + c.offset_m)) > limit) use[i] = false;
    }
  }
  c.rejected = static_cast<int>(raw.size()) - c.used;
  c.ok = true;
  return c;
}

}  // namespace estimation
}  // namespace pole_quad
