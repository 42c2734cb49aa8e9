// Parameters of the pole vision pipeline (section III-C of the paper): the Hough bootstrap
// (Fig. 3 b-c), the gradient-search + RANSAC line tracker (Fig. 3 d) and the choice of
// tracker backend. Defaults are the paper's values where it gives them.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "pole_quad/vision/look_alike_edge_monitor.h"

namespace pole_quad {
namespace vision {

enum class TrackerBackend {
  kRansac,  // ours: Sobel search along the previous/predicted line + RANSAC (the paper's)
  kVisp,    // ViSP's moving-edge tracker vpMeLine, the reference peer (needs ViSP)
};

// Which way the pole's brightness differs from the background.
enum class PolePolarity {
  kAny,       // accept either; the bootstrap reports which it found
  kDarker,    // pole darker than the background: left edge bright->dark
  kBrighter,  // pole brighter than the background
};

struct BootstrapParams {
  double canny_low = 25.0;           // Canny hysteresis low threshold on the Sobel L1 norm [-]
  double canny_high = 60.0;          // Canny high threshold [-]
  double max_tilt_deg = 25.0;        // largest |alpha| of a candidate edge [deg]
  double tilt_step_deg = 1.0;        // Hough angle resolution [deg]
  double min_votes_fraction = 0.35;  // a Hough peak needs this fraction of the image rows [-]
  int max_peaks_per_sign = 8;        // strongest peaks kept per gradient sign [count]
  double max_parallel_deg = 4.0;     // largest |alpha1 - alpha2| of a pair [deg]
  // Image-only width priors (used when no calibration constrains the width) [px].
  double min_width_px = 8.0;
  double max_width_fraction = 0.6;  // largest width as a fraction of the image width [-]
  // With a calibration (fx > 0 in the tracker's camera), the allowed stand-off range; the
  // pair's width must match the pole diameter seen from within it [m].
  double min_range_m = 0.4;
  double max_range_m = 3.0;
  // Band consistency: mean brightness inside the pair must differ from both outsides by at
  // least this, with the same sign [grey levels]; no edge of the pair's polarity inside the
  // band may exceed this fraction of the weaker pair edge [-].
  double min_band_contrast_grey = 15.0;
  double max_inner_edge_fraction = 0.5;
  // A pair is reported only when its score beats the runner-up pair by this ratio (or there
  // is none); otherwise "not found" - two look-alike poles are ambiguous [-].
  double min_confidence = 0.3;
  PolePolarity polarity = PolePolarity::kAny;
};

struct TrackerParams {
  int samples_per_line = 60;           // paper: 60 samples/line [count]
  int search_half_length_px = 12;      // paper: 24 px search line, i.e. +-12 px [px]
  double ransac_threshold_px = 0.3;    // paper: 0.3 px inlier distance [px]
  int ransac_max_iterations = 500;     // paper: at most 500 iterations [count]
  double ransac_confidence = 0.99999;  // early stop once this probability of an outlier-free
                                       // sample is reached [-]
  std::uint32_t ransac_seed = 12345;   // RANSAC's own generator (deterministic runs)
  double min_gradient = 40.0;          // weakest |Sobel gx| accepted as an edge sample [-]
  int max_candidates_per_sample = 3;   // local maxima kept per search line [count]
  // Hypotheses farther from the search centre are scored down by this factor at the end
  // of the search line (prefers the tracked edge over a parallel look-alike) [-].
  double centre_preference = 0.3;
  // Loss: fewer inliers than this fraction of the samples that fall inside the image,
  // or fewer than min_inliers [-], [count].
  double min_inlier_ratio = 0.4;
  int min_inliers = 15;
  // Pair consistency: edges ordered left/right, at most max_pair_angle_deg apart in angle,
  // at least min_width_px apart, and the width (beta2 - beta1) changing by at most
  // max_width_change_px per frame: at 100 Hz and 1 m/s towards the pole the width grows by
  // about 0.3 px a frame, so a larger jump means an edge hopped to a look-alike [deg, px].
  double max_pair_angle_deg = 6.0;
  double min_width_px = 5.0;
  double max_width_change_px = 2.0;
  double max_line_angle_deg = 40.0;  // |alpha| beyond this is not the pole [deg]

  // Fast image motion (beyond the paper, which searches around the previous line): without
  // a caller's prediction each edge is predicted at constant image velocity from the last
  // two tracked frames, and the search grows from search_half_length_px to cover
  // search_sigma_factor times the prediction's recent error, up to
  // max_search_half_length_px. A frame that would be lost is first searched again at
  // max_search_half_length_px, then bootstrapped in a band of recovery_band_px either side
  // of the predicted pair, then bootstrapped on the full frame, before it is declared lost;
  // both bootstraps must find the track's polarity and width (max_width_change_px).
  bool constant_velocity_prediction = true;
  double search_sigma_factor = 3.0;    // [-]
  int max_search_half_length_px = 40;  // [px]
  bool recover_in_frame = true;
  int recovery_band_px = 80;  // [px]
};

// Where the tracker looks in the next frame (line_predictor.h): the horizontal EKF's estimate
// projected to the frame's stamp, while it is recent enough.
struct LinePredictorParams {
  double prediction_max_age_s = 0.05;  // an estimate older than this is not used [s]
};

struct VisionParams {
  TrackerBackend backend = TrackerBackend::kRansac;
  BootstrapParams bootstrap;
  TrackerParams tracker;
  LookAlikeParams look_alike;  // the monitor beside the tracked edges (not the tracker itself)
};

// Configuration checks at start: one "name = value (must be ...)" message per wrong
// value, named as config/pole_tracker.yaml spells it; empty when all is well. Ranges are
// cfg/PoleTracker.cfg's where a value is reconfigurable.
std::vector<std::string> validate(const VisionParams& p);

}  // namespace vision
}  // namespace pole_quad
