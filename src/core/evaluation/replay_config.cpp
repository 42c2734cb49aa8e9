#include "pole_quad/evaluation/replay_config.h"

#include <fstream>
#include <opencv2/core.hpp>
#include <sstream>

namespace pole_quad {
namespace evaluation {

namespace {

// OpenCV's YAML reader wants a "%YAML:1.0" directive, which ROS's rosparam files lack.
bool openYaml(const std::string& path, cv::FileStorage* fs, std::string* error) {
  std::ifstream in(path);
  if (!in) {
    *error = "cannot open " + path;
    return false;
  }
  // It also misreads some trailing comments (one holding ": " becomes a mapping): drop
  // comments first (a '#' at a line's start or after a blank; the files quote no '#').
  std::stringstream text;
  text << "%YAML:1.0\n";
  std::string line;
  while (std::getline(in, line)) {
    for (std::size_t i = 0; i < line.size(); ++i) {
      if (line[i] == '#' && (i == 0 || line[i - 1] == ' ' || line[i - 1] == '\t')) {
        line.resize(i);
        break;
      }
    }
    text << line << "\n";
  }
  try {
    fs->open(text.str(),
             cv::FileStorage::READ | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML);
  } catch (const cv::Exception& e) {
    *error = "cannot parse " + path + ": " + e.what();
    return false;
  }
  if (!fs->isOpened()) {
    *error = "cannot parse " + path;
    return false;
  }
  return true;
}

// The first word of a string value.
std::string word(const cv::FileNode& n) {
  std::string s = n.isString() ? static_cast<std::string>(n) : std::string();
  std::stringstream ss(s);
  std::string w;
  ss >> w;
  return w;
}

void get(const cv::FileNode& n, double* v) {
  if (n.isReal() || n.isInt()) *v = static_cast<double>(n);
}
void get(const cv::FileNode& n, int* v) {
  if (n.isInt()) *v = static_cast<int>(n);
}
bool get(const cv::FileNode& n, bool* v, const std::string& name, std::string* error) {
  if (n.empty()) return true;
  if (n.isInt()) {
    *v = static_cast<int>(n) != 0;
    return true;
  }
  const std::string w = word(n);
  if (w == "true" || w == "True") {
    *v = true;
  } else if (w == "false" || w == "False") {
    *v = false;
  } else {
    *error = name + " = '" + w + "' (must be true or false)";
    return false;
  }
  return true;
}

}  // namespace

bool loadReplayConfig(const std::string& dir, ReplayParams* p, std::string* error) {
  cv::FileStorage tr, he, al;
  if (!openYaml(dir + "/pole_tracker.yaml", &tr, error) ||
      !openYaml(dir + "/horizontal_ekf.yaml", &he, error) ||
      !openYaml(dir + "/altitude_kf.yaml", &al, error))
    return false;

  // Camera and tracker: the names of config/pole_tracker.yaml (pole_tracker_params_ros.h).
  const cv::FileNode cam = tr["camera"];
  get(cam["fx"], &p->camera.fx);
  get(cam["fy"], &p->camera.fy);
  get(cam["u0"], &p->camera.u0);
  get(cam["v0"], &p->camera.v0);
  get(cam["width"], &p->camera.width);
  get(cam["height"], &p->camera.height);
  get(tr["pole_diameter_m"], &p->pole_diameter_m);
  const std::string backend = tr["backend"].empty() ? "ransac" : word(tr["backend"]);
  if (backend == "ransac") {
    p->vision.backend = vision::TrackerBackend::kRansac;
  } else if (backend == "visp") {
    p->vision.backend = vision::TrackerBackend::kVisp;
  } else {
    *error = "backend = '" + backend + "' (must be ransac or visp)";
    return false;
  }
  const std::string polarity = tr["polarity"].empty() ? "any" : word(tr["polarity"]);
  if (polarity == "any") {
    p->vision.bootstrap.polarity = vision::PolePolarity::kAny;
  } else if (polarity == "darker") {
    p->vision.bootstrap.polarity = vision::PolePolarity::kDarker;
  } else if (polarity == "brighter") {
    p->vision.bootstrap.polarity = vision::PolePolarity::kBrighter;
  } else {
    *error = "polarity = '" + polarity + "' (must be any, darker or brighter)";
    return false;
  }
  vision::BootstrapParams& b = p->vision.bootstrap;
  get(tr["canny_low"], &b.canny_low);
  get(tr["canny_high"], &b.canny_high);
  get(tr["min_votes_fraction"], &b.min_votes_fraction);
  get(tr["max_tilt_deg"], &b.max_tilt_deg);
  get(tr["min_range_m"], &b.min_range_m);
  get(tr["max_range_m"], &b.max_range_m);
  get(tr["min_band_contrast_grey"], &b.min_band_contrast_grey);
  get(tr["min_confidence"], &b.min_confidence);
  vision::TrackerParams& t = p->vision.tracker;
  get(tr["samples_per_line"], &t.samples_per_line);
  get(tr["search_half_length_px"], &t.search_half_length_px);
  get(tr["ransac_threshold_px"], &t.ransac_threshold_px);
  get(tr["ransac_max_iterations"], &t.ransac_max_iterations);
  get(tr["min_gradient"], &t.min_gradient);
  get(tr["min_inlier_ratio"], &t.min_inlier_ratio);
  get(tr["min_inliers"], &t.min_inliers);
  get(tr["max_pair_angle_deg"], &t.max_pair_angle_deg);
  get(tr["max_width_change_px"], &t.max_width_change_px);

  // Horizontal EKF (horizontal_ekf_params_ros.h): its own camera block, as the nodelet's.
  estimation::HorizontalEkfParams& e = p->ekf;
  e.camera = p->camera;
  const cv::FileNode ecam = he["camera"];
  get(ecam["fx"], &e.camera.fx);
  get(ecam["fy"], &e.camera.fy);
  get(ecam["u0"], &e.camera.u0);
  get(ecam["v0"], &e.camera.v0);
  get(ecam["width"], &e.camera.width);
  get(ecam["height"], &e.camera.height);
  e.pole.diameter_m = p->pole_diameter_m;
  get(he["pole_diameter_m"], &e.pole.diameter_m);
  get(he["accel_noise_density"], &e.accel_noise_density);
  get(he["euler_rate_noise_density"], &e.euler_rate_noise_density);
  get(he["position_random_walk"], &e.position_random_walk);
  get(he["velocity_random_walk"], &e.velocity_random_walk);
  get(he["attitude_random_walk"], &e.attitude_random_walk);
  get(he["line_alpha_sigma_rad"], &e.line_alpha_sigma_rad);
  get(he["line_beta_sigma_px"], &e.line_beta_sigma_px);
  get(he["line_sigma_floor_fraction"], &e.line_sigma_floor_fraction);
  get(he["imu_attitude_sigma_rad"], &e.imu_attitude_sigma_rad);
  get(he["yaw_sigma_rad"], &e.yaw_sigma_rad);
  get(he["gate_probability"], &e.gate_probability);
  get(he["max_predict_dt_s"], &e.max_predict_dt_s);
  get(he["initial_position_sigma_m"], &e.initial_position_sigma_m);
  get(he["initial_velocity_sigma_mps"], &e.initial_velocity_sigma_mps);
  get(he["initial_attitude_sigma_rad"], &e.initial_attitude_sigma_rad);
  get(he["gravity_mps2"], &e.gravity_mps2);
  get(he["reinit_after_lost_s"], &p->reinit_after_lost_s);
  if (!get(he["use_tracker_covariance"], &e.use_tracker_covariance, "use_tracker_covariance",
           error) ||
      !get(he["fuse_imu_attitude"], &p->fuse_imu_attitude, "fuse_imu_attitude", error) ||
      !get(he["use_imu_yaw"], &p->use_imu_yaw, "use_imu_yaw", error))
    return false;

  // Altitude KF (altitude_kf_params_ros.h).
  estimation::AltitudeKfParams& a = p->altitude;
  get(al["accel_noise_density"], &a.accel_noise_density);
  get(al["velocity_random_walk"], &a.velocity_random_walk);
  get(al["sonar_sigma_m"], &a.sonar_sigma_m);
  get(al["sonar_min_range_m"], &a.sonar_min_range_m);
  get(al["sonar_max_range_m"], &a.sonar_max_range_m);
  get(al["max_tilt_rad"], &a.max_tilt_rad);
  get(al["gate_probability"], &a.gate_probability);
  get(al["max_predict_dt_s"], &a.max_predict_dt_s);
  get(al["initial_velocity_sigma_mps"], &a.initial_velocity_sigma_mps);
  get(al["gravity_mps2"], &a.gravity_mps2);
  get(al["sonar_scale"], &a.sonar_scale);
  get(al["sonar_offset_m"], &a.sonar_offset_m);
  return true;
}

}  // namespace evaluation
}  // namespace pole_quad
