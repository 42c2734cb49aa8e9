#include "pole_quad/evaluation/innovation_whiteness.h"

#include <cmath>
#include <stdexcept>

#include "pole_quad/estimation/chi_square.h"

namespace pole_quad {
namespace evaluation {

Whiteness innovationWhiteness(const std::vector<double>& nis, int dof, int max_lag,
                              double probability) {
  if (dof < 1 || max_lag < 1 || !(probability > 0.0 && probability < 1.0))
    throw std::invalid_argument("innovationWhiteness: dof and max_lag >= 1, probability in (0, 1)");
  Whiteness w;
  w.dof = dof;
  const double q = estimation::chiSquareQuantile(probability, dof);
  double sum = 0.0, inside = 0.0;
  for (double v : nis) {
    if (!std::isfinite(v)) continue;
    sum += v;
    inside += v <= q ? 1.0 : 0.0;
    ++w.samples;
  }
  w.autocorrelation.assign(max_lag, std::nan(""));
  if (w.samples == 0) {
    w.nis_mean = w.within_band = std::nan("");
    return w;
  }
  w.nis_mean = sum / w.samples;
  w.within_band = inside / w.samples;
  double var = 0.0;
  for (double v : nis)
    if (std::isfinite(v)) var += (v - w.nis_mean) * (v - w.nis_mean);
  w.band = 1.96 / std::sqrt(static_cast<double>(w.samples));
  if (!(var > 0.0)) return w;
  const std::size_t n = nis.size();
  for (int k = 1; k <= max_lag; ++k) {
    double c = 0.0;
    int pairs = 0;
    for (std::size_t i = 0; i + k < n; ++i) {
      const double a = nis[i], b = nis[i + k];
      if (!std::isfinite(a) || !std::isfinite(b)) continue;
      c += (a - w.nis_mean) * (b - w.nis_mean);
      ++pairs;
    }
    if (pairs == 0) continue;
    // Normalised per pair, so that gaps do not shrink the estimate.
    const double r = (c / pairs) / (var / w.samples);
    w.autocorrelation[k - 1] = r;
    if (std::abs(r) > w.band) ++w.lags_outside;
  }
  return w;
}

}  // namespace evaluation
}  // namespace pole_quad
