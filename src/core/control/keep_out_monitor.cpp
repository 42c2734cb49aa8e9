#include "pole_quad/control/keep_out_monitor.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "pole_quad/util/enum_name.h"

namespace pole_quad {
namespace control {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

const char* keepOutBreachName(KeepOutBreach b) {
  static constexpr std::array kNames = {"none", "edges_range", "filter_range", "closing_speed",
                                        "disagreement"};
  static_assert(kNames.size() == util::enumCount(KeepOutBreach::kDisagreement),
                "a name per enumerator");
  return util::enumName(b, kNames);
}

KeepOutMonitor::KeepOutMonitor(const KeepOutParams& p, const geometry::CameraIntrinsics& camera,
                               double pole_diameter_m)
    : params_(p), camera_(camera), diameter_m_(pole_diameter_m) {
  reset();
}

void KeepOutMonitor::setGeometry(const geometry::CameraIntrinsics& camera, double pole_diameter_m) {
  // The controller re-sends the calibration with every camera_info (one per image): resetting
  // on each would leave one frame of history, and the closing-speed and disagreement checks
  // could never trip.
  if (camera == camera_ && pole_diameter_m == diameter_m_) return;
  camera_ = camera;
  diameter_m_ = pole_diameter_m;
  reset();
}

void KeepOutMonitor::reset() {
  history_.clear();
  edges_range_m_ = edges_stamp_s_ = closing_mps_ = disagreement_m_ = kNaN;
  disagreeing_ = false;
}

double KeepOutMonitor::rangeFromEdges(const geometry::CameraIntrinsics& camera,
                                      double pole_diameter_m, const geometry::ImageLine& left,
                                      const geometry::ImageLine& right) {
  // Each image line back-projects to the plane through the camera centre with normal K^T l.
  // Both planes contain the (vertical) pole direction, so the angle between them is the angle
  // the pole subtends in the horizontal plane whatever the attitude: 2 asin(R / d).
  const Eigen::Matrix3d Kt = camera.K().transpose();
  const Eigen::Vector3d n0 = Kt * left.homogeneous(camera.v0);
  const Eigen::Vector3d n1 = Kt * right.homogeneous(camera.v0);
  const double norms = n0.norm() * n1.norm();
  if (!(std::isfinite(norms) && norms > 0.0) || !(pole_diameter_m > 0.0)) return kNaN;
  const double c = std::min(1.0, std::abs(n0.dot(n1)) / norms);
  const double angle = std::acos(c);  // in [0, pi/2]: the planes' acute angle
  const double half = 0.5 * angle;
  if (!(half > 1e-6) || half >= 0.25 * M_PI) return kNaN;  // one plane; or inside 1.41 R
  return 0.5 * pole_diameter_m / std::sin(half);
}

bool KeepOutMonitor::onEdges(double stamp_s, const std::array<geometry::ImageLine, 2>& lines) {
  const double r = rangeFromEdges(camera_, diameter_m_, lines[0], lines[1]);
  if (!std::isfinite(stamp_s) || !std::isfinite(r)) {
    ++counters_.edges_refused;
    return false;
  }
  ++counters_.edges;
  if (!history_.empty() && stamp_s <= history_.back().first) history_.clear();
  history_.emplace_back(stamp_s, r);
  while (!history_.empty() && history_.front().first < stamp_s - params_.closing_window_s) {
    history_.pop_front();
  }
  edges_range_m_ = r;
  edges_stamp_s_ = stamp_s;
  // The median of the pairwise slopes over the window (Theil-Sen): a per-frame difference of a
  // range with ~1 cm noise is ~1 m/s of noise at 100 Hz, and a least-squares fit is moved by a
  // single frame whose edge jumped; the median ignores up to 29% of such frames.
  // Only over a full window: five frames of 1 cm noise 40 ms apart give slopes of 0.5 m/s.
  closing_mps_ = kNaN;
  const double span = history_.back().first - history_.front().first;
  if (history_.size() >= 5 && span >= 0.75 * params_.closing_window_s) {
    slopes_.clear();
    for (std::size_t a = 0; a < history_.size(); ++a) {
      for (std::size_t b = a + 1; b < history_.size(); ++b) {
        const double dt = history_[b].first - history_[a].first;
        if (dt > 0.0) slopes_.push_back((history_[b].second - history_[a].second) / dt);
      }
    }
    if (!slopes_.empty()) {
      const auto mid = slopes_.begin() + slopes_.size() / 2;
      std::nth_element(slopes_.begin(), mid, slopes_.end());
      closing_mps_ = -*mid;
    }
  }
  return true;
}

void KeepOutMonitor::onLost(double stamp_s) {
  (void)stamp_s;
  history_.clear();
  edges_range_m_ = closing_mps_ = kNaN;
}

bool KeepOutMonitor::edgesFresh(double stamp_s) const {
  return std::isfinite(edges_range_m_) &&
         std::abs(stamp_s - edges_stamp_s_) <= params_.lines_timeout_s;
}

KeepOutBreach KeepOutMonitor::check(double stamp_s, double filter_range_m) {
  if (!params_.enabled) return KeepOutBreach::kNone;
  ++counters_.checks;
  const bool fresh = edgesFresh(stamp_s);
  disagreement_m_ = kNaN;
  if (fresh && edges_range_m_ < params_.min_range_m) {
    ++counters_.edges_range;
    return KeepOutBreach::kEdgesRange;
  }
  if (std::isfinite(filter_range_m) && filter_range_m < params_.min_range_m) {
    ++counters_.filter_range;
    return KeepOutBreach::kFilterRange;
  }
  if (fresh && std::isfinite(closing_mps_) && closing_mps_ > params_.max_closing_speed_mps &&
      edges_range_m_ < params_.min_range_m + params_.closing_guard_m) {
    ++counters_.closing_speed;
    return KeepOutBreach::kClosingSpeed;
  }
  if (fresh && std::isfinite(filter_range_m)) {
    disagreement_m_ = edges_range_m_ - filter_range_m;
    const double limit =
        params_.max_disagreement_m + params_.max_disagreement_ratio * filter_range_m;
    if (std::abs(disagreement_m_) > limit) {
      if (!disagreeing_) {
        disagreeing_ = true;
        disagree_since_s_ = stamp_s;
      }
      if (stamp_s - disagree_since_s_ >= params_.disagreement_persist_s - 1e-9) {
        ++counters_.disagreement;
        return KeepOutBreach::kDisagreement;
      }
      return KeepOutBreach::kNone;
    }
  }
  // Only an agreeing comparison ends a disagreement: no edges or no filter range is no evidence.
  if (std::isfinite(disagreement_m_)) disagreeing_ = false;
  return KeepOutBreach::kNone;
}

}  // namespace control
}  // namespace pole_quad
