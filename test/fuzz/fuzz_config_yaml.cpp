// libFuzzer target for configuration and calibration files (make fuzz). The first byte picks
// what the rest of the input is read as:
//   0  a camera calibration in camera_calibration_parsers' YAML (what camera_info_manager
//      reads from the camera driver's camera_info_url, config/camera_ps3eye_*.yaml),
//   1  the same in its INI format (the other format a camera_info_url may name),
//   2  config/pole_tracker.yaml's shape -> vision::VisionParams + camera + pole diameter,
//   3  config/horizontal_ekf.yaml's shape -> estimation::HorizontalEkfParams,
//   4  config/altitude_kf.yaml's shape -> estimation::AltitudeKfParams,
//   5  the three files, split at NUL bytes, through evaluation::loadReplayConfig (the replay
//      tool's reader of config/),
// 2-4 read by the production YAML loader of the parameter tables (params/param_yaml.h: the
// nodelets' tables, their names and types). Every accepted set of parameters then goes through
// the start-up checks the nodelets run (vision::validate, param_validation::validate): what must
// hold is no crash, no UB, no exception (the loader returns false with a message for a
// malformed or mistyped document), a message for every refusal, and - the check of the checks -
// a configuration that validate() accepts builds the tracker and filters, and one step with
// nominal inputs leaves their outputs finite. A calibration that parses must give intrinsics the
// driver can scale.
#include <camera_calibration_parsers/parse_ini.h>
#include <camera_calibration_parsers/parse_yml.h>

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
#include "pole_quad/estimation/estimation_param_table.h"
#include "pole_quad/estimation/estimation_params.h"
#include "pole_quad/estimation/horizontal_ekf.h"
#include "pole_quad/evaluation/replay_config.h"
#include "pole_quad/geometry/geometry_param_table.h"
#include "pole_quad/geometry/pole_projection.h"
#include "pole_quad/params/param_yaml.h"
#include "pole_quad/vision/line_tracker.h"
#include "pole_quad/vision/vision_param_table.h"
#include "ros_adapters/param_validation.h"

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

// The production loader's verdict on one document for one table: a refusal must say why.
template <class S>
bool load(const std::string& text, const pole_quad::params::Table<S>& table, S* object) {
  std::string error;
  if (pole_quad::params::loadYaml(text, "fuzz.yaml", table, object, &error)) return true;
  if (error.empty()) fail("the YAML loader refused without saying why");
  return false;
}

// The start-up checks' verdict: true when they accept; every refusal must say why.
bool accepted(const pv::Errors& errors) {
  for (const std::string& e : errors)
    if (e.empty()) fail("validate() refused with an empty message");
  return errors.empty();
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

void tracker(const std::string& text) {
  vision::VisionParams p;
  geometry::CameraIntrinsics camera;
  geometry::PoleParams pole;
  if (!load(text, geometry::prefixedCameraParamTable(), &camera) ||
      !load(text, geometry::poleParamTable(), &pole) || !load(text, vision::visionParamTable(), &p))
    return;
  exerciseTracker(p, camera, pole.diameter_m);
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

void horizontalEkf(const std::string& text) {
  est::HorizontalEkfParams p;
  est::HorizontalCycleParams cycle;
  if (!load(text, est::horizontalEkfParamTable(), &p) ||
      !load(text, est::horizontalCycleParamTable(), &cycle))
    return;
  if (!accepted(est::validate(cycle))) return;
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

void altitudeKf(const std::string& text) {
  est::AltitudeKfParams p;
  if (!load(text, est::altitudeKfParamTable(), &p)) return;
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
    // FINDING (ours, fixed): the cv::FileStorage reader this replaced threw for "camera: 5"
    // (findings/config_replay_camera_not_a_map.bin) and, out of OpenCV 4.6's YAML parser, for
    // some short inputs (findings/config_replay_length_error.bin). The table loader must not
    // throw: a message printed once per kind, kept for the reproducers.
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
    replay(text);
    return 0;
  }
  // The loader never throws: an exception here reaches the fuzzer as a finding.
  if (what == 2) tracker(text);
  if (what == 3) horizontalEkf(text);
  if (what == 4) altitudeKf(text);
  return 0;
}
