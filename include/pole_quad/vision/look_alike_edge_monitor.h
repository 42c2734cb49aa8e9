// A second edge beside a tracked pole edge that looks like it (same gradient sign, parallel,
// comparably strong): a lamp-post's shadow, a cable, another pole behind, the SIL's
// "distractor_edge" band. The tracker's own guards keep it from taking such an edge, but only
// while it stays outside the search window; this monitor looks beyond the window, outwards
// from each edge (away from the pole), and reports one that is there, so that the stack can
// say so (diagnostics, pole/look_alike_edge) before the search ever reaches it.
#pragma once

#include <array>
#include <cstdint>
#include <opencv2/core.hpp>

#include "pole_quad/geometry/image_line.h"

namespace pole_quad {
namespace vision {

struct LookAlikeParams {
  int window_px = 30;  // searched outwards from each edge, beyond exclude_px (0: off) [px]
  int exclude_px = 3;  // columns next to the edge left out (its own blur and Sobel) [px]
  int rows = 24;       // rows sampled over the image height [count]
  // A candidate's same-sign Sobel response against the tracked edge's own on the same row.
  double min_strength_ratio = 0.85;  // [-]
  // Rows whose strongest candidate lies within agree_px of one offset, as a fraction of the
  // rows where the edge was measured, for a detection (a straight edge parallel to the pole's).
  double min_row_fraction = 0.6;    // [-]
  int agree_px = 2;                 // [px]
  double min_edge_gradient = 40.0;  // a row whose edge response is weaker is not counted [-]
};

struct LookAlikeEdge {
  bool found = false;
  int edge = -1;                // 0: beside the left edge, 1: the right
  double offset_px = 0.0;       // outwards from the edge, median over the agreeing rows [px]
  double strength_ratio = 0.0;  // median over the agreeing rows [-]
  int rows_agreeing = 0;
  int rows_measured = 0;
};

struct LookAlikeCounters {
  std::uint64_t frames_checked = 0;
  std::uint64_t frames_found = 0;
  std::uint64_t onsets = 0;  // frames found after one that was not (or the first checked)
};

class LookAlikeEdgeMonitor {
 public:
  explicit LookAlikeEdgeMonitor(const LookAlikeParams& params = LookAlikeParams())
      : params_(params) {}

  // image: CV_8UC1; lines: the tracked pair (0 left, 1 right) in image columns at row v0;
  // signs: their gradient signs (+1 dark-to-bright left to right). The stronger side's finding
  // (more agreeing rows) when both have one; found = false for a bad image or lines that do
  // not cross it, and with window_px 0.
  LookAlikeEdge check(const cv::Mat& image, const std::array<geometry::ImageLine, 2>& lines,
                      const std::array<int, 2>& signs, double v0) const;
  // check() of a tracked frame, counted; a frame without a track is not checked and ends an
  // episode (the next finding is a new onset).
  LookAlikeEdge update(const cv::Mat& image, const std::array<geometry::ImageLine, 2>& lines,
                       const std::array<int, 2>& signs, double v0);
  void untracked() { found_before_ = false; }

  const LookAlikeParams& params() const { return params_; }
  const LookAlikeCounters& counters() const { return counters_; }

 private:
  LookAlikeEdge checkEdge(const cv::Mat& image, const geometry::ImageLine& line, int sign,
                          int outward, double v0) const;
  LookAlikeParams params_;
  LookAlikeCounters counters_;
  bool found_before_ = false;
};

}  // namespace vision
}  // namespace pole_quad
