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

// FileNode::operator[] asserts (throws) on a node that is not a map, e.g. "camera: 5".
cv::FileNode child(const cv::FileNode& n, const char* key) {
  return n.isMap() ? n[key] : cv::FileNode();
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

static bool loadReplayConfigOrThrow(const std::string& dir, ReplayParams* p, std::string* error);

bool loadReplayConfig(const std::string& dir, ReplayParams* p, std::string* error) {
  try {
    return loadReplayConfigOrThrow(dir, p, error);
  } catch (const cv::Exception& e) {
    // A document whose shape OpenCV refuses (found by test/fuzz/fuzz_config_yaml.cpp).
    *error = "cannot read the configuration in " + dir + ": " + e.what();
    return false;
  }
}

static bool loadReplayConfigOrThrow(const std::string& dir, ReplayParams* p, std::string* error) {
  cv::FileStorage tr, he, al;
  if (!openYaml(dir + "/pole_tracker.yaml", &tr, error) ||
      !openYaml(dir + "/horizontal_ekf.yaml", &he, error) ||
      !openYaml(dir + "/altitude_kf.yaml", &al, error))
    return false;

  // Camera and tracker: the names of config/pole_tracker.yaml (pole_tracker_params_ros.h).
  const char* files[3] = {"pole_tracker.yaml", "horizontal_ekf.yaml", "altitude_kf.yaml"};
  const cv::FileStorage* storages[3] = {&tr, &he, &al};
  for (int i = 0; i < 3; ++i) {
    const cv::FileNode r = storages[i]->root();
    if (!r.isMap() && !r.isNone()) {  // an empty file keeps every default
      *error = dir + "/" + files[i] + " is not a map of names to values";
      return false;
    }
  }
  const cv::FileNode T = tr.root(), H = he.root(), A = al.root();
  const cv::FileNode cam = child(T, "camera");
  get(child(cam, "fx"), &p->camera.fx);
  get(child(cam, "fy"), &p->camera.fy);
  get(child(cam, "u0"), &p->camera.u0);
  get(child(cam, "v0"), &p->camera.v0);
  get(child(cam, "width"), &p->camera.width);
  get(child(cam, "height"), &p->camera.height);
  get(child(T, "pole_diameter_m"), &p->pole_diameter_m);
  const std::string backend = child(T, "backend").empty() ? "ransac" : word(child(T, "backend"));
  if (backend == "ransac") {
    p->vision.backend = vision::TrackerBackend::kRansac;
  } else if (backend == "visp") {
    p->vision.backend = vision::TrackerBackend::kVisp;
  } else {
    *error = "backend = '" + backend + "' (must be ransac or visp)";
    return false;
  }
  const std::string polarity = child(T, "polarity").empty() ? "any" : word(child(T, "polarity"));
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
  get(child(T, "canny_low"), &b.canny_low);
  get(child(T, "canny_high"), &b.canny_high);
  get(child(T, "min_votes_fraction"), &b.min_votes_fraction);
  get(child(T, "max_tilt_deg"), &b.max_tilt_deg);
  get(child(T, "min_range_m"), &b.min_range_m);
  get(child(T, "max_range_m"), &b.max_range_m);
  get(child(T, "min_band_contrast_grey"), &b.min_band_contrast_grey);
  get(child(T, "min_confidence"), &b.min_confidence);
  vision::TrackerParams& t = p->vision.tracker;
  get(child(T, "samples_per_line"), &t.samples_per_line);
  get(child(T, "search_half_length_px"), &t.search_half_length_px);
  get(child(T, "ransac_threshold_px"), &t.ransac_threshold_px);
  get(child(T, "ransac_max_iterations"), &t.ransac_max_iterations);
  get(child(T, "min_gradient"), &t.min_gradient);
  get(child(T, "min_inlier_ratio"), &t.min_inlier_ratio);
  get(child(T, "min_inliers"), &t.min_inliers);
  get(child(T, "max_pair_angle_deg"), &t.max_pair_angle_deg);
  get(child(T, "max_width_change_px"), &t.max_width_change_px);

  // Horizontal EKF (horizontal_ekf_params_ros.h): its own camera block, as the nodelet's.
  estimation::HorizontalEkfParams& e = p->ekf;
  e.camera = p->camera;
  const cv::FileNode ecam = child(H, "camera");
  get(child(ecam, "fx"), &e.camera.fx);
  get(child(ecam, "fy"), &e.camera.fy);
  get(child(ecam, "u0"), &e.camera.u0);
  get(child(ecam, "v0"), &e.camera.v0);
  get(child(ecam, "width"), &e.camera.width);
  get(child(ecam, "height"), &e.camera.height);
  e.pole.diameter_m = p->pole_diameter_m;
  get(child(H, "pole_diameter_m"), &e.pole.diameter_m);
  get(child(H, "accel_noise_density"), &e.accel_noise_density);
  get(child(H, "euler_rate_noise_density"), &e.euler_rate_noise_density);
  get(child(H, "position_random_walk"), &e.position_random_walk);
  get(child(H, "velocity_random_walk"), &e.velocity_random_walk);
  get(child(H, "attitude_random_walk"), &e.attitude_random_walk);
  get(child(H, "line_alpha_sigma_rad"), &e.line_alpha_sigma_rad);
  get(child(H, "line_beta_sigma_px"), &e.line_beta_sigma_px);
  get(child(H, "line_sigma_floor_fraction"), &e.line_sigma_floor_fraction);
  get(child(H, "imu_attitude_sigma_rad"), &e.imu_attitude_sigma_rad);
  get(child(H, "yaw_sigma_rad"), &e.yaw_sigma_rad);
  get(child(H, "gate_probability"), &e.gate_probability);
  get(child(H, "max_predict_dt_s"), &e.max_predict_dt_s);
  get(child(H, "initial_position_sigma_m"), &e.initial_position_sigma_m);
  get(child(H, "initial_velocity_sigma_mps"), &e.initial_velocity_sigma_mps);
  get(child(H, "initial_attitude_sigma_rad"), &e.initial_attitude_sigma_rad);
  get(child(H, "gravity_mps2"), &e.gravity_mps2);
  get(child(H, "reinit_after_lost_s"), &p->reinit_after_lost_s);
  if (!get(child(H, "use_tracker_covariance"), &e.use_tracker_covariance, "use_tracker_covariance",
           error) ||
      !get(child(H, "fuse_imu_attitude"), &p->fuse_imu_attitude, "fuse_imu_attitude", error) ||
      !get(child(H, "use_imu_yaw"), &p->use_imu_yaw, "use_imu_yaw", error) ||
      !get(child(H, "yaw_error_shared_by_edges"), &e.yaw_error_shared_by_edges,
           "yaw_error_shared_by_edges", error))
    return false;

  // Altitude KF (altitude_kf_params_ros.h).
  estimation::AltitudeKfParams& a = p->altitude;
  get(child(A, "accel_noise_density"), &a.accel_noise_density);
  get(child(A, "velocity_random_walk"), &a.velocity_random_walk);
  get(child(A, "sonar_sigma_m"), &a.sonar_sigma_m);
  get(child(A, "sonar_min_range_m"), &a.sonar_min_range_m);
  get(child(A, "sonar_max_range_m"), &a.sonar_max_range_m);
  get(child(A, "max_tilt_rad"), &a.max_tilt_rad);
  get(child(A, "gate_probability"), &a.gate_probability);
  get(child(A, "max_predict_dt_s"), &a.max_predict_dt_s);
  get(child(A, "initial_velocity_sigma_mps"), &a.initial_velocity_sigma_mps);
  get(child(A, "gravity_mps2"), &a.gravity_mps2);
  get(child(A, "sonar_scale"), &a.sonar_scale);
  get(child(A, "sonar_offset_m"), &a.sonar_offset_m);
  return true;
}

}  // namespace evaluation
}  // namespace pole_quad
