// Start-up checks of the vision parameters (vision_params.h).
#include "pole_quad/vision/vision_params.h"

#include <sstream>

namespace pole_quad {
namespace vision {

namespace {

std::string num(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

// NaN fails the check (every comparison with it is false).
void range(std::vector<std::string>* e, const std::string& name, double v, double lo, double hi) {
  if (!(v >= lo && v <= hi)) {
    e->push_back(name + " = " + num(v) + " (must be in [" + num(lo) + ", " + num(hi) + "])");
  }
}

}  // namespace

std::vector<std::string> validate(const VisionParams& p) {
  std::vector<std::string> e;
  const TrackerParams& t = p.tracker;
  range(&e, "samples_per_line", t.samples_per_line, 10, 240);
  range(&e, "search_half_length_px", t.search_half_length_px, 2, 60);
  range(&e, "ransac_threshold_px", t.ransac_threshold_px, 0.05, 5.0);
  range(&e, "ransac_max_iterations", t.ransac_max_iterations, 10, 5000);
  range(&e, "ransac_confidence", t.ransac_confidence, 0.5, 1.0);
  range(&e, "min_gradient", t.min_gradient, 1.0, 1000.0);
  range(&e, "min_inlier_ratio", t.min_inlier_ratio, 0.0, 1.0);
  range(&e, "min_inliers", t.min_inliers, 2, 240);
  if (t.min_inliers > t.samples_per_line) {
    e.push_back("min_inliers = " + num(t.min_inliers) + " (must not exceed samples_per_line = " +
                num(t.samples_per_line) + ": the track would never hold)");
  }
  range(&e, "max_pair_angle_deg", t.max_pair_angle_deg, 0.5, 45.0);
  range(&e, "max_width_change_px", t.max_width_change_px, 0.1, 50.0);
  range(&e, "max_line_angle_deg", t.max_line_angle_deg, 1.0, 89.0);
  const BootstrapParams& b = p.bootstrap;
  range(&e, "canny_low", b.canny_low, 1.0, 1000.0);
  range(&e, "canny_high", b.canny_high, 1.0, 1000.0);
  if (b.canny_low > b.canny_high) {
    e.push_back("canny_low = " + num(b.canny_low) +
                " (must not exceed canny_high = " + num(b.canny_high) + ")");
  }
  range(&e, "min_votes_fraction", b.min_votes_fraction, 0.05, 1.0);
  range(&e, "max_tilt_deg", b.max_tilt_deg, 1.0, 89.0);
  range(&e, "min_range_m", b.min_range_m, 0.05, 20.0);
  range(&e, "max_range_m", b.max_range_m, 0.05, 50.0);
  if (!(b.min_range_m < b.max_range_m)) {
    e.push_back("max_range_m = " + num(b.max_range_m) +
                " (must exceed min_range_m = " + num(b.min_range_m) + ")");
  }
  range(&e, "min_band_contrast_grey", b.min_band_contrast_grey, 0.0, 255.0);
  range(&e, "min_confidence", b.min_confidence, 0.0, 10.0);
  return e;
}

}  // namespace vision
}  // namespace pole_quad
