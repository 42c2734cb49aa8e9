// Parameter tables (params/param_table.h) of the camera intrinsics and the pole, read by the
// tracker and the horizontal EKF (camera/* and pole_diameter_m).
#pragma once

#include "pole_quad/geometry/camera_model.h"
#include "pole_quad/geometry/pole_model.h"
#include "pole_quad/params/param_table.h"

namespace pole_quad {
namespace geometry {

// fx, fy, u0, v0, width, height (included under "camera/"). u0 <= width and v0 <= height are
// cross-field checks (param_validation.h), not ranges.
const params::Table<CameraIntrinsics>& cameraIntrinsicsParamTable();
// The same under "camera/", as the tracker's and the EKF's YAML name them.
const params::Table<CameraIntrinsics>& prefixedCameraParamTable();
// pole_diameter_m.
const params::Table<PoleParams>& poleParamTable();

// The table's ranges, each name prefixed, plus u0 <= width and v0 <= height.
std::vector<std::string> validate(const CameraIntrinsics& c, const std::string& prefix = "camera/");
// Only the cross-field checks (for a table that includes the camera's).
std::vector<std::string> cameraCrossFieldErrors(const CameraIntrinsics& c,
                                                const std::string& prefix);

}  // namespace geometry
}  // namespace pole_quad
