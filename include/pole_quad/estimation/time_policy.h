// The filters' one policy for time (shared by the horizontal EKF and the altitude KF): a
// state lives at one time; a step forwards is accepted up to a maximum gap; anything
// stamped before the state's time is refused as stale, never applied as current.
#pragma once

#include "pole_quad/estimation/measurement_outcome.h"

namespace pole_quad {
namespace estimation {

// Stamps closer than this are the same instant (they arrive as ROS times) [s].
constexpr double kSameTimeS = 1e-6;

// The outcome of moving a filter from its time by dt_s with inputs that are `finite`.
inline Outcome classifyTimeStep(bool initialized, bool finite, double dt_s, double max_dt_s) {
  if (!initialized) return Outcome::kNotInitialized;
  if (!finite || !(dt_s == dt_s)) return Outcome::kNonFinite;
  if (dt_s < -kSameTimeS) return Outcome::kStale;
  if (dt_s > max_dt_s) return Outcome::kOutOfRange;
  return Outcome::kAccepted;
}

}  // namespace estimation
}  // namespace pole_quad
