// The interface every image source of the camera driver implements: the live V4L2 camera and
// recorded footage (image sequence or video). Frames are delivered as mono8 into a buffer the
// caller owns, so that a ROS adapter can hand in the message's own storage (no extra copy).
#pragma once

#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

namespace pole_quad {
namespace camera {

// The clock a frame's stamp_s is on.
enum class StampClock {
  kMonotonic,   // kernel CLOCK_MONOTONIC capture time (V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC)
  kUnknown,     // the driver's stamp is on no known clock; callers use their receipt time
  kSourceTime,  // file source: seconds since the first frame of the playback, n / rate_hz
};

struct FrameInfo {
  double stamp_s = 0.0;  // capture time on `clock` [s]
  StampClock clock = StampClock::kUnknown;
  uint32_t sequence = 0;  // driver sequence number (V4L2) or frame counter (file source)
  uint32_t dropped = 0;   // frames missing between the previous delivered frame and this one
  int width = 0;          // [px]
  int height = 0;         // [px]
};

enum class GrabStatus {
  kFrame,           // *image and *info hold a new frame
  kTimeout,         // no frame within the timeout (not an error by itself)
  kTransientError,  // one bad frame or dequeue error; streaming continues
  kEndOfStream,     // file source without looping reached its end
  kFailed,          // the source is unusable (device lost, fatal error): stop and reopen it
};

struct GrabResult {
  GrabStatus status = GrabStatus::kTimeout;
  std::string message;  // why, for every status but kFrame
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  // Opens and starts the source; throws CameraError with a user-actionable message.
  virtual void start() = 0;
  // Stops streaming and releases the device or file; safe to call twice.
  virtual void stop() = 0;
  virtual bool running() const = 0;
  // Waits up to timeout_s for the next frame (the file source never waits: pacing is the
  // caller's job, since the core reads no clocks). On kFrame, *image is a width x height CV_8UC1
  // image; when *image already has that size and type its buffer is written in place.
  virtual GrabResult grab(double timeout_s, cv::Mat* image, FrameInfo* info) = 0;
  // Negotiated image size [px] and frame rate [Hz]; valid after start().
  virtual int width() const = 0;
  virtual int height() const = 0;
  virtual double rateHz() const = 0;
  // One line describing the source and mode, e.g. "/dev/video0 320x240 YUYV @ 100 Hz".
  virtual std::string description() const = 0;
};

}  // namespace camera
}  // namespace pole_quad
