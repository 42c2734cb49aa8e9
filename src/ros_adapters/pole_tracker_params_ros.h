// The one place that fills the line tracker's vision::VisionParams (section III-C) from the
// parameter server (config/pole_tracker.yaml) and from a dynamic_reconfigure PoleTrackerConfig
// (cfg/PoleTracker.cfg, the same names). Unset keys keep the core's defaults.
#pragma once

#include <ros/node_handle.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "pole_quad/PoleTrackerConfig.h"
#include "ros_adapters/camera_intrinsics_ros.h"
#include "ros_adapters/config_check_ros.h"
#include "ros_adapters/param_validation.h"
#include "pole_quad/vision/vision_params.h"

namespace pole_quad {
namespace nodelets_ros {

// Throws std::invalid_argument for an unknown backend or polarity name.
inline vision::VisionParams loadVisionParams(const ros::NodeHandle& pnh) {
  vision::VisionParams p;
  std::string backend = "ransac";
  pnh.param<std::string>("backend", backend, backend);
  if (backend == "ransac") {
    p.backend = vision::TrackerBackend::kRansac;
  } else if (backend == "visp") {
    p.backend = vision::TrackerBackend::kVisp;
  } else {
    throw std::invalid_argument("backend must be ransac or visp, not '" + backend + "'");
  }
  std::string polarity = "any";
  pnh.param<std::string>("polarity", polarity, polarity);
  if (polarity == "any") {
    p.bootstrap.polarity = vision::PolePolarity::kAny;
  } else if (polarity == "darker") {
    p.bootstrap.polarity = vision::PolePolarity::kDarker;
  } else if (polarity == "brighter") {
    p.bootstrap.polarity = vision::PolePolarity::kBrighter;
  } else {
    throw std::invalid_argument("polarity must be any, darker or brighter, not '" + polarity + "'");
  }
  vision::BootstrapParams& b = p.bootstrap;
  pnh.param("canny_low", b.canny_low, b.canny_low);
  pnh.param("canny_high", b.canny_high, b.canny_high);
  pnh.param("min_votes_fraction", b.min_votes_fraction, b.min_votes_fraction);
  pnh.param("max_tilt_deg", b.max_tilt_deg, b.max_tilt_deg);
  pnh.param("min_range_m", b.min_range_m, b.min_range_m);
  pnh.param("max_range_m", b.max_range_m, b.max_range_m);
  pnh.param("min_band_contrast_grey", b.min_band_contrast_grey, b.min_band_contrast_grey);
  pnh.param("min_confidence", b.min_confidence, b.min_confidence);
  vision::TrackerParams& t = p.tracker;
  pnh.param("samples_per_line", t.samples_per_line, t.samples_per_line);
  pnh.param("search_half_length_px", t.search_half_length_px, t.search_half_length_px);
  pnh.param("ransac_threshold_px", t.ransac_threshold_px, t.ransac_threshold_px);
  pnh.param("ransac_max_iterations", t.ransac_max_iterations, t.ransac_max_iterations);
  pnh.param("min_gradient", t.min_gradient, t.min_gradient);
  pnh.param("min_inlier_ratio", t.min_inlier_ratio, t.min_inlier_ratio);
  pnh.param("min_inliers", t.min_inliers, t.min_inliers);
  pnh.param("max_pair_angle_deg", t.max_pair_angle_deg, t.max_pair_angle_deg);
  pnh.param("max_width_change_px", t.max_width_change_px, t.max_width_change_px);
  return p;
}

inline void applyConfig(const PoleTrackerConfig& c, vision::VisionParams* p) {
  p->tracker.samples_per_line = c.samples_per_line;
  p->tracker.search_half_length_px = c.search_half_length_px;
  p->tracker.ransac_threshold_px = c.ransac_threshold_px;
  p->tracker.ransac_max_iterations = c.ransac_max_iterations;
  p->tracker.min_gradient = c.min_gradient;
  p->tracker.min_inlier_ratio = c.min_inlier_ratio;
  p->tracker.min_inliers = c.min_inliers;
  p->tracker.max_pair_angle_deg = c.max_pair_angle_deg;
  p->tracker.max_width_change_px = c.max_width_change_px;
  p->bootstrap.canny_low = c.canny_low;
  p->bootstrap.canny_high = c.canny_high;
  p->bootstrap.min_votes_fraction = c.min_votes_fraction;
}

// The calibration must be given (no silent default camera), the backend and polarity names
// known and every threshold in range. (A visp backend on a build without ViSP is not an error
// here: the nodelet falls back to ransac, loudly.)
inline std::vector<std::string> trackerConfigErrors(const ros::NodeHandle& pnh) {
  std::vector<std::string> e;
  requireCameraKeys(pnh, &e);
  requireKeys(pnh, {"pole_diameter_m"}, "the pole's diameter sets the expected width", &e);
  const std::vector<std::string> c = param_validation::validate(loadCameraIntrinsics(pnh));
  e.insert(e.end(), c.begin(), c.end());
  geometry::PoleParams pole;
  pnh.param("pole_diameter_m", pole.diameter_m, pole.diameter_m);
  const std::vector<std::string> d = param_validation::validate(pole);
  e.insert(e.end(), d.begin(), d.end());
  try {
    const std::vector<std::string> v = vision::validate(loadVisionParams(pnh));
    e.insert(e.end(), v.begin(), v.end());
  } catch (const std::invalid_argument& x) {
    e.push_back(x.what());
  }
  return e;
}

}  // namespace nodelets_ros
}  // namespace pole_quad
