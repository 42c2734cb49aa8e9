#include "pole_quad/estimation/measurement_outcome.h"

#include <sstream>

namespace pole_quad {
namespace estimation {

const char* outcomeName(Outcome o) {
  switch (o) {
    case Outcome::kAccepted:
      return "accepted";
    case Outcome::kNotInitialized:
      return "not_initialized";
    case Outcome::kNonFinite:
      return "non_finite";
    case Outcome::kStale:
      return "stale";
    case Outcome::kGated:
      return "gated";
    case Outcome::kOutOfRange:
      return "out_of_range";
    case Outcome::kNoView:
      return "no_view";
    case Outcome::kCount:
      break;
  }
  return "unknown";
}

std::uint64_t OutcomeCounters::rejected() const {
  std::uint64_t n = 0;
  for (int i = 1; i < static_cast<int>(Outcome::kCount); ++i) n += counts_[i];
  return n;
}

std::string OutcomeCounters::summary() const {
  std::ostringstream s;
  for (int i = 0; i < static_cast<int>(Outcome::kCount); ++i) {
    if (counts_[i] == 0) continue;
    if (s.tellp() > 0) s << ' ';
    s << outcomeName(static_cast<Outcome>(i)) << '=' << counts_[i];
  }
  return s.str();
}

}  // namespace estimation
}  // namespace pole_quad
