#include "pole_quad/vision/line_tracker.h"

#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "pole_quad/geometry/lens_model.h"

namespace pole_quad {
namespace vision {
namespace {
constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
// A re-bootstrapped pair may subtend the predicted angle +- this fraction (and
// max_width_change_px): 10 % of the range, twice the filter's coasted range error.
constexpr double kRelockWidthTolerance = 0.1;
}  // namespace

const char* toString(TrackStatus s) {
  switch (s) {
    case TrackStatus::kLost:
      return "LOST";
    case TrackStatus::kBootstrapped:
      return "BOOTSTRAPPED";
    case TrackStatus::kTracking:
      return "TRACKING";
  }
  return "?";
}

const char* toString(RejectReason r) {
  switch (r) {
    case RejectReason::kNone:
      return "none";
    case RejectReason::kBadImage:
      return "bad_image";
    case RejectReason::kNotFound:
      return "not_found";
    case RejectReason::kFewInliers:
      return "few_inliers";
    case RejectReason::kPairGeometry:
      return "pair_geometry";
    case RejectReason::kBackendError:
      return "backend_error";
  }
  return "?";
}

const char* toString(Recovery r) {
  switch (r) {
    case Recovery::kNone:
      return "none";
    case Recovery::kWideSearch:
      return "wide_search";
    case Recovery::kBandBootstrap:
      return "band_bootstrap";
    case Recovery::kFullBootstrap:
      return "full_bootstrap";
    case Recovery::kExpectedSearch:
      return "expected_search";
  }
  return "?";
}

LineTracker::LineTracker(const VisionParams& params, const geometry::CameraIntrinsics& camera,
                         double pole_diameter_m)
    : params_(params),
      camera_(camera),
      pole_diameter_m_(pole_diameter_m),
      bootstrap_(params.bootstrap, camera, pole_diameter_m),
      backend_(makeBackend(params.backend, params.tracker, camera)) {
  if (!camera.valid()) throw std::invalid_argument("LineTracker: invalid camera intrinsics");
  if (!backend_)
    throw std::invalid_argument("LineTracker: backend 'visp' requested but ViSP is not built in");
}

void LineTracker::reset() { tracking_ = false; }

void LineTracker::setParams(const VisionParams& params) {
  if (params.backend != params_.backend) {
    throw std::invalid_argument("LineTracker::setParams: the backend cannot change in flight");
  }
  std::unique_ptr<LineTrackerBackend> backend =
      makeBackend(params.backend, params.tracker, camera_);
  if (!backend) throw std::invalid_argument("LineTracker::setParams: backend not available");
  bootstrap_ = PoleBootstrap(params.bootstrap, camera_, pole_diameter_m_);
  backend_ = std::move(backend);
  params_ = params;
  restart_backend_ = tracking_;
}

const cv::Mat& LineTracker::idealImageForBootstrap(const cv::Mat& image) {
  if (!camera_.distortion.any()) return image;
  if (lens_map_x_.rows != camera_.height || lens_map_x_.cols != camera_.width ||
      lens_map_camera_ != camera_) {
    // Each ideal pixel samples the delivered image where the lens put it.
    lens_map_x_.create(camera_.height, camera_.width, CV_32FC1);
    lens_map_y_.create(camera_.height, camera_.width, CV_32FC1);
    for (int v = 0; v < camera_.height; ++v) {
      for (int u = 0; u < camera_.width; ++u) {
        const Eigen::Vector2d d = geometry::distortPixel(camera_, Eigen::Vector2d(u, v));
        lens_map_x_.at<float>(v, u) = static_cast<float>(d.x());
        lens_map_y_.at<float>(v, u) = static_cast<float>(d.y());
      }
    }
    lens_map_camera_ = camera_;
  }
  cv::remap(image, ideal_image_, lens_map_x_, lens_map_y_, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  return ideal_image_;
}

void LineTracker::setCamera(const geometry::CameraIntrinsics& camera) {
  if (!camera.valid()) throw std::invalid_argument("LineTracker::setCamera: invalid camera");
  const geometry::CameraIntrinsics old = camera_;
  camera_ = camera;
  try {
    setParams(params_);
  } catch (...) {
    camera_ = old;
    throw;
  }
  // The width history is in the old calibration's pixels; the lines are kept as search centres.
  width_px_ = 0.0;
}

TrackResult LineTracker::lose(RejectReason reason) {
  TrackResult r;
  r.status = TrackStatus::kLost;
  r.reason = reason;
  ++counters_.lost;
  switch (reason) {
    case RejectReason::kBadImage:
      ++counters_.rejected_bad_image;
      break;
    case RejectReason::kNotFound:
      ++counters_.rejected_not_found;
      break;
    case RejectReason::kFewInliers:
      ++counters_.rejected_few_inliers;
      break;
    case RejectReason::kPairGeometry:
      ++counters_.rejected_pair_geometry;
      break;
    case RejectReason::kBackendError:
    case RejectReason::kNone:
      ++counters_.rejected_backend_error;
      break;
  }
  if (reason != RejectReason::kBadImage) tracking_ = false;
  last_ = r;
  return r;
}

double LineTracker::angularWidth(double left_px, double right_px) const {
  return camera_.fx * (std::atan((right_px - camera_.u0) / camera_.fx) -
                       std::atan((left_px - camera_.u0) / camera_.fx));
}

RejectReason LineTracker::checkPair(const std::array<EdgeEstimate, 2>& e) const {
  for (const auto& x : e)
    if (!x.ok) return RejectReason::kFewInliers;
  const auto& l = e[0].measurement.line;
  const auto& r = e[1].measurement.line;
  const TrackerParams& p = params_.tracker;
  if (!std::isfinite(l.alpha + l.beta + r.alpha + r.beta)) return RejectReason::kFewInliers;
  if (std::abs(l.alpha) > p.max_line_angle_deg * kDegToRad ||
      std::abs(r.alpha) > p.max_line_angle_deg * kDegToRad ||
      std::abs(l.alpha - r.alpha) > p.max_pair_angle_deg * kDegToRad)
    return RejectReason::kPairGeometry;
  const double width = r.beta - l.beta;
  if (width < p.min_width_px) return RejectReason::kPairGeometry;
  if (width_px_ > 0.0) {
    // After a jump (a recovery by the bootstrap) the pole may sit elsewhere in the image,
    // where the same pole spans more pixels: compare the angle it subtends instead (in
    // pixels at the principal point), which a rotation of the camera leaves unchanged.
    const double change =
        compare_angular_width_
            ? std::abs(angularWidth(l.beta, r.beta) - angularWidth(lines_[0].beta, lines_[1].beta))
            : std::abs(width - width_px_);
    if (change > p.max_width_change_px) return RejectReason::kPairGeometry;
  }
  return RejectReason::kNone;
}

RejectReason LineTracker::trackAt(const cv::Mat& image,
                                  const std::array<geometry::ImageLine, 2>& centres, int half_px,
                                  std::array<EdgeEstimate, 2>* edges) {
  backend_->setSearchHalfLength(half_px);
  try {
    backend_->track(image, centres, edges);
  } catch (const std::exception&) {
    return RejectReason::kBackendError;
  }
  return checkPair(*edges);
}

RejectReason LineTracker::bootstrapAt(const cv::Mat& image, cv::Range cols,
                                      const std::array<int, 2>* signs,
                                      std::array<EdgeEstimate, 2>* edges) {
  ++counters_.bootstrap_attempts;
  // The Hough transform wants straight edges: on bootstraps (only) it runs on the ideal image,
  // remapped through the lens (~0.2 ms at 320x240), so its lines are the ideal ones.
  last_bootstrap_ = bootstrap_.detect(idealImageForBootstrap(image), cols, signs);
  if (!last_bootstrap_.found) return RejectReason::kNotFound;
  backend_->start(image, last_bootstrap_.lines, last_bootstrap_.signs);
  signs_ = last_bootstrap_.signs;
  restart_backend_ = false;
  return trackAt(image, last_bootstrap_.lines, params_.tracker.search_half_length_px, edges);
}

std::array<geometry::ImageLine, 2> LineTracker::ownCentres(bool* used_velocity) const {
  std::array<geometry::ImageLine, 2> centres = lines_;
  *used_velocity = params_.tracker.constant_velocity_prediction && have_velocity_;
  if (*used_velocity) {
    for (int i = 0; i < 2; ++i) {
      centres[i].alpha = 2.0 * lines_[i].alpha - prev_lines_[i].alpha;
      centres[i].beta = 2.0 * lines_[i].beta - prev_lines_[i].beta;
    }
  }
  return centres;
}

cv::Range LineTracker::nextSearchColumns() const {
  // Only the ransac backend's reads are known column by column: its search lines along the
  // ideal image's rows; a lens bends them, a restarted backend is seeded on the whole image.
  if (!tracking_ || restart_backend_ || params_.backend != TrackerBackend::kRansac ||
      camera_.distortion.any())
    return cv::Range::all();
  bool used_velocity = false;
  const std::array<geometry::ImageLine, 2> centres = ownCentres(&used_velocity);
  // The first search around the centres, plus the rounding of the centre column and the 3x3
  // Sobel kernel's neighbours, at the first and last sample rows (a straight line's extremes).
  const int reach = searchHalfLength() + 3;
  double lo = camera_.width, hi = -1.0;
  for (const auto& c : centres) {
    for (double v : {2.0, camera_.height - 3.0}) {
      const double u = c.columnAt(v, camera_.v0);
      if (!std::isfinite(u)) return cv::Range::all();
      lo = std::min(lo, u);
      hi = std::max(hi, u);
    }
  }
  const int a = std::max(0, static_cast<int>(std::floor(lo)) - reach);
  const int b = std::min(camera_.width, static_cast<int>(std::ceil(hi)) + reach + 1);
  return b > a ? cv::Range(a, b) : cv::Range(0, 0);
}

int LineTracker::searchHalfLength() const {
  const TrackerParams& p = params_.tracker;
  const double sigma = std::sqrt(std::max(centre_error2_[0], centre_error2_[1]));
  const double want = std::ceil(p.search_sigma_factor * sigma);
  const int cap = std::max(p.search_half_length_px, p.max_search_half_length_px);
  if (!(want > p.search_half_length_px)) return p.search_half_length_px;
  return want >= cap ? cap : static_cast<int>(want);
}

TrackResult LineTracker::accept(const std::array<EdgeEstimate, 2>& edges,
                                const std::array<geometry::ImageLine, 2>& centres,
                                bool was_tracking, TrackResult result) {
  // The running error weighs the last few frames: it follows a burst of fast motion within
  // a handful of frames and forgets it about as fast. A single error beyond the widest
  // search is counted as that (a recovery from far away says little about the next frame).
  constexpr double kErrorWeight = 0.3;
  const double half_height = 0.5 * camera_.height;
  const double cap =
      std::max(params_.tracker.search_half_length_px, params_.tracker.max_search_half_length_px);
  for (int i = 0; i < 2; ++i) {
    const geometry::ImageLine& m = edges[i].measurement.line;
    result.lines[i] = edges[i].measurement;
    if (was_tracking) {
      const double e =
          std::min(cap, std::abs(m.beta - centres[i].beta) +
                            half_height * std::abs(std::tan(m.alpha) - std::tan(centres[i].alpha)));
      centre_error2_[i] += kErrorWeight * (e * e - centre_error2_[i]);
    } else {
      centre_error2_[i] = 0.0;
    }
    prev_lines_[i] = lines_[i];
    lines_[i] = m;
  }
  // A bootstrap recovery follows a jump (dropped frames, a jolt): the difference to the
  // previous lines is no velocity; the next frame searches around these lines, as wide as
  // the error just seen.
  have_velocity_ = was_tracking && result.status != TrackStatus::kBootstrapped;
  width_px_ = lines_[1].beta - lines_[0].beta;
  accepted_signs_ = signs_;
  tracking_ = true;
  ++(result.status == TrackStatus::kBootstrapped ? counters_.bootstrapped : counters_.tracking);
  switch (result.recovery) {
    case Recovery::kWideSearch:
      ++counters_.recovered_wide_search;
      break;
    case Recovery::kBandBootstrap:
      ++counters_.recovered_band_bootstrap;
      break;
    case Recovery::kFullBootstrap:
      ++counters_.recovered_full_bootstrap;
      break;
    case Recovery::kExpectedSearch:
      ++counters_.recovered_expected_search;
      break;
    case Recovery::kNone:
      break;
  }
  last_ = result;
  return result;
}

TrackResult LineTracker::update(const cv::Mat& image,
                                const std::array<geometry::ImageLine, 2>* predicted,
                                const std::array<geometry::ImageLine, 2>* expected) {
  ++counters_.frames;
  if (image.empty() || image.type() != CV_8UC1 || image.cols != camera_.width ||
      image.rows != camera_.height)
    return lose(RejectReason::kBadImage);

  TrackResult result;
  std::array<EdgeEstimate, 2> edges;
  const TrackerParams& p = params_.tracker;
  const auto finite = [](const std::array<geometry::ImageLine, 2>* l) {
    return l != nullptr &&
           std::isfinite((*l)[0].alpha + (*l)[0].beta + (*l)[1].alpha + (*l)[1].beta);
  };
  const bool have_prediction = finite(predicted);
  const std::array<geometry::ImageLine, 2>* guard =
      have_prediction ? predicted : (finite(expected) ? expected : nullptr);
  if (!tracking_) {
    width_px_ = 0.0;  // no width history: the bootstrap's own width prior applied
    const RejectReason why = bootstrapAt(image, cv::Range::all(), nullptr, &edges);
    // The false-lock guard: a look-alike edge beside the pole (a cable, a shadow: the SIL's
    // distractor_edge) that took the track away also offers the bootstrap a wider pair, which
    // reads as a pole nearer by the width ratio, or spoils its pair search altogether. While
    // the caller still predicts the pair (the filter coasting on the IMU), a bootstrapped pair
    // must subtend the predicted angle; the filter's coasted range is off by ~5 % after 1 s
    // (0.06 m/s), the pair with the band by 25 % or more. A refused or missing pair is no reason
    // to stay blind while the filter says where the pole is: the tracker's own search around
    // the filter's lines (a look-alike edge beside the pole lies outside a search that starts
    // on the pole's edge) is tried, under the same width check.
    if (guard == nullptr) {
      if (why != RejectReason::kNone) return lose(why);
    } else {
      const double want = angularWidth((*guard)[0].beta, (*guard)[1].beta);
      const auto width_off = [&](const std::array<EdgeEstimate, 2>& e) {
        return std::abs(angularWidth(e[0].measurement.line.beta, e[1].measurement.line.beta) -
                        want) > p.max_width_change_px + kRelockWidthTolerance * want;
      };
      if (why != RejectReason::kNone || width_off(edges)) {
        const RejectReason refused = why != RejectReason::kNone ? why : RejectReason::kPairGeometry;
        // With the polarity of the pole's own edges: the bootstrap's pair may have taken a
        // look-alike edge of the other sign (a dark band's near side).
        if (accepted_signs_[0] == 0 || accepted_signs_[1] == 0) return lose(refused);
        backend_->start(image, *guard, accepted_signs_);
        signs_ = accepted_signs_;
        if (trackAt(image, *guard, p.search_half_length_px, &edges) != RejectReason::kNone ||
            width_off(edges))
          return lose(refused);
        result.recovery = Recovery::kExpectedSearch;
      }
    }
    result.status = TrackStatus::kBootstrapped;
    // (no confidence of the bootstrap's for a pair it did not find)
    result.bootstrap_confidence =
        result.recovery == Recovery::kExpectedSearch ? 0.0 : last_bootstrap_.confidence;
    result.search_half_length_px = p.search_half_length_px;
    return accept(edges, last_bootstrap_.lines, false, result);
  }

  std::array<geometry::ImageLine, 2> centres = lines_;
  if (have_prediction) {
    centres = *predicted;
    result.used_prediction = true;
  } else {
    centres = ownCentres(&result.used_velocity);
  }

  if (restart_backend_) {
    // New parameters while tracking: seed the new backend on the lines it takes over.
    backend_->start(image, lines_, signs_);
    restart_backend_ = false;
  }
  const int half = searchHalfLength();
  result.search_half_length_px = half;
  if (half > p.search_half_length_px) ++counters_.widened_searches;
  result.status = TrackStatus::kTracking;
  const RejectReason why = trackAt(image, centres, half, &edges);
  if (why == RejectReason::kNone) return accept(edges, centres, true, result);
  if (!p.recover_in_frame || why == RejectReason::kBackendError) return lose(why);
  if (before_recovery_) before_recovery_();  // the recoveries read beyond nextSearchColumns()
  result.recovered_from = why;

  // 1. The same centres, the widest search (only a backend with search lines gains by it).
  const int wide = std::max(p.search_half_length_px, p.max_search_half_length_px);
  if (params_.backend == TrackerBackend::kRansac && wide > half &&
      trackAt(image, centres, wide, &edges) == RejectReason::kNone) {
    result.recovery = Recovery::kWideSearch;
    return accept(edges, centres, true, result);
  }
  result.status = TrackStatus::kBootstrapped;
  // 2. The bootstrap in a band around the predicted pair, for the track's polarity and
  // width (the width history is kept for the pair check).
  const std::array<int, 2> signs = signs_;
  compare_angular_width_ = true;
  if (p.recovery_band_px > 0) {
    double lo = camera_.width, hi = 0.0;
    for (const auto& c : centres)
      for (double v : {0.0, camera_.height - 1.0}) {
        const double u = c.columnAt(v, camera_.v0);
        if (std::isfinite(u)) lo = std::min(lo, u), hi = std::max(hi, u);
      }
    const int a = static_cast<int>(std::floor(std::max(-1.0, lo - p.recovery_band_px)));
    const int b =
        static_cast<int>(std::ceil(std::min(camera_.width + 1.0, hi + p.recovery_band_px)));
    if (b > a && a < camera_.width && b > 0 &&
        bootstrapAt(image, cv::Range(std::max(0, a), std::min(camera_.width, b + 1)), &signs,
                    &edges) == RejectReason::kNone) {
      compare_angular_width_ = false;
      result.recovery = Recovery::kBandBootstrap;
      result.bootstrap_confidence = last_bootstrap_.confidence;
      return accept(edges, centres, true, result);
    }
  }
  // 3. The bootstrap on the full frame, still for the track's polarity and width: a pair
  // that only the bootstrap's own priors accept (a neighbouring pole taken with ours) waits
  // for the next frame's unconstrained bootstrap, as after any loss.
  if (bootstrapAt(image, cv::Range::all(), &signs, &edges) == RejectReason::kNone) {
    compare_angular_width_ = false;
    result.recovery = Recovery::kFullBootstrap;
    result.bootstrap_confidence = last_bootstrap_.confidence;
    return accept(edges, centres, true, result);
  }
  compare_angular_width_ = false;
  return lose(why);
}

}  // namespace vision
}  // namespace pole_quad
