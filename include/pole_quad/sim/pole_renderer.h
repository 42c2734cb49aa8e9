// Synthetic front camera: renders the mono8 image of the pole (a shaded cylinder of the
// configured diameter, eq. 5-7 silhouette via geometry::poleEdgeLines) in front of a
// cluttered far background, with sensor noise, and returns the exact (alpha, beta) image
// lines of the two silhouette edges as ground truth, computed with the estimator's model.
#pragma once

#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <random>
#include <vector>

#include "pole_quad/geometry/camera_model.h"
#include "pole_quad/geometry/image_line.h"
#include "pole_quad/geometry/pole_model.h"
#include "pole_quad/sim/pole_renderer_params.h"

namespace pole_quad {
namespace sim {

struct RenderedFrame {
  cv::Mat image;  // CV_8UC1, the camera's width x height
  // Truth: index 0 the left edge, 1 the right edge, at the first pose (frame start).
  std::array<geometry::ImageLine, 2> truth;
  bool pole_in_front = false;  // false: no silhouette (camera inside / pole behind)
  bool pole_in_view = false;   // both edges cross the image's principal-point row
};

// A near-side distractor (the SIL fault "distractor_edge"): a dark vertical band, band_px wide,
// whose right edge runs parallel to the pole's left (near-side) edge offset_px outside it, so
// both of its edges fall inside a tracker's search window around the pole's edge; its left
// edge has the pole edge's sign. Drawn over an already rendered frame (edges: its truth, v0
// the principal point's row); a band outside the image is clipped.
void drawDistractorBand(const std::array<geometry::ImageLine, 2>& edges, double v0,
                        double offset_px, double band_px, double darker_grey, cv::Mat* image);

class PoleRenderer {
 public:
  // The background panorama is generated once here from seed (deterministic).
  PoleRenderer(const geometry::CameraIntrinsics& camera, const geometry::PoleParams& pole,
               const RenderParams& params, std::uint32_t seed);

  // Camera pose of the vehicle at (x, y, z) with attitude (roll, pitch, yaw), using the
  // camera mount of eq. 2 and eq. 3 (camera centre at the vehicle's origin).
  static geometry::CameraPose cameraPoseFromVehicle(double x_m, double y_m, double z_m,
                                                    double roll_rad, double pitch_rad,
                                                    double yaw_rad);

  // Renders one frame at a fixed pose (no motion blur, no rolling shutter). Pixel centres
  // are at integer (u, v). Returns false only for invalid input (non-finite pose).
  bool render(const geometry::CameraPose& pose, std::mt19937& rng, RenderedFrame* out) const;
  // Renders a frame while the camera moves from pose_start to pose_end over
  // params.pose_interval_s: row v starts its exposure at v / (height - 1) * readout_s and
  // integrates over exposure_s (edge positions interpolated linearly in time). The truth
  // is at pose_start; with readout or exposure > 0 the image deviates from it on purpose.
  bool render(const geometry::CameraPose& pose_start, const geometry::CameraPose& pose_end,
              std::mt19937& rng, RenderedFrame* out) const;

  // As the two-pose render(), drawing only the image columns [columns.start, columns.end) of
  // every row (cv::Range::all(): the whole frame; the other pixels are 0). The pixels inside
  // are the full frame's, and rng advances as for the full frame, so a band stands in for the
  // full render wherever only its columns are read (the tracker's search windows: the
  // closed-loop simulator). Faster with params.fast_background only (the bilinear background
  // is warped whole).
  bool render(const geometry::CameraPose& pose_start, const geometry::CameraPose& pose_end,
              std::mt19937& rng, RenderedFrame* out, cv::Range columns) const;

  // The exact edge lines seen from a pose, without rendering. False when not in front.
  bool truthLines(const geometry::CameraPose& pose,
                  std::array<geometry::ImageLine, 2>* lines) const;

  const geometry::CameraIntrinsics& camera() const { return camera_; }
  const RenderParams& params() const { return params_; }

 private:
  // Columns [u_first, u_last] of every row of *bg (allocated by the caller, camera size).
  void renderBackground(const geometry::CameraPose& pose, int u_first, int u_last,
                        cv::Mat* bg) const;

  geometry::CameraIntrinsics camera_;
  geometry::PoleParams pole_;
  RenderParams params_;
  cv::Mat panorama_;  // CV_8UC1, the view plus margins
  int margin_u_ = 0, margin_v_ = 0;
  std::vector<std::int16_t> noise_table_;  // N(0, sigma) samples, rows read at random offsets
  std::vector<float> jitter_table_;        // N(0, edge_jitter_px) samples
  std::vector<float> shade_table_;         // pole radiance across its width [grey]
  std::vector<int> shade_rounded_;         // the same rounded; empty if one is at .5 exactly
};

}  // namespace sim
}  // namespace pole_quad
