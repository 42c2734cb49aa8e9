#include "pole_quad/vision/line_tracker.h"

#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "pole_quad/geometry/lens_model.h"

namespace pole_quad {
namespace vision {
namespace {
constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
}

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
      !(lens_map_camera_.distortion.k1 == camera_.distortion.k1 &&
        lens_map_camera_.distortion.k2 == camera_.distortion.k2 &&
        lens_map_camera_.distortion.p1 == camera_.distortion.p1 &&
        lens_map_camera_.distortion.p2 == camera_.distortion.p2 &&
        lens_map_camera_.distortion.k3 == camera_.distortion.k3 &&
        lens_map_camera_.fx == camera_.fx && lens_map_camera_.fy == camera_.fy &&
        lens_map_camera_.u0 == camera_.u0 && lens_map_camera_.v0 == camera_.v0)) {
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
  if (width_px_ > 0.0 && std::abs(width - width_px_) > p.max_width_change_px)
    return RejectReason::kPairGeometry;
  return RejectReason::kNone;
}

TrackResult LineTracker::update(const cv::Mat& image,
                                const std::array<geometry::ImageLine, 2>* predicted) {
  ++counters_.frames;
  if (image.empty() || image.type() != CV_8UC1 || image.cols != camera_.width ||
      image.rows != camera_.height)
    return lose(RejectReason::kBadImage);

  TrackResult result;
  std::array<geometry::ImageLine, 2> centres = lines_;
  bool bootstrapped = false;
  if (!tracking_) {
    ++counters_.bootstrap_attempts;
    // The Hough transform wants straight edges: while lost (only then) it runs on the ideal
    // image, remapped through the lens (~0.2 ms at 320x240), so its lines are the ideal ones.
    last_bootstrap_ = bootstrap_.detect(idealImageForBootstrap(image));
    if (!last_bootstrap_.found) return lose(RejectReason::kNotFound);
    centres = last_bootstrap_.lines;
    width_px_ = 0.0;  // no width history: the bootstrap's own width prior applied
    backend_->start(image, centres, last_bootstrap_.signs);
    signs_ = last_bootstrap_.signs;
    restart_backend_ = false;
    bootstrapped = true;
    result.bootstrap_confidence = last_bootstrap_.confidence;
  } else if (predicted != nullptr && std::isfinite((*predicted)[0].alpha + (*predicted)[0].beta +
                                                   (*predicted)[1].alpha + (*predicted)[1].beta)) {
    centres = *predicted;
    result.used_prediction = true;
  }

  if (restart_backend_) {
    // New parameters while tracking: seed the new backend on the lines it takes over.
    backend_->start(image, lines_, signs_);
    restart_backend_ = false;
  }
  std::array<EdgeEstimate, 2> edges;
  try {
    backend_->track(image, centres, &edges);
  } catch (const std::exception&) {
    return lose(RejectReason::kBackendError);
  }
  const RejectReason why = checkPair(edges);
  if (why != RejectReason::kNone) return lose(why);

  for (int i = 0; i < 2; ++i) {
    result.lines[i] = edges[i].measurement;
    lines_[i] = edges[i].measurement.line;
  }
  width_px_ = lines_[1].beta - lines_[0].beta;
  tracking_ = true;
  result.status = bootstrapped ? TrackStatus::kBootstrapped : TrackStatus::kTracking;
  ++(bootstrapped ? counters_.bootstrapped : counters_.tracking);
  last_ = result;
  return result;
}

}  // namespace vision
}  // namespace pole_quad
