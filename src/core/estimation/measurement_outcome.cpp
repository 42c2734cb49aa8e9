#include "pole_quad/estimation/measurement_outcome.h"
#include "pole_quad/util/enum_name.h"

#include <array>
#include <sstream>

namespace pole_quad {
namespace estimation {

const char* outcomeName(Outcome o) {
  static constexpr std::array kNames = {"accepted", "not_initialized", "non_finite", "stale",
                                        "gated",    "out_of_range",    "no_view"};
  static_assert(kNames.size() == util::enumCount(Outcome::kNoView), "a name per enumerator");
  return util::enumName(o, kNames);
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
