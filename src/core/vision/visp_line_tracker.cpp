#include "pole_quad/vision/visp_line_tracker.h"

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "pole_quad/vision/ransac_line_fit.h"
#include "pole_quad/vision/ransac_line_tracker.h"

namespace pole_quad {
namespace vision {

std::unique_ptr<LineTrackerBackend> makeBackend(TrackerBackend which, const TrackerParams& params,
                                                const geometry::CameraIntrinsics& camera) {
  if (which == TrackerBackend::kRansac)
    return std::unique_ptr<LineTrackerBackend>(new RansacLineTracker(params, camera));
#ifdef POLE_QUAD_HAVE_VISP
  // vpMeLine fits a straight line to its sites in the image as delivered: under a lens it
  // would fit the bowed edge and report a line that is neither the distorted nor the ideal
  // one, and the EKF would fuse it as the ideal line. Refused rather than silently biased.
  if (camera.distortion.any()) {
    throw std::invalid_argument(
        "the visp backend does not model lens distortion (camera_info D is non-zero); use the "
        "ransac backend, or a rectified image with D = 0");
  }
  return std::unique_ptr<LineTrackerBackend>(new VispLineTracker(params, camera));
#else
  return nullptr;
#endif
}

#ifdef POLE_QUAD_HAVE_VISP
VispLineTracker::VispLineTracker(const TrackerParams& params,
                                 const geometry::CameraIntrinsics& camera)
    : params_(params), camera_(camera) {
  // The same budget as ours: +-12 px search, about 60 sites along an edge of the frame's
  // height. Threshold and mask as ViSP's line tutorials use them.
  me_.setRange(static_cast<unsigned int>(params.search_half_length_px));
  me_.setSampleStep(std::max(1.0, (camera.height - 4.0) / std::max(1, params.samples_per_line)));
  me_.setThreshold(15000);
  me_.setMaskSize(5);
  me_.setMaskNumber(180);
  me_.setMu1(0.5);
  me_.setMu2(0.5);
  me_.setPointsToTrack(params.samples_per_line);
}

void VispLineTracker::toVisp(const cv::Mat& image) {
  if (frame_.getRows() != static_cast<unsigned>(image.rows) ||
      frame_.getCols() != static_cast<unsigned>(image.cols))
    frame_.resize(image.rows, image.cols);
  for (int r = 0; r < image.rows; ++r)
    std::memcpy(frame_[r], image.ptr<unsigned char>(r), image.cols);
}

void VispLineTracker::start(const cv::Mat& image, const std::array<geometry::ImageLine, 2>& seeds,
                            const std::array<int, 2>& signs) {
  toVisp(image);
  signs_ = signs;
  const double v0 = camera_.v0;
  for (int i = 0; i < 2; ++i) {
    lines_[i].reset(new vpMeLine);
    lines_[i]->setMe(&me_);
    lines_[i]->setDisplay(vpMeSite::NONE);
    const double top = 0.08 * image.rows, bottom = 0.92 * image.rows;
    const vpImagePoint p1(top, seeds[i].columnAt(top, v0));
    const vpImagePoint p2(bottom, seeds[i].columnAt(bottom, v0));
    try {
      lines_[i]->initTracking(frame_, p1, p2);
    } catch (const vpException&) {
      lines_[i].reset();
    }
  }
}

void VispLineTracker::track(const cv::Mat& image,
                            const std::array<geometry::ImageLine, 2>& /*centres*/,
                            std::array<EdgeEstimate, 2>* out) {
  toVisp(image);
  for (int i = 0; i < 2; ++i) {
    EdgeEstimate& e = (*out)[i];
    e = EdgeEstimate();
    e.measurement.sign = signs_[i];
    e.measurement.samples = params_.samples_per_line;
    if (!lines_[i]) continue;
    try {
      lines_[i]->track(frame_);
    } catch (const vpException&) {
      lines_[i].reset();
      continue;
    }
    // vpMeLine: a i + b j + c = 0 with i the row (v), j the column (u).
    const Eigen::Vector3d l(lines_[i]->getB(), lines_[i]->getA(), lines_[i]->getC());
    geometry::ImageLine line;
    if (!geometry::imageLineFromHomogeneous(l, camera_.v0, &line)) continue;
    // Covariance from the residuals of ViSP's sites about ViSP's line (our LSQ helper on
    // the same sites; the reported line stays ViSP's).
    std::vector<Eigen::Vector2d> pts;
    for (const vpMeSite& s : lines_[i]->getMeList())
      if (s.getState() == vpMeSite::NO_SUPPRESSION) pts.emplace_back(s.jfloat, s.ifloat);
    LineFit fit;
    if (leastSquaresLine(pts, camera_.v0, 0.02, &fit)) e.measurement.covariance = fit.covariance;
    e.measurement.line = line;
    e.measurement.inliers = static_cast<int>(pts.size());
    e.measurement.samples = std::max(e.measurement.samples, e.measurement.inliers);
    e.measurement.inlier_ratio =
        static_cast<double>(e.measurement.inliers) / std::max(1, e.measurement.samples);
    e.ok = e.measurement.inliers >= params_.min_inliers &&
           e.measurement.inlier_ratio >= params_.min_inlier_ratio;
  }
}
#endif

}  // namespace vision
}  // namespace pole_quad
