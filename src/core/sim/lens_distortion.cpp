#include "pole_quad/sim/lens_distortion.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "pole_quad/geometry/lens_model.h"

namespace pole_quad {
namespace sim {

LensPostProcess::LensPostProcess(const geometry::CameraIntrinsics& camera)
    : camera_(camera), render_camera_(camera) {
  render_camera_.distortion = geometry::LensDistortion();
  if (!camera.distortion.any()) return;
  const int w = camera.width, h = camera.height;
  cv::Mat ux(h, w, CV_64FC1), uy(h, w, CV_64FC1);
  double lo_u = 0, hi_u = w - 1, lo_v = 0, hi_v = h - 1;
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      Eigen::Vector2d q;
      if (geometry::undistortPixel(camera, Eigen::Vector2d(u, v), &q)) {
        ux.at<double>(v, u) = q.x();
        uy.at<double>(v, u) = q.y();
        lo_u = std::min(lo_u, q.x());
        hi_u = std::max(hi_u, q.x());
        lo_v = std::min(lo_v, q.y());
        hi_v = std::max(hi_v, q.y());
      } else {
        ux.at<double>(v, u) = uy.at<double>(v, u) = std::nan("");
        ++beyond_fold_;
      }
    }
  }
  // A symmetric margin keeps the principal point where it was relative to the canvas centre.
  margin_u_ = static_cast<int>(std::ceil(std::max(-lo_u, hi_u - (w - 1)))) + 2;
  margin_v_ = static_cast<int>(std::ceil(std::max(-lo_v, hi_v - (h - 1)))) + 2;
  render_camera_.width = w + 2 * margin_u_;
  render_camera_.height = h + 2 * margin_v_;
  render_camera_.u0 = camera.u0 + margin_u_;
  render_camera_.v0 = camera.v0 + margin_v_;
  map_x_.create(h, w, CV_32FC1);
  map_y_.create(h, w, CV_32FC1);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const double x = ux.at<double>(v, u), y = uy.at<double>(v, u);
      // Outside the canvas: remap's constant border (black).
      map_x_.at<float>(v, u) = std::isfinite(x) ? static_cast<float>(x + margin_u_) : -10.0f;
      map_y_.at<float>(v, u) = std::isfinite(y) ? static_cast<float>(y + margin_v_) : -10.0f;
    }
  }
}

void LensPostProcess::apply(const cv::Mat& ideal, cv::Mat* distorted) const {
  if (map_x_.empty()) {
    ideal.copyTo(*distorted);
    return;
  }
  cv::remap(ideal, *distorted, map_x_, map_y_, cv::INTER_CUBIC, cv::BORDER_CONSTANT, cv::Scalar(0));
}

geometry::ImageLine LensPostProcess::toCameraLine(const geometry::ImageLine& l) const {
  // u_cam(v) = u_render(v + margin_v) - margin_u, and v0 shifts with the canvas.
  geometry::ImageLine out = l;
  out.beta = l.beta - margin_u_;
  return out;
}

bool renderThroughLens(const PoleRenderer& renderer, const LensPostProcess& lens,
                       const geometry::CameraPose& pose, std::mt19937& rng, RenderedFrame* out) {
  RenderedFrame ideal;
  if (!renderer.render(pose, rng, &ideal)) return false;
  lens.apply(ideal.image, &out->image);
  for (int i = 0; i < 2; ++i) out->truth[i] = lens.toCameraLine(ideal.truth[i]);
  out->pole_in_front = ideal.pole_in_front;
  out->pole_in_view = ideal.pole_in_view;
  return true;
}

}  // namespace sim
}  // namespace pole_quad
