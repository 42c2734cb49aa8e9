// Error type of the camera front end: every failure to open, negotiate or stream is reported
// with a kind (so that callers can decide to retry) and a message a user can act on.
#pragma once

#include <stdexcept>
#include <string>

namespace pole_quad {
namespace camera {

class CameraError : public std::runtime_error {
 public:
  enum class Kind {
    kDeviceAbsent,  // no such device node (unplugged, wrong path)
    kDeviceBusy,    // EBUSY: another process holds the device or its streaming buffers
    kPermission,    // EACCES/EPERM on the device node
    kNotACamera,    // no video capture or no streaming capability
    kModeRefused,   // format, size or rate not offered; the message lists the offered modes
    kIo,            // any other system call failure
    kFileSource,    // recorded footage missing or unreadable
  };
  CameraError(Kind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}
  Kind kind() const { return kind_; }

 private:
  Kind kind_;
};

// Human-readable name of a kind ("device absent", ...), for logs and diagnostics.
const char* toString(CameraError::Kind kind);

}  // namespace camera
}  // namespace pole_quad
