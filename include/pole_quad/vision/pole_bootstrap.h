// Bootstrap of the pole track (paper Fig. 3 b-c): Canny edges and a Hough transform over
// near-vertical lines on the full frame, then the target-geometry priors: two near-parallel
// edges of opposite gradient sign, a consistent band between them (no strong edge inside,
// brightness differing from both sides the same way) and a width that fits the pole
// diameter over the allowed range window when a calibration is given.
#pragma once

#include <array>
#include <opencv2/core.hpp>
#include <vector>

#include "pole_quad/geometry/camera_model.h"
#include "pole_quad/geometry/image_line.h"
#include "pole_quad/vision/vision_params.h"

namespace pole_quad {
namespace vision {

struct BootstrapResult {
  bool found = false;
  std::array<geometry::ImageLine, 2> lines;  // 0 = left, 1 = right (Hough resolution)
  std::array<int, 2> signs{{0, 0}};          // +1: gradient > 0 (dark to bright, left to right)
  double confidence = 0.0;                   // 1 - runner-up score / best score, in [0, 1]
  double width_px = 0.0;                     // beta2 - beta1
  int edge_peaks = 0;                        // Hough peaks considered (both signs)
  int pairs_considered = 0;
  int pairs_valid = 0;
};

class PoleBootstrap {
 public:
  // pole_diameter_m > 0 and camera.fx > 0: the width prior comes from the range window;
  // otherwise image-only priors (min_width_px .. max_width_fraction * width).
  PoleBootstrap(const BootstrapParams& params, const geometry::CameraIntrinsics& camera,
                double pole_diameter_m);
  // Never throws; returns found = false for unusable images (empty, not CV_8UC1).
  // cols: search only these columns (the tracker's recovery in a band around the predicted
  // pair; the width window stays the full frame's); signs: accept only a pair with these
  // gradient signs (left, right), the track's polarity.
  BootstrapResult detect(const cv::Mat& image, cv::Range cols = cv::Range::all(),
                         const std::array<int, 2>* signs = nullptr);

 private:
  struct Peak {
    double beta = 0.0;
    double alpha = 0.0;
    int votes = 0;
    int sign = 0;
  };
  void findPeaks(int sign_index, std::vector<Peak>* peaks) const;

  BootstrapParams params_;
  geometry::CameraIntrinsics camera_;
  double pole_diameter_m_;
  cv::Mat dx_, dy_, edges_;
  std::vector<double> tilts_tan_;
  int beta_offset_ = 0, beta_bins_ = 0;
  std::array<std::vector<int>, 2> acc_;  // [sign][tilt * beta_bins + beta]
};

}  // namespace vision
}  // namespace pole_quad
