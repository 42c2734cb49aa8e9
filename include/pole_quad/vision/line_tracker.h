// The pole line tracker as the rest of the system sees it (section III-C): it owns the
// Hough bootstrap (PoleBootstrap) and one tracker backend (ours or ViSP's, chosen by
// VisionParams::backend), runs the bootstrap while lost, tracks the two edges from the
// previous lines or from lines predicted by the caller (filter state + IMU rates), checks
// that the pair still looks like the pole, and counts every rejection by reason.
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <opencv2/core.hpp>
#include <string>

#include "pole_quad/geometry/camera_model.h"
#include "pole_quad/vision/line_tracker_backend.h"
#include "pole_quad/vision/pole_bootstrap.h"
#include "pole_quad/vision/track_result.h"
#include "pole_quad/vision/vision_params.h"

namespace pole_quad {
namespace vision {

class LineTracker {
 public:
  // camera: the image geometry (size, v0) and, with pole_diameter_m > 0, the calibration
  // the bootstrap's width prior uses. Throws std::invalid_argument if the requested
  // backend is not available (kVisp without ViSP), the camera is invalid, or kVisp is asked
  // to work with a non-zero lens distortion (it has no lens model).
  LineTracker(const VisionParams& params, const geometry::CameraIntrinsics& camera,
              double pole_diameter_m = 0.15);

  // One frame. image must be CV_8UC1 of the camera's size (otherwise kLost/kBadImage,
  // counted, and the track is kept for the next good frame). predicted: optional search
  // centres for this frame (left, right); when null the constant-velocity prediction from
  // the last two frames is used (or the previous lines, see TrackerParams). A failed search
  // is recovered within the frame when it can be (TrackResult::recovery, counted).
  // expected: optional lines the caller's filter predicts for this frame, used only to check
  // a pair bootstrapped after a loss (the false-lock guard), not to centre the search; a
  // caller that passes predicted need not pass it again.
  TrackResult update(const cv::Mat& image,
                     const std::array<geometry::ImageLine, 2>* predicted = nullptr,
                     const std::array<geometry::ImageLine, 2>* expected = nullptr);

  void reset();  // forget the track: the next frame bootstraps

  // The image columns [start, end) the next update(image) without a caller's prediction reads
  // in its first search; cv::Range::all() when it will bootstrap, or when its reads are not
  // known by column (a lens, the visp backend). Only the recoveries of a failed first search
  // read beyond, and they call the before-recovery hook first. For a renderer that draws only
  // what the tracker looks at (the offline simulator).
  cv::Range nextSearchColumns() const;
  // Called within update(), at most once a frame, after the first search failed and before
  // the recoveries read the rest of the image: a caller that drew only nextSearchColumns()
  // completes the frame there, in the buffer of the image it passed. Empty: none.
  void setBeforeRecovery(std::function<void()> hook) { before_recovery_ = std::move(hook); }

  // New thresholds (dynamic_reconfigure) without losing the track: the bootstrap and the
  // backend are rebuilt with the new parameters, and while tracking the new backend is
  // restarted at the next frame on the current lines (with the edge polarity the bootstrap
  // found), so that frame is tracked, not bootstrapped. Throws std::invalid_argument when
  // the backend would change (build a new tracker for that); the tracker is then unchanged.
  void setParams(const VisionParams& params);
  // A new calibration (camera_info), kept by the track as setParams does. The lens's distortion
  // is applied to the edge samples of the ransac backend (geometry/lens_model.h); the visp
  // backend has no lens model and refuses a non-zero distortion. Throws std::invalid_argument
  // for an invalid camera or that refusal (the tracker keeps its camera).
  void setCamera(const geometry::CameraIntrinsics& camera);
  const geometry::CameraIntrinsics& camera() const { return camera_; }
  const VisionParams& params() const { return params_; }
  bool tracking() const { return tracking_; }
  const TrackerCounters& counters() const { return counters_; }
  const TrackResult& last() const { return last_; }
  std::string backendName() const { return backend_->name(); }
  const BootstrapResult& lastBootstrap() const { return last_bootstrap_; }

 private:
  RejectReason checkPair(const std::array<EdgeEstimate, 2>& edges) const;
  // The angle between two columns at v0 as pixels at the principal point.
  double angularWidth(double left_px, double right_px) const;
  TrackResult lose(RejectReason reason);
  const cv::Mat& idealImageForBootstrap(const cv::Mat& image);
  // One search of both edges around centres with half_px search lines, then the pair check.
  RejectReason trackAt(const cv::Mat& image, const std::array<geometry::ImageLine, 2>& centres,
                       int half_px, std::array<EdgeEstimate, 2>* edges);
  // The bootstrap (counted) over cols, then one search on its lines; kNone when it holds.
  RejectReason bootstrapAt(const cv::Mat& image, cv::Range cols, const std::array<int, 2>* signs,
                           std::array<EdgeEstimate, 2>* edges);
  // The centres of the next search without a caller's prediction: the constant-velocity
  // prediction when it applies (*used_velocity), else the current lines.
  std::array<geometry::ImageLine, 2> ownCentres(bool* used_velocity) const;
  // The first search's half length: the paper's, widened to the prediction's recent error.
  int searchHalfLength() const;
  TrackResult accept(const std::array<EdgeEstimate, 2>& edges,
                     const std::array<geometry::ImageLine, 2>& centres, bool was_tracking,
                     TrackResult result);

  VisionParams params_;
  geometry::CameraIntrinsics camera_;
  double pole_diameter_m_;
  PoleBootstrap bootstrap_;
  std::unique_ptr<LineTrackerBackend> backend_;
  bool tracking_ = false;
  std::array<geometry::ImageLine, 2> lines_;
  std::array<int, 2> signs_{{0, 0}};  // edge gradient signs of the current track
  // The signs of the last accepted pair: a bootstrap after a loss overwrites signs_ with its
  // own pair's, which may be a look-alike edge's.
  std::array<int, 2> accepted_signs_{{0, 0}};
  bool restart_backend_ = false;  // setParams while tracking: re-seed at the next frame
  double width_px_ = 0.0;
  bool compare_angular_width_ = false;  // during the bootstrap recoveries, see checkPair
  // Constant-velocity prediction: the lines of the frame before lines_ (valid while
  // have_velocity_, i.e. both frames were tracked in a row).
  std::array<geometry::ImageLine, 2> prev_lines_;
  bool have_velocity_ = false;
  // Per edge, the running mean square of the search centre's error [px^2], as a column
  // error half an image height from v0 (so that an angle error counts too).
  std::array<double, 2> centre_error2_{{0.0, 0.0}};
  TrackResult last_;
  BootstrapResult last_bootstrap_;
  std::function<void()> before_recovery_;
  TrackerCounters counters_;
  // The lens's remap for the bootstrap (built on first use for the current camera).
  cv::Mat lens_map_x_, lens_map_y_, ideal_image_;
  geometry::CameraIntrinsics lens_map_camera_;
};

}  // namespace vision
}  // namespace pole_quad
