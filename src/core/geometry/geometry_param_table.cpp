#include "pole_quad/geometry/geometry_param_table.h"

namespace pole_quad {
namespace geometry {

using params::Change;
using params::closed;
using params::positive;

const params::Table<CameraIntrinsics>& cameraIntrinsicsParamTable() {
  static const params::Table<CameraIntrinsics> t = [] {
    params::Table<CameraIntrinsics> t;
    using C = CameraIntrinsics;
    t.add("width", POLE_QUAD_MEMBER(C, width), closed(16, 8192), "px", Change::kStartup,
          "Image width of the calibration");
    t.add("height", POLE_QUAD_MEMBER(C, height), closed(16, 8192), "px", Change::kStartup,
          "Image height of the calibration");
    t.add("fx", POLE_QUAD_MEMBER(C, fx), positive(1e5), "px", Change::kStartup,
          "Focal length in x (as the camera driver's camera_info_url calibration)");
    t.add("fy", POLE_QUAD_MEMBER(C, fy), positive(1e5), "px", Change::kStartup,
          "Focal length in y");
    t.add("u0", POLE_QUAD_MEMBER(C, u0), closed(0.0, 8192.0), "px", Change::kStartup,
          "Principal point column (at most width)");
    t.add("v0", POLE_QUAD_MEMBER(C, v0), closed(0.0, 8192.0), "px", Change::kStartup,
          "Principal point row (at most height)");
    return t;
  }();
  return t;
}

const params::Table<CameraIntrinsics>& prefixedCameraParamTable() {
  static const params::Table<CameraIntrinsics> t = [] {
    params::Table<CameraIntrinsics> t;
    t.include(
        cameraIntrinsicsParamTable(), [](CameraIntrinsics& c) -> CameraIntrinsics& { return c; },
        "camera/");
    return t;
  }();
  return t;
}

const params::Table<PoleParams>& poleParamTable() {
  static const params::Table<PoleParams> t = [] {
    params::Table<PoleParams> t;
    t.add("pole_diameter_m", POLE_QUAD_MEMBER(PoleParams, diameter_m), positive(2.0), "m",
          Change::kStartup, "Diameter of the pole (sets the expected width and the range)");
    return t;
  }();
  return t;
}

std::vector<std::string> validate(const CameraIntrinsics& c, const std::string& prefix) {
  std::vector<std::string> e;
  for (const std::string& m : params::validate(cameraIntrinsicsParamTable(), c)) {
    e.push_back(prefix + m);
  }
  const std::vector<std::string> x = cameraCrossFieldErrors(c, prefix);
  e.insert(e.end(), x.begin(), x.end());
  return e;
}

std::vector<std::string> cameraCrossFieldErrors(const CameraIntrinsics& c,
                                                const std::string& prefix) {
  std::vector<std::string> e;
  if (!(c.u0 <= c.width)) {
    e.push_back(prefix + "u0 = " + params::formatNumber(c.u0) + " (must be in [0, " + prefix +
                "width = " + std::to_string(c.width) + "])");
  }
  if (!(c.v0 <= c.height)) {
    e.push_back(prefix + "v0 = " + params::formatNumber(c.v0) + " (must be in [0, " + prefix +
                "height = " + std::to_string(c.height) + "])");
  }
  return e;
}

}  // namespace geometry
}  // namespace pole_quad
