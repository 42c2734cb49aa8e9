// A wide lens for the synthetic camera, as a post-process of the ideal renderer (PoleRenderer
// stays a pinhole): the scene is rendered by a pinhole camera with the same focal lengths on a
// canvas large enough for every ideal point the distorted image sees, then resampled through
// the plumb_bob model of geometry/lens_model.h into the camera's own size. The truth lines stay
// the ideal image's (the tracker's output space), shifted to the camera's principal point.
#pragma once

#include <opencv2/core.hpp>
#include <random>

#include "pole_quad/geometry/camera_model.h"
#include "pole_quad/geometry/image_line.h"
#include "pole_quad/sim/pole_renderer.h"

namespace pole_quad {
namespace sim {

class LensPostProcess {
 public:
  // camera: the camera to imitate, its distortion included (none: apply() copies).
  explicit LensPostProcess(const geometry::CameraIntrinsics& camera);

  // The pinhole camera to render with (no distortion; larger canvas, shifted principal point).
  const geometry::CameraIntrinsics& renderCamera() const { return render_camera_; }
  const geometry::CameraIntrinsics& camera() const { return camera_; }

  // Ideal image of renderCamera()'s size -> the distorted image of camera()'s size (bilinear).
  // Pixels beyond the model's fold (no unique ideal point: far corners of a strong barrel lens)
  // are black, as a vignetted corner.
  void apply(const cv::Mat& ideal, cv::Mat* distorted) const;
  // A line of renderCamera()'s image as the same line of camera()'s ideal image.
  geometry::ImageLine toCameraLine(const geometry::ImageLine& render_line) const;
  int pixelsBeyondFold() const { return beyond_fold_; }

 private:
  geometry::CameraIntrinsics camera_, render_camera_;
  cv::Mat map_x_, map_y_;  // CV_32FC1: where in the ideal canvas each output pixel looks
  int margin_u_ = 0, margin_v_ = 0, beyond_fold_ = 0;
};

// One frame through the lens: render with renderer (built on lens.renderCamera()), distort,
// and express the truth in lens.camera()'s ideal image.
bool renderThroughLens(const PoleRenderer& renderer, const LensPostProcess& lens,
                       const geometry::CameraPose& pose, std::mt19937& rng, RenderedFrame* out);

}  // namespace sim
}  // namespace pole_quad
