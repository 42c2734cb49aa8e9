// Parameters of the camera front end: the paper's PS3-Eye-class USB camera run at 320x240 and
// 100 Hz (Sec. VI), the V4L2 controls the paper adjusts through the USB driver (exposure, gain,
// frame rate), and the file source that replays recorded footage through the same path.
#pragma once

#include <string>

namespace pole_quad {
namespace camera {

// Which pixel formats the V4L2 capture may negotiate; both are converted to mono8.
enum class PixelFormatPreference {
  kAuto,  // GREY if the device offers it at the requested mode, else YUYV
  kYuyv,  // YUYV 4:2:2 only (what the PS3 Eye's ov534 driver offers)
  kGrey,  // 8-bit greyscale only
};

struct CaptureParams {
  std::string device = "/dev/video0";  // device node; /dev/v4l/by-id/... survives renumbering
  int width = 320;                     // requested image width [px]
  int height = 240;                    // requested image height [px]
  double rate_hz = 100.0;              // requested frame rate [Hz] (the paper's 100 Hz)
  PixelFormatPreference pixel_format = PixelFormatPreference::kAuto;
  int buffer_count = 4;  // mmap streaming buffers requested [-]; 4 = 40 ms of slack at 100 Hz
  // A refused rate is an error unless the device's nearest offered rate is within this
  // relative tolerance [-] (drivers report 1/100 s as e.g. 1/100 or 10000/1000000).
  double rate_tolerance = 0.02;
};

// V4L2 controls, in the device's own units (queried ranges clamp them). A control the device
// does not have is reported as unsupported, not an error. Fixed exposure and gain by default:
// auto exposure changes the image brightness under the tracker, which hurts its edge search.
struct CameraControls {
  bool auto_exposure = false;  // V4L2_CID_EXPOSURE_AUTO (aperture priority when true)
  // V4L2_CID_EXPOSURE_ABSOLUTE [100 us] or V4L2_CID_EXPOSURE [device units; PS3 Eye 0-255].
  // 80 = 8 ms on UVC cameras: under the 10 ms frame period, so the rate holds at 100 Hz.
  int exposure = 80;
  bool auto_gain = false;                // V4L2_CID_AUTOGAIN
  int gain = 20;                         // V4L2_CID_GAIN [device units]
  bool auto_white_balance = false;       // V4L2_CID_AUTO_WHITE_BALANCE
  int white_balance_temperature = 4600;  // V4L2_CID_WHITE_BALANCE_TEMPERATURE [K]
};

// Recorded footage: a printf-style image sequence ("dir/image.%04d.pgm") or a video file that
// OpenCV's VideoCapture can open. The path is a sequence when it contains a '%' conversion.
struct FileSourceParams {
  std::string path;        // sequence pattern or video file
  double rate_hz = 100.0;  // playback rate [Hz]; frame n is stamped n / rate_hz after the start
  bool loop = false;       // restart at the first frame after the last one
  int start_index = 0;     // first index substituted into a sequence pattern [-]
};

// Everything the camera driver nodelet reads (config/camera.yaml; cfg/CameraDriver.cfg holds the
// reconfigurable part, the rest is read at start).
struct CameraDriverParams {
  std::string source = "v4l2";  // v4l2 (live camera) or file (recorded footage)
  CaptureParams capture;        // device, width, height, frame_rate, pixel_format, buffer_count
  FileSourceParams file;        // file_path, loop, start_index (playback rate: frame_rate)
  CameraControls controls;
  std::string frame_id = "camera_optical";
  std::string camera_name = "ps3eye";
  std::string camera_info_url = "package://pole_quad/config/camera_ps3eye_320x240.yaml";
  double reconnect_period_s = 1.0;  // between attempts to reopen a lost camera [s]
  double grab_timeout_s = 0.2;      // wait for one frame before counting a timeout [s]
  // The live camera's calibration must be for the streamed width x height.
  bool require_matching_calibration = true;
};

}  // namespace camera
}  // namespace pole_quad
