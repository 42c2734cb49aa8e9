// The interface both tracker backends implement (ours: RansacLineTracker; the reference
// peer: VispLineTracker around ViSP's vpMeLine), so that LineTracker and the nodelet can
// switch between them by a parameter. A backend refines each edge independently; the
// pair checks and the hand-back to the bootstrap live in LineTracker.
#pragma once

#include <array>
#include <memory>
#include <opencv2/core.hpp>
#include <string>

#include "pole_quad/geometry/camera_model.h"
#include "pole_quad/vision/track_result.h"
#include "pole_quad/vision/vision_params.h"

namespace pole_quad {
namespace vision {

struct EdgeEstimate {
  bool ok = false;
  LineMeasurement measurement;
};

class LineTrackerBackend {
 public:
  virtual ~LineTrackerBackend() = default;
  virtual std::string name() const = 0;
  // Starts a track on seed lines (from the bootstrap) with their gradient signs.
  virtual void start(const cv::Mat& image, const std::array<geometry::ImageLine, 2>& seeds,
                     const std::array<int, 2>& signs) = 0;
  // Tracks both edges in a new image, searching around centres (the previous or the
  // predicted lines; a backend may ignore them, see its header).
  virtual void track(const cv::Mat& image, const std::array<geometry::ImageLine, 2>& centres,
                     std::array<EdgeEstimate, 2>* out) = 0;
  // Half length of the search lines of the following track() calls [px] (the tracker sizes
  // it from its prediction's uncertainty); a backend without search lines ignores it.
  virtual void setSearchHalfLength(int /*half_px*/) {}
};

// Backend factory. kVisp without ViSP compiled in returns nullptr; kVisp with a camera whose
// distortion is non-zero throws std::invalid_argument (vpMeLine has no lens model).
std::unique_ptr<LineTrackerBackend> makeBackend(TrackerBackend which, const TrackerParams& params,
                                                const geometry::CameraIntrinsics& camera);

}  // namespace vision
}  // namespace pole_quad
