// The reference peer backend: ViSP's moving-edge line tracker (vpMeLine) on each pole edge,
// behind the same LineTrackerBackend interface as ours so that both can be compared on the
// same frames (--backend visp). vpMeLine keeps its own state between frames and does not
// take a search centre: predicted lines passed to track() are ignored. Only built with
// ViSP (POLE_QUAD_HAVE_VISP).
#pragma once

#include "pole_quad/vision/line_tracker_backend.h"

#ifdef POLE_QUAD_HAVE_VISP
#include <visp3/core/vpImage.h>
#include <visp3/me/vpMe.h>
#include <visp3/me/vpMeLine.h>

#include <memory>

namespace pole_quad {
namespace vision {

class VispLineTracker : public LineTrackerBackend {
 public:
  VispLineTracker(const TrackerParams& params, const geometry::CameraIntrinsics& camera);
  std::string name() const override { return "visp"; }
  void start(const cv::Mat& image, const std::array<geometry::ImageLine, 2>& seeds,
             const std::array<int, 2>& signs) override;
  void track(const cv::Mat& image, const std::array<geometry::ImageLine, 2>& centres,
             std::array<EdgeEstimate, 2>* out) override;

 private:
  void toVisp(const cv::Mat& image);

  TrackerParams params_;
  geometry::CameraIntrinsics camera_;
  vpMe me_;
  vpImage<unsigned char> frame_;
  std::array<std::unique_ptr<vpMeLine>, 2> lines_;
  std::array<int, 2> signs_{{-1, 1}};
};

}  // namespace vision
}  // namespace pole_quad
#endif
