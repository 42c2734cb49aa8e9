// What the tracker saw, drawn on its frame (the onboard debug image, pole_tracker/debug_image):
// the edge samples the ransac search finds around each fitted line (inliers green, the rest
// red), the fitted lines (blue) and the predicted search lines (yellow), both drawn as the lens
// bends them in this image, and a status line. Computed only when someone looks: the samples
// are searched again here (as RansacLineTracker::searchEdge does, ~50 us), not kept by the
// tracker.
#pragma once

#include <array>
#include <opencv2/core.hpp>
#include <string>

#include "pole_quad/geometry/camera_model.h"
#include "pole_quad/vision/track_result.h"
#include "pole_quad/vision/vision_params.h"

namespace pole_quad {
namespace vision {

struct OverlayCounts {
  int samples = 0, inliers = 0;  // over both edges, as drawn
};

// grey: the CV_8UC1 frame as delivered (distorted by camera.distortion); returns a CV_8UC3 BGR
// image of its size. An empty or non-grey frame gives a black image of the camera's size with
// the status line only. predicted may be null.
cv::Mat drawTrackerOverlay(const cv::Mat& grey, const geometry::CameraIntrinsics& camera,
                           const TrackerParams& params, const TrackResult& result,
                           const std::array<geometry::ImageLine, 2>* predicted,
                           const std::string& status_text, OverlayCounts* counts = nullptr);

}  // namespace vision
}  // namespace pole_quad
