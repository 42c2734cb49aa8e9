// What happened to each measurement offered to a filter, counted by reason, so that
// a rejection is never silent (diagnostics publish these counters).
#pragma once

#include <array>
#include <cstdint>
#include <string>

namespace pole_quad {
namespace estimation {

enum class Outcome : int {
  kAccepted = 0,
  kNotInitialized,  // the filter has no state yet
  kNonFinite,       // NaN or Inf in the measurement, its covariance or the input
  kStale,           // stamped before the filter's current time (see horizontal_ekf.h)
  kGated,           // normalised innovation beyond the chi-square gate
  kOutOfRange,      // physically impossible value (sonar beyond its range, dt too large)
  kNoView,          // the model cannot predict it (camera inside or facing away from the pole)
  kCount
};

const char* outcomeName(Outcome o);

class OutcomeCounters {
 public:
  void add(Outcome o) { ++counts_[static_cast<int>(o)]; }
  std::uint64_t count(Outcome o) const { return counts_[static_cast<int>(o)]; }
  std::uint64_t rejected() const;  // everything but kAccepted
  void reset() { counts_.fill(0); }
  void merge(const OutcomeCounters& other) {
    for (size_t i = 0; i < counts_.size(); ++i) counts_[i] += other.counts_[i];
  }
  // "accepted=10 gated=2 ..." with the non-zero entries only.
  std::string summary() const;

 private:
  std::array<std::uint64_t, static_cast<int>(Outcome::kCount)> counts_{};
};

}  // namespace estimation
}  // namespace pole_quad
