#include "pole_quad/vision/vision_param_table.h"

namespace pole_quad {
namespace vision {

using params::closed;
using params::positive;
constexpr params::Change kS = params::Change::kStartup;
constexpr params::Change kR = params::Change::kReconfigurable;

const params::Table<VisionParams>& visionParamTable() {
  static const params::Table<VisionParams> t = [] {
    params::Table<VisionParams> t;
    using V = VisionParams;
    // The choices are the enums' values in order (vision_params.h).
    t.add("backend", POLE_QUAD_MEMBER(V, backend), {}, "", kS,
          "Line tracker: ransac (ours, the paper's) or visp (ViSP vpMeLine, needs ViSP)",
          {"ransac", "visp"});
    t.add("polarity", POLE_QUAD_MEMBER(V, bootstrap.polarity), {}, "", kS,
          "Pole brightness against the background", {"any", "darker", "brighter"});
    t.add("samples_per_line", POLE_QUAD_MEMBER(V, tracker.samples_per_line), closed(10, 240),
          "count", kR, "Search lines per edge (paper: 60)");
    t.add("search_half_length_px", POLE_QUAD_MEMBER(V, tracker.search_half_length_px),
          closed(2, 60), "px", kR, "Half length of a search line (paper: 12)");
    t.add("ransac_threshold_px", POLE_QUAD_MEMBER(V, tracker.ransac_threshold_px),
          closed(0.05, 5.0), "px", kR, "RANSAC inlier distance (paper: 0.3)");
    t.add("ransac_max_iterations", POLE_QUAD_MEMBER(V, tracker.ransac_max_iterations),
          closed(10, 5000), "count", kR, "RANSAC iteration cap (paper: 500)");
    t.add("ransac_confidence", POLE_QUAD_MEMBER(V, tracker.ransac_confidence), closed(0.5, 1.0),
          "-", kS, "RANSAC stops once an outlier-free sample is this probable");
    t.add("min_gradient", POLE_QUAD_MEMBER(V, tracker.min_gradient), closed(1.0, 1000.0), "-", kR,
          "Weakest |Sobel gx| taken as an edge sample");
    t.add("min_inlier_ratio", POLE_QUAD_MEMBER(V, tracker.min_inlier_ratio), closed(0.0, 1.0), "-",
          kR, "Loss below this inlier fraction");
    t.add("min_inliers", POLE_QUAD_MEMBER(V, tracker.min_inliers), closed(2, 240), "count", kR,
          "Loss below this many inliers (at most samples_per_line)");
    t.add("max_pair_angle_deg", POLE_QUAD_MEMBER(V, tracker.max_pair_angle_deg), closed(0.5, 45.0),
          "deg", kR, "Largest angle between the two edges");
    t.add("max_width_change_px", POLE_QUAD_MEMBER(V, tracker.max_width_change_px),
          closed(0.1, 50.0), "px", kR, "Largest change of the pole width per frame");
    t.add("max_line_angle_deg", POLE_QUAD_MEMBER(V, tracker.max_line_angle_deg), closed(1.0, 89.0),
          "deg", kS, "An edge beyond this |alpha| is not the pole");
    t.add("constant_velocity_prediction", POLE_QUAD_MEMBER(V, tracker.constant_velocity_prediction),
          {}, "", kS, "Without a filter prediction, predict each edge at constant image velocity");
    t.add("search_sigma_factor", POLE_QUAD_MEMBER(V, tracker.search_sigma_factor),
          closed(0.0, 10.0), "-", kS,
          "The search covers this many RMS errors of the recent search centres");
    t.add("max_search_half_length_px", POLE_QUAD_MEMBER(V, tracker.max_search_half_length_px),
          closed(2, 120), "px", kS, "Widest search (sized by the error, and the first recovery)");
    t.add("recover_in_frame", POLE_QUAD_MEMBER(V, tracker.recover_in_frame), {}, "", kS,
          "Before LOST: a wide search, the bootstrap near the prediction, on the full frame");
    t.add("recovery_band_px", POLE_QUAD_MEMBER(V, tracker.recovery_band_px), closed(0, 320), "px",
          kS, "Recovery bootstrap band either side of the predicted pair (0: skipped)");
    t.add("look_alike_window_px", POLE_QUAD_MEMBER(V, look_alike.window_px), closed(0, 120), "px",
          kS, "Look-alike edge monitor: searched outwards beside each edge (0: off)");
    t.add("look_alike_min_strength_ratio", POLE_QUAD_MEMBER(V, look_alike.min_strength_ratio),
          closed(0.1, 10.0), "-", kS,
          "Look-alike edge monitor: weakest same-sign edge, against the pole edge's response");
    t.add("look_alike_min_row_fraction", POLE_QUAD_MEMBER(V, look_alike.min_row_fraction),
          closed(0.1, 1.0), "-", kS,
          "Look-alike edge monitor: rows that must agree on one offset for a report");
    t.add("canny_low", POLE_QUAD_MEMBER(V, bootstrap.canny_low), closed(1.0, 1000.0), "-", kR,
          "Bootstrap Canny low threshold (at most canny_high)");
    t.add("canny_high", POLE_QUAD_MEMBER(V, bootstrap.canny_high), closed(1.0, 1000.0), "-", kR,
          "Bootstrap Canny high threshold");
    t.add("min_votes_fraction", POLE_QUAD_MEMBER(V, bootstrap.min_votes_fraction),
          closed(0.05, 1.0), "-", kR, "Bootstrap Hough peak votes / image rows");
    t.add("max_tilt_deg", POLE_QUAD_MEMBER(V, bootstrap.max_tilt_deg), closed(1.0, 89.0), "deg", kS,
          "Bootstrap: largest |alpha| of a candidate edge");
    t.add("min_range_m", POLE_QUAD_MEMBER(V, bootstrap.min_range_m), closed(0.05, 20.0), "m", kS,
          "Bootstrap: nearest stand-off the pair's width may mean");
    t.add("max_range_m", POLE_QUAD_MEMBER(V, bootstrap.max_range_m), closed(0.05, 50.0), "m", kS,
          "Bootstrap: farthest stand-off (must exceed min_range_m)");
    t.add("min_band_contrast_grey", POLE_QUAD_MEMBER(V, bootstrap.min_band_contrast_grey),
          closed(0.0, 255.0), "grey levels", kS,
          "Bootstrap: brightness difference between the pole band and both sides");
    t.add("min_confidence", POLE_QUAD_MEMBER(V, bootstrap.min_confidence), closed(0.0, 10.0), "-",
          kS, "Bootstrap: score ratio over the runner-up pair");
    return t;
  }();
  return t;
}

const params::Table<LinePredictorParams>& linePredictorParamTable() {
  static const params::Table<LinePredictorParams> t = [] {
    params::Table<LinePredictorParams> t;
    t.add("prediction_max_age_s", POLE_QUAD_MEMBER(LinePredictorParams, prediction_max_age_s),
          positive(1.0), "s", kS, "An EKF estimate older than this is not used for prediction");
    return t;
  }();
  return t;
}

}  // namespace vision
}  // namespace pole_quad
