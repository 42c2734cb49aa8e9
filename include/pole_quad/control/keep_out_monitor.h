// The keep-out monitor: a check on the closest approach to the pole that does not go through the
// horizontal EKF. Its range comes from the current frame's two edges alone (the angle between
// the two planes through the camera centre tangent to the pole, 2 asin(R / d); no sonar, no
// attitude, no filter state), is compared with limits on range and closing speed, and with the
// filter's range. A breach or a persistent disagreement is a fault the servo cycle answers with a
// latched hand-back. ROS-free; time passed in [s].
//
// What it cannot see: the range from the edges scales with the configured pole diameter exactly
// as the filter's does (both read the EKF's pole_diameter_m), so a wrong diameter moves both
// together and never shows as a disagreement (docs/safety.md: the pre-flight range check).
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <utility>
#include <vector>

#include "pole_quad/control/control_params.h"
#include "pole_quad/geometry/camera_model.h"
#include "pole_quad/geometry/image_line.h"

namespace pole_quad {
namespace control {

enum class KeepOutBreach : std::uint8_t {
  kNone = 0,
  kEdgesRange,    // the edges' range below keep_out/min_range_m
  kFilterRange,   // the filter's range below it
  kClosingSpeed,  // the edges' range shrinking faster than keep_out/max_closing_speed_mps
  kDisagreement,  // edges and filter apart beyond the limit for disagreement_persist_s
};
const char* keepOutBreachName(KeepOutBreach b);

struct KeepOutCounters {
  std::uint64_t edges = 0;          // edge pairs that gave a range
  std::uint64_t edges_refused = 0;  // non-finite, parallel-through-the-centre or too wide
  std::uint64_t checks = 0;
  std::uint64_t edges_range = 0, filter_range = 0, closing_speed = 0, disagreement = 0;
  std::uint64_t breaches() const {
    return edges_range + filter_range + closing_speed + disagreement;
  }
};

class KeepOutMonitor {
 public:
  explicit KeepOutMonitor(const KeepOutParams& p = KeepOutParams(),
                          const geometry::CameraIntrinsics& camera = geometry::CameraIntrinsics(),
                          double pole_diameter_m = 0.15);
  void setParams(const KeepOutParams& p) { params_ = p; }
  // The pole and camera as the EKF has them (its pole_diameter_m and camera/*). The same
  // intrinsics (K, size, distortion) and diameter again keep the edge history (the controller
  // re-sends them with every camera_info); any change clears it (reset()).
  void setGeometry(const geometry::CameraIntrinsics& camera, double pole_diameter_m);
  const KeepOutParams& params() const { return params_; }

  // The horizontal range from the camera centre to the pole axis that two image edges give;
  // NaN when they give none (non-finite, the same plane, or the pole as wide as 90 deg).
  static double rangeFromEdges(const geometry::CameraIntrinsics& camera, double pole_diameter_m,
                               const geometry::ImageLine& left, const geometry::ImageLine& right);

  // The tracker's two edges of the frame exposed at stamp_s; false (counted) when they give no
  // range. A stamp at or before the previous one restarts the closing-speed fit.
  bool onEdges(double stamp_s, const std::array<geometry::ImageLine, 2>& lines);
  // The tracker lost the pole: no current range (the filter's range is still checked).
  void onLost(double stamp_s);
  // Forget the history (a fresh enable).
  void reset();

  // One check at a controller cycle at stamp_s with the filter's range (NaN: none). The
  // edges count only within lines_timeout_s of stamp_s.
  KeepOutBreach check(double stamp_s, double filter_range_m);

  double edgesRange() const { return edges_range_m_; }  // latest, NaN when none
  double edgesStamp() const { return edges_stamp_s_; }
  // > 0 towards the pole (the median pairwise slope over closing_window_s), NaN: less than
  // 3/4 of the window or 5 frames since the edges (re)appeared
  double closingSpeed() const { return closing_mps_; }
  double lastDisagreement() const { return disagreement_m_; }  // edges - filter, NaN: none
  bool edgesFresh(double stamp_s) const;
  const KeepOutCounters& counters() const { return counters_; }

 private:
  KeepOutParams params_;
  geometry::CameraIntrinsics camera_;
  double diameter_m_;
  std::deque<std::pair<double, double>> history_;  // (stamp, edges' range) in the window
  std::vector<double> slopes_;                     // scratch of the fit
  double edges_range_m_, edges_stamp_s_;
  double closing_mps_;
  double disagreement_m_;
  bool disagreeing_ = false;
  double disagree_since_s_ = 0.0;
  KeepOutCounters counters_;
};

}  // namespace control
}  // namespace pole_quad
