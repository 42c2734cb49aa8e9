#include "pole_quad/vision/debug_overlay.h"

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "pole_quad/geometry/lens_model.h"
#include "pole_quad/vision/ransac_line_tracker.h"

namespace pole_quad {
namespace vision {
namespace {

void drawIdealLine(cv::Mat* im, const geometry::CameraIntrinsics& camera,
                   const geometry::ImageLine& line, const cv::Scalar& colour) {
  if (!std::isfinite(line.alpha + line.beta)) return;
  std::vector<cv::Point> pts;
  for (const Eigen::Vector2d& p : geometry::distortedLinePoints(camera, line)) {
    // 4 fractional bits: sub-pixel polylines.
    pts.emplace_back(static_cast<int>(std::lround(16.0 * p.x())),
                     static_cast<int>(std::lround(16.0 * p.y())));
  }
  cv::polylines(*im, pts, false, colour, 1, cv::LINE_AA, 4);
}

}  // namespace

cv::Mat drawTrackerOverlay(const cv::Mat& grey, const geometry::CameraIntrinsics& camera,
                           const TrackerParams& params, const TrackResult& result,
                           const std::array<geometry::ImageLine, 2>* predicted,
                           const std::string& status_text, OverlayCounts* counts) {
  cv::Mat out;
  const bool usable = !grey.empty() && grey.type() == CV_8UC1;
  if (usable) {
    cv::cvtColor(grey, out, cv::COLOR_GRAY2BGR);
  } else {
    out = cv::Mat::zeros(std::max(1, camera.height), std::max(1, camera.width), CV_8UC3);
  }
  OverlayCounts n;
  if (predicted != nullptr) {
    for (const auto& l : *predicted) drawIdealLine(&out, camera, l, cv::Scalar(0, 220, 255));
  }
  if (usable && result.valid() && grey.cols == camera.width && grey.rows == camera.height) {
    const RansacLineTracker search(params, camera);
    std::vector<SearchRow> rows;
    for (const LineMeasurement& m : result.lines) {
      search.searchEdge(grey, m.line, m.sign != 0 ? m.sign : 1, &rows);
      for (const SearchRow& row : rows) {
        for (int q = 0; q < row.count; ++q) {
          const bool inlier =
              std::abs(row.u[q] - m.line.columnAt(row.v, camera.v0)) <= params.ransac_threshold_px;
          const Eigen::Vector2d p =
              geometry::distortPixel(camera, Eigen::Vector2d(row.u[q], row.v));
          cv::circle(out, cv::Point2d(p.x(), p.y()), 1,
                     inlier ? cv::Scalar(0, 200, 0) : cv::Scalar(0, 0, 230), cv::FILLED);
          ++n.samples;
          n.inliers += inlier ? 1 : 0;
        }
      }
      drawIdealLine(&out, camera, m.line, cv::Scalar(255, 120, 0));
    }
  }
  const cv::Scalar text_colour = result.valid() ? cv::Scalar(0, 230, 0) : cv::Scalar(0, 0, 255);
  cv::putText(out, status_text, cv::Point(4, 12), cv::FONT_HERSHEY_PLAIN, 0.8, text_colour, 1,
              cv::LINE_AA);
  if (counts != nullptr) *counts = n;
  return out;
}

}  // namespace vision
}  // namespace pole_quad
