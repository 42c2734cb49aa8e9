#include "pole_quad/camera/camera_error.h"

namespace pole_quad {
namespace camera {

const char* toString(CameraError::Kind kind) {
  switch (kind) {
    case CameraError::Kind::kDeviceAbsent:
      return "device absent";
    case CameraError::Kind::kDeviceBusy:
      return "device busy";
    case CameraError::Kind::kPermission:
      return "permission denied";
    case CameraError::Kind::kNotACamera:
      return "not a streaming capture device";
    case CameraError::Kind::kModeRefused:
      return "mode refused";
    case CameraError::Kind::kIo:
      return "I/O error";
    case CameraError::Kind::kFileSource:
      return "file source error";
  }
  return "unknown error";
}

}  // namespace camera
}  // namespace pole_quad
