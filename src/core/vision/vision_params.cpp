// Start-up checks of the vision parameters (vision_params.h).
#include "pole_quad/vision/vision_params.h"

#include <sstream>

#include "pole_quad/vision/vision_param_table.h"

namespace pole_quad {
namespace vision {

namespace {

std::string num(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

}  // namespace

std::vector<std::string> validate(const VisionParams& p) {
  // Ranges: the table (vision_param_table.h); the pairs are checked here.
  std::vector<std::string> e = params::validate(visionParamTable(), p);
  const TrackerParams& t = p.tracker;
  if (t.min_inliers > t.samples_per_line) {
    e.push_back("min_inliers = " + num(t.min_inliers) + " (must not exceed samples_per_line = " +
                num(t.samples_per_line) + ": the track would never hold)");
  }
  const BootstrapParams& b = p.bootstrap;
  if (b.canny_low > b.canny_high) {
    e.push_back("canny_low = " + num(b.canny_low) +
                " (must not exceed canny_high = " + num(b.canny_high) + ")");
  }
  if (!(b.min_range_m < b.max_range_m)) {
    e.push_back("max_range_m = " + num(b.max_range_m) +
                " (must exceed min_range_m = " + num(b.min_range_m) + ")");
  }
  return e;
}

}  // namespace vision
}  // namespace pole_quad
