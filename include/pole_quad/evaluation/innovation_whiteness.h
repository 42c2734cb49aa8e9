// Innovation whiteness of a filter from its normalised innovations squared (NIS), which
// need no truth and so also judge a real flight (a replay of it: FlightReplayer collects
// each accepted edge update's NIS). A consistent filter's NIS has mean = the measurement's
// dof, and its innovations are white: the NIS sequence's autocorrelation at lags >= 1 stays
// inside +-1.96 / sqrt(N). A filter that fuses a correlated error as white noise (e.g. the
// FlightCtrl's slowly wandering attitude) shows a positive autocorrelation at small lags.
#pragma once

#include <vector>

namespace pole_quad {
namespace evaluation {

struct Whiteness {
  int samples = 0;           // finite NIS values
  int dof = 0;               // of each NIS value
  double nis_mean = 0.0;     // expect dof
  double within_band = 0.0;  // fraction below the chi-square quantile at probability
  // autocorrelation[k - 1] at lag k (in samples) of the NIS about its mean.
  std::vector<double> autocorrelation;
  double band = 0.0;     // 1.96 / sqrt(samples): the 95 % band of a white sequence
  int lags_outside = 0;  // lags whose |autocorrelation| exceeds band
};

// nis: one value per step in order; NaN marks a step without an accepted update (no pair
// across it enters the autocorrelation). Throws std::invalid_argument for dof < 1,
// max_lag < 1 or a probability outside (0, 1).
Whiteness innovationWhiteness(const std::vector<double>& nis, int dof, int max_lag,
                              double probability = 0.99);

}  // namespace evaluation
}  // namespace pole_quad
