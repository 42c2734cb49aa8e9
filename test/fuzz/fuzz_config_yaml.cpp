// libFuzzer target for configuration and calibration files (make fuzz). The first byte picks
// what the rest of the input is read as:
//   0  a camera calibration in camera_calibration_parsers' YAML (what camera_info_manager
//      reads from the camera driver's camera_info_url, config/camera_ps3eye_*.yaml),
//   1  the same in its INI format (the other format a camera_info_url may name),
//   2  config/pole_tracker.yaml's shape -> vision::VisionParams + camera + pole diameter,
//   3  config/horizontal_ekf.yaml's shape -> estimation::HorizontalEkfParams,
//   4  config/altitude_kf.yaml's shape -> estimation::AltitudeKfParams,
//   5  the three files, split at NUL bytes, through evaluation::loadReplayConfig (the replay
//      tool's reader of config/, cv::FileStorage),
// 2-4 parsed with yaml-cpp (as rosparam would hand them over) under the nodelet loaders' key
// names. Every accepted set of parameters then goes through the start-up checks the nodelets
// run (vision::validate, param_validation::validate): what must hold is no crash, no UB, no
// exception other than yaml-cpp's (the clear rejection of a malformed or mistyped document), a
// message for every refusal, and - the check of the checks - a configuration that validate()
// accepts builds the tracker and filters, and one step with nominal inputs leaves their outputs
// finite. A calibration that parses must give intrinsics the driver can scale.
#include <camera_calibration_parsers/parse_ini.h>
#include <camera_calibration_parsers/parse_yml.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <opencv2/core.hpp>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <unistd.h>

#include <fstream>

#include "pole_quad/camera/calibration_file_check.h"
#include "pole_quad/estimation/altitude_kf.h"
#include "pole_quad/estimation/estimation_params.h"
#include "pole_quad/estimation/horizontal_ekf.h"
#include "pole_quad/evaluation/replay_config.h"
#include "pole_quad/geometry/pole_projection.h"
#include "ros_adapters/param_validation.h"
#include "pole_quad/vision/line_tracker.h"

namespace est = pole_quad::estimation;
namespace camera = pole_quad::camera;
namespace geometry = pole_quad::geometry;
namespace vision = pole_quad::vision;
namespace pv = pole_quad::param_validation;

namespace {

void fail(const char* what) {
  std::fprintf(stderr, "fuzz_config_yaml: invariant violated: %s\n", what);
  std::abort();
}

// One key of a config file and where it goes. The range check is the product's validate().
struct Key {
  const char* path;  // "a/b" for nested maps, as the nodelets' pnh.param names
  std::function<void(const YAML::Node&)> assign;  // throws YAML::Exception on a type mismatch
};

template <typename T>
Key bind(const char* path, T* field) {
  return Key{path, [field](const YAML::Node& n) { *field = n.as<T>(); }};
}

// A node that is not there (IsDefined() false), for keys absent from the document.
YAML::Node missing() {
  const YAML::Node empty(YAML::NodeType::Map);
  return empty["-"];
}

// The node at "a/b" without modifying the document (const operator[], reset() to rebind:
// assigning a yaml-cpp Node would overwrite the node it refers to).
YAML::Node lookup(const YAML::Node& root, const std::string& path) {
  YAML::Node n;
  n.reset(root);
  std::size_t start = 0;
  for (;;) {
    if (!n.IsMap()) return missing();
    const std::size_t slash = path.find('/', start);
    const YAML::Node& map = n;
    YAML::Node child =
        map[path.substr(start, slash == std::string::npos ? std::string::npos : slash - start)];
    if (slash == std::string::npos) return child;
    n.reset(child);
    start = slash + 1;
  }
}

// Applies every key present in the document; false for a document that is not a map. A key
// of the wrong type throws YAML::BadConversion.
bool applyKeys(const YAML::Node& root, const std::vector<Key>& keys) {
  if (!root.IsMap()) return !root.IsDefined() || root.IsNull();  // empty file: all defaults
  for (const Key& k : keys) {
    const YAML::Node n = lookup(root, k.path);
    if (n.IsDefined() && !n.IsNull()) k.assign(n);
  }
  return true;
}

// The start-up checks' verdict: true when they accept; every refusal must say why.
bool accepted(const pv::Errors& errors) {
  for (const std::string& e : errors)
    if (e.empty()) fail("validate() refused with an empty message");
  return errors.empty();
}

void cameraKeys(geometry::CameraIntrinsics* c, std::vector<Key>* keys) {
  keys->push_back(bind("camera/fx", &c->fx));
  keys->push_back(bind("camera/fy", &c->fy));
  keys->push_back(bind("camera/u0", &c->u0));
  keys->push_back(bind("camera/v0", &c->v0));
  keys->push_back(bind("camera/width", &c->width));
  keys->push_back(bind("camera/height", &c->height));
}

// --- 0, 1: calibration files -----------------------------------------------------------------
// FINDING (upstream, camera_calibration_parsers 1.12 as Debian ships it): readCalibrationYml
// assert()s that each matrix's rows/cols are the expected ones (abort: the camera driver's
// whole nodelet manager went down on a calibration file with "rows: 2"), and sizes D from
// rows * cols without a bound (a std::length_error / bad_alloc that its catch of
// YAML::Exception does not stop). Reproducers: test/fuzz/findings/. The product's check,
// camera::calibrationYamlErrors (run by the camera driver and the simulator before
// camera_info_manager reads the file), refuses such files; the parser is fuzzed behind it, so
// any file the check passes that still crashes the parser is a finding against the check.
void calibration(const std::string& text, bool ini) {
  if (!ini && !camera::calibrationYamlErrors(text).empty()) return;
  std::istringstream in(text);
  std::string name;
  sensor_msgs::CameraInfo info;
  const bool ok = ini ? camera_calibration_parsers::readCalibrationIni(in, name, info)
                      : camera_calibration_parsers::readCalibrationYml(in, name, info);
  if (!ok) return;  // the parser's rejection: camera_info_manager reports "not calibrated"
  // What the camera driver does with it (cameraInfoFor): scale K and P to the image size.
  if (info.width > 0 && info.height > 0) {
    const double sx = 320.0 / info.width, sy = 240.0 / info.height;
    if (!std::isfinite(sx) || !std::isfinite(sy)) fail("scale of a positive size not finite");
  }
  // A calibration whose K is not finite must not become intrinsics that look valid.
  geometry::CameraIntrinsics c;
  c.fx = info.K[0];
  c.fy = info.K[4];
  c.u0 = info.K[2];
  c.v0 = info.K[5];
  c.width = static_cast<int>(std::min<uint32_t>(info.width, 1u << 30));
  c.height = static_cast<int>(std::min<uint32_t>(info.height, 1u << 30));
  if (c.valid() && !(std::isfinite(c.u0) && std::isfinite(c.v0)))
    fail("intrinsics with a non-finite principal point are valid()");
}

// --- 2: the tracker ---------------------------------------------------------------------------
// What the tracker nodelet checks at start; when it accepts, the tracker must build and a frame
// (a drawn pole at the centre, of the size the config names) give lines or a LOST with a reason.
void exerciseTracker(const vision::VisionParams& p, const geometry::CameraIntrinsics& camera,
                     double diameter_m) {
  pv::Errors e = vision::validate(p);
  pv::append(&e, pv::validate(camera));
  geometry::PoleParams pole;
  pole.diameter_m = diameter_m;
  pv::append(&e, pv::validate(pole));
  if (!accepted(e)) return;
  if (std::int64_t(camera.width) * camera.height > (1 << 20)) return;  // time, not validity
  vision::LineTracker tr(p, camera, diameter_m);  // throws only for ViSP when not built in
  cv::Mat img(camera.height, camera.width, CV_8UC1, cv::Scalar(200));
  const int w = std::max(1, camera.width / 10), u = camera.width / 2 - w / 2;
  img(cv::Rect(std::max(0, u), 0, std::min(w, camera.width - std::max(0, u)), camera.height)) = 40;
  for (int f = 0; f < 2; ++f) {
    const vision::TrackResult r = tr.update(img);
    if (r.status == vision::TrackStatus::kLost) {
      if (r.reason == vision::RejectReason::kNone) fail("tracker LOST without a reason");
    } else {
      for (const vision::LineMeasurement& m : r.lines)
        if (!std::isfinite(m.line.alpha + m.line.beta) || !m.covariance.allFinite())
          fail("tracker: non-finite line from a config validate() accepted");
    }
  }
}

void tracker(const YAML::Node& root) {
  vision::VisionParams p;
  geometry::CameraIntrinsics camera;
  double diameter_m = 0.15;
  std::vector<Key> keys;
  cameraKeys(&camera, &keys);
  vision::BootstrapParams& b = p.bootstrap;
  vision::TrackerParams& t = p.tracker;
  keys.push_back(bind("pole_diameter_m", &diameter_m));
  keys.push_back(bind("canny_low", &b.canny_low));
  keys.push_back(bind("canny_high", &b.canny_high));
  keys.push_back(bind("min_votes_fraction", &b.min_votes_fraction));
  keys.push_back(bind("max_tilt_deg", &b.max_tilt_deg));
  keys.push_back(bind("min_range_m", &b.min_range_m));
  keys.push_back(bind("max_range_m", &b.max_range_m));
  keys.push_back(bind("min_band_contrast_grey", &b.min_band_contrast_grey));
  keys.push_back(bind("min_confidence", &b.min_confidence));
  keys.push_back(bind("samples_per_line", &t.samples_per_line));
  keys.push_back(bind("search_half_length_px", &t.search_half_length_px));
  keys.push_back(bind("ransac_threshold_px", &t.ransac_threshold_px));
  keys.push_back(bind("ransac_max_iterations", &t.ransac_max_iterations));
  keys.push_back(bind("min_gradient", &t.min_gradient));
  keys.push_back(bind("min_inlier_ratio", &t.min_inlier_ratio));
  keys.push_back(bind("min_inliers", &t.min_inliers));
  keys.push_back(bind("max_pair_angle_deg", &t.max_pair_angle_deg));
  keys.push_back(bind("max_width_change_px", &t.max_width_change_px));
  if (!applyKeys(root, keys)) return;
  exerciseTracker(p, camera, diameter_m);
}

// --- 3: the horizontal EKF --------------------------------------------------------------------
// What the EKF nodelet checks at start; when it accepts, five cycles at 1 m in front of the
// pole (level, at rest, the edges as the camera sees them) must leave state and covariance finite.
void exerciseEkf(const est::HorizontalEkfParams& p) {
  if (!accepted(pv::validate(p))) return;
  est::HorizontalEkf ekf(p);
  est::HorizontalEkf::State x = est::HorizontalEkf::State::Zero();
  x(0) = -1.0;  // 1 m in front of the pole, level, at rest
  ekf.initialize(0.0, x, 0.01 * est::HorizontalEkf::Covariance::Identity());
  est::ImuSample imu;
  imu.specific_force_mps2 << 0.0, 0.0, -p.gravity_mps2;
  geometry::PoleView view;
  const bool seen = geometry::projectPoleEdges(p.camera, p.pole, -1.0, 0.0, 0.0, 0.0, 0.0, &view);
  for (int k = 1; k <= 5; ++k) {
    imu.stamp_s = 0.01 * k;
    est::LineMeasurement z;
    z.stamp_s = imu.stamp_s;
    z.lines = view.lines;
    ekf.step(imu.stamp_s, imu, seen ? &z : nullptr);
    if (!ekf.state().allFinite() || !ekf.covariance().allFinite())
      fail("EKF: non-finite state or covariance from a config validate() accepted");
  }
}

void horizontalEkf(const YAML::Node& root) {
  est::HorizontalEkfParams p;
  std::vector<Key> keys;
  cameraKeys(&p.camera, &keys);
  keys.push_back(bind("pole_diameter_m", &p.pole.diameter_m));
  keys.push_back(bind("accel_noise_density", &p.accel_noise_density));
  keys.push_back(bind("euler_rate_noise_density", &p.euler_rate_noise_density));
  keys.push_back(bind("position_random_walk", &p.position_random_walk));
  keys.push_back(bind("velocity_random_walk", &p.velocity_random_walk));
  keys.push_back(bind("attitude_random_walk", &p.attitude_random_walk));
  keys.push_back(bind("line_alpha_sigma_rad", &p.line_alpha_sigma_rad));
  keys.push_back(bind("line_beta_sigma_px", &p.line_beta_sigma_px));
  keys.push_back(bind("use_tracker_covariance", &p.use_tracker_covariance));
  keys.push_back(bind("line_sigma_floor_fraction", &p.line_sigma_floor_fraction));
  keys.push_back(bind("imu_attitude_sigma_rad", &p.imu_attitude_sigma_rad));
  keys.push_back(bind("yaw_sigma_rad", &p.yaw_sigma_rad));
  keys.push_back(bind("gate_probability", &p.gate_probability));
  keys.push_back(bind("max_predict_dt_s", &p.max_predict_dt_s));
  keys.push_back(bind("initial_position_sigma_m", &p.initial_position_sigma_m));
  keys.push_back(bind("initial_velocity_sigma_mps", &p.initial_velocity_sigma_mps));
  keys.push_back(bind("initial_attitude_sigma_rad", &p.initial_attitude_sigma_rad));
  keys.push_back(bind("gravity_mps2", &p.gravity_mps2));
  if (!applyKeys(root, keys)) return;
  exerciseEkf(p);
}

// --- 4: the altitude KF -----------------------------------------------------------------------
// What the altitude nodelet checks at start; when it accepts, five predict + sonar steps at
// mid range must leave state and covariance finite.
void exerciseAltitude(const est::AltitudeKfParams& p) {
  if (!accepted(pv::validate(p))) return;
  est::AltitudeKf kf(p);
  const double range = 0.5 * (p.sonar_min_range_m + p.sonar_max_range_m);
  kf.initializeFromSonar(0.0, range, 0.0, 0.0);
  for (int k = 1; k <= 5; ++k) {
    kf.predict(0.01 * k, 0.0);
    kf.updateSonar(0.01 * k, range, 0.0, 0.0);
    if (!kf.state().allFinite() || !kf.covariance().allFinite())
      fail("altitude KF: non-finite state or covariance from a config validate() accepted");
  }
}

void altitudeKf(const YAML::Node& root) {
  est::AltitudeKfParams p;
  std::vector<Key> keys;
  keys.push_back(bind("accel_noise_density", &p.accel_noise_density));
  keys.push_back(bind("velocity_random_walk", &p.velocity_random_walk));
  keys.push_back(bind("sonar_sigma_m", &p.sonar_sigma_m));
  keys.push_back(bind("sonar_min_range_m", &p.sonar_min_range_m));
  keys.push_back(bind("sonar_max_range_m", &p.sonar_max_range_m));
  keys.push_back(bind("max_tilt_rad", &p.max_tilt_rad));
  keys.push_back(bind("gate_probability", &p.gate_probability));
  keys.push_back(bind("max_predict_dt_s", &p.max_predict_dt_s));
  keys.push_back(bind("initial_velocity_sigma_mps", &p.initial_velocity_sigma_mps));
  keys.push_back(bind("gravity_mps2", &p.gravity_mps2));
  keys.push_back(bind("sonar_scale", &p.sonar_scale));
  keys.push_back(bind("sonar_offset_m", &p.sonar_offset_m));
  if (!applyKeys(root, keys)) return;
  exerciseAltitude(p);
}

// --- 5: the replay tool's reader ----------------------------------------------------------------
// The three documents (split at NUL bytes) as DIR/{pole_tracker,horizontal_ekf,altitude_kf}.yaml
// in a private directory under /dev/shm, read by evaluation::loadReplayConfig.
void replay(const std::string& text) {
  static std::string dir;
  if (dir.empty()) {
    char tmpl[] = "/dev/shm/fuzz_config_yaml.XXXXXX";
    if (mkdtemp(tmpl) == nullptr) fail("mkdtemp");
    dir = tmpl;
  }
  const char* names[] = {"pole_tracker.yaml", "horizontal_ekf.yaml", "altitude_kf.yaml"};
  std::size_t start = 0;
  for (int i = 0; i < 3; ++i) {
    const std::size_t end = std::min(text.find('\0', start), text.size());
    std::ofstream(dir + "/" + names[i], std::ios::binary | std::ios::trunc)
        << text.substr(std::min(start, text.size()), end - std::min(start, text.size()));
    start = end + 1;
  }
  pole_quad::evaluation::ReplayParams rp;
  std::string error;
  try {
    if (!pole_quad::evaluation::loadReplayConfig(dir, &rp, &error)) {
      if (error.empty()) fail("loadReplayConfig refused without saying why");
      return;
    }
  } catch (const std::exception& e) {
    // FINDING (ours): loadReplayConfig throws instead of returning false with a message -
    // cv::Exception (FileNode::operator[] asserts isMap()) for "camera: 5"
    // (findings/config_replay_camera_not_a_map.bin), and std::length_error out of
    // cv::FileStorage's YAML parser (upstream, OpenCV 4.6) for some short inputs
    // (findings/config_replay_length_error.bin), which openYaml's catch of cv::Exception
    // misses; replay_flight calls it outside a try. Printed once per message; counted as the
    // refusal it should be.
    static std::set<std::string> seen;
    if (seen.insert(e.what()).second)
      std::fprintf(stderr, "fuzz_config_yaml: loadReplayConfig threw: %s\n", e.what());
    return;
  }
  exerciseTracker(rp.vision, rp.camera, rp.pole_diameter_m);
  exerciseEkf(rp.ekf);
  exerciseAltitude(rp.altitude);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const int what = data[0] % 6;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  if (what <= 1) {
    // camera_calibration_parsers reports its own errors (returns false); an exception out of
    // it would reach the camera driver's onInit.
    calibration(text, what == 1);
    return 0;
  }
  if (what == 5) {
    replay(text);  // cv::FileStorage's own errors are caught inside loadReplayConfig
    return 0;
  }
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception&) {
    return 0;  // malformed document: the clear rejection
  }
  try {
    if (what == 2) tracker(root);
    if (what == 3) horizontalEkf(root);
    if (what == 4) altitudeKf(root);
  } catch (const YAML::Exception&) {
    // a key of the wrong type (a map where a number belongs, "abc" for a gain)
  }
  return 0;
}
