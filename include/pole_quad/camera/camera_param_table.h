// Parameter table (params/param_table.h) of the camera driver, named as config/camera.yaml and
// cfg/CameraDriver.cfg spell them.
#pragma once

#include "pole_quad/camera/camera_params.h"
#include "pole_quad/params/param_table.h"

namespace pole_quad {
namespace camera {

const params::Table<CameraDriverParams>& cameraDriverParamTable();

}  // namespace camera
}  // namespace pole_quad
