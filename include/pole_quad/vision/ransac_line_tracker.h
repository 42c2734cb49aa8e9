// Our tracker backend, the paper's line tracker (section III-C, Fig. 3d): horizontal Sobel
// gradient evaluated only on the search lines (60 rows per edge, +-12 px around the
// previous or predicted line), sub-pixel gradient maxima of the edge's sign, RANSAC
// (0.3 px, <= 500 iterations, early stop) and a least-squares refit on the inliers.
#pragma once

#include <random>
#include <vector>

#include "pole_quad/vision/line_tracker_backend.h"
#include "pole_quad/vision/ransac_line_fit.h"

namespace pole_quad {
namespace vision {

class RansacLineTracker : public LineTrackerBackend {
 public:
  RansacLineTracker(const TrackerParams& params, const geometry::CameraIntrinsics& camera);
  std::string name() const override { return "ransac"; }
  void start(const cv::Mat& image, const std::array<geometry::ImageLine, 2>& seeds,
             const std::array<int, 2>& signs) override;
  void track(const cv::Mat& image, const std::array<geometry::ImageLine, 2>& centres,
             std::array<EdgeEstimate, 2>* out) override;
  void setSearchHalfLength(int half_px) override { half_ = half_px; }

  // One edge: search rows around `centre` for gradient maxima of `sign` (exposed for tests).
  // Returns the number of search rows inside the image.
  int searchEdge(const cv::Mat& image, const geometry::ImageLine& centre, int sign,
                 std::vector<SearchRow>* rows) const;

 private:
  TrackerParams params_;
  geometry::CameraIntrinsics camera_;
  std::array<int, 2> signs_{{-1, 1}};
  std::mt19937 rng_;
  std::vector<SearchRow> rows_;
  int half_;  // search half length [px], params_.search_half_length_px until set
};

}  // namespace vision
}  // namespace pole_quad
