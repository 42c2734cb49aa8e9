// What the pole line tracker reports per frame: the two edges in the (alpha, beta) form of
// eq. 9 (DESIGN.md), each with the 2x2 covariance the EKF's measurement update (eq. 19)
// uses, the RANSAC support, and the track status; plus the counters of rejections.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <cstdint>

#include "pole_quad/geometry/image_line.h"

namespace pole_quad {
namespace vision {

enum class TrackStatus : std::uint8_t {
  kLost = 0,          // no valid lines this frame (see TrackResult::reason)
  kBootstrapped = 1,  // found by the Hough bootstrap and refined by the tracker this frame
  kTracking = 2,      // tracked from the previous (or predicted) lines
};

enum class RejectReason : std::uint8_t {
  kNone = 0,
  kBadImage,      // empty, not CV_8UC1, or not the camera's size
  kNotFound,      // bootstrap found no pole pair (flat, black, saturated, ambiguous frame)
  kFewInliers,    // an edge's RANSAC support fell below the loss thresholds
  kPairGeometry,  // the two edges stopped being a plausible pole (order, angle, width)
  kBackendError,  // the backend failed (e.g. ViSP threw)
};

// How a frame whose first search failed was recovered within the same frame.
enum class Recovery : std::uint8_t {
  kNone = 0,       // the first search held (or the frame was bootstrapped from LOST)
  kWideSearch,     // a search at max_search_half_length_px around the same centres
  kBandBootstrap,  // the Hough bootstrap in a band around the predicted pair
  kFullBootstrap,  // the Hough bootstrap on the full frame
  // After a loss: the bootstrap found no pair, or one without the width of the caller's
  // expected lines (the filter's), and a search around those lines found the pole.
  kExpectedSearch,
};

const char* toString(TrackStatus status);
const char* toString(RejectReason reason);
const char* toString(Recovery recovery);

struct LineMeasurement {
  geometry::ImageLine line;
  // Covariance of (alpha [rad], beta [px]) from the least-squares fit on the inliers.
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
  int inliers = 0;            // samples on the fitted line
  int samples = 0;            // search lines that fell inside the image
  double inlier_ratio = 0.0;  // inliers / samples
  int sign = 0;               // +1: dark-to-bright left to right (horizontal gradient > 0)
};

struct TrackResult {
  TrackStatus status = TrackStatus::kLost;
  RejectReason reason = RejectReason::kNone;
  std::array<LineMeasurement, 2> lines;  // 0 = left edge, 1 = right edge
  double bootstrap_confidence = 0.0;     // set on kBootstrapped frames, in [0, 1]
  bool used_prediction = false;          // the search was centred on caller-given lines
  bool used_velocity = false;            // ... on the constant-velocity prediction
  int search_half_length_px = 0;         // of the first search (sized by the uncertainty)
  Recovery recovery = Recovery::kNone;
  // On a recovered frame: why its first search failed (kNone otherwise).
  RejectReason recovered_from = RejectReason::kNone;
  bool valid() const { return status != TrackStatus::kLost; }
};

struct TrackerCounters {
  std::uint64_t frames = 0;
  std::uint64_t tracking = 0;
  std::uint64_t bootstrapped = 0;
  std::uint64_t lost = 0;
  std::uint64_t bootstrap_attempts = 0;
  // Rejections, one per lost frame, by reason.
  std::uint64_t rejected_bad_image = 0;
  std::uint64_t rejected_not_found = 0;
  std::uint64_t rejected_few_inliers = 0;
  std::uint64_t rejected_pair_geometry = 0;
  std::uint64_t rejected_backend_error = 0;
  // Frames whose first search failed but were recovered within the frame, by kind; such a
  // frame also counts as tracking (wide search) or bootstrapped (the two bootstraps).
  std::uint64_t recovered_wide_search = 0;
  std::uint64_t recovered_band_bootstrap = 0;
  std::uint64_t recovered_full_bootstrap = 0;
  std::uint64_t recovered_expected_search = 0;  // (a bootstrapped frame)
  std::uint64_t widened_searches = 0;           // first searches wider than search_half_length_px
};

}  // namespace vision
}  // namespace pole_quad
