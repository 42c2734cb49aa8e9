#include "pole_quad/camera/camera_param_table.h"

namespace pole_quad {
namespace camera {

using params::closed;
constexpr params::Change kS = params::Change::kStartup;
// The driver's RESTART level (streaming restarts) and CONTROLS level (set live) alike.
constexpr params::Change kR = params::Change::kReconfigurable;

const params::Table<CameraDriverParams>& cameraDriverParamTable() {
  static const params::Table<CameraDriverParams> t = [] {
    params::Table<CameraDriverParams> t;
    using D = CameraDriverParams;
    t.add("source", POLE_QUAD_MEMBER(D, source), {}, "", kR,
          "Frame source: v4l2 (live camera) or file (recorded footage)", {"v4l2", "file"});
    t.add("device", POLE_QUAD_MEMBER(D, capture.device), {}, "", kR,
          "V4L2 device node (a /dev/v4l/by-id/ path survives renumbering on replug)");
    t.add("width", POLE_QUAD_MEMBER(D, capture.width), closed(16, 4096), "px", kR, "Image width");
    t.add("height", POLE_QUAD_MEMBER(D, capture.height), closed(16, 4096), "px", kR,
          "Image height");
    t.add("frame_rate", POLE_QUAD_MEMBER(D, capture.rate_hz), closed(1.0, 500.0), "Hz", kR,
          "Frame rate (file source: playback rate)");
    t.add("pixel_format", POLE_QUAD_MEMBER(D, capture.pixel_format), {}, "", kR,
          "V4L2 pixel format: auto (GREY if offered, else YUYV), yuyv or grey",
          {"auto", "yuyv", "grey"});
    t.add("buffer_count", POLE_QUAD_MEMBER(D, capture.buffer_count), closed(2, 32), "-", kR,
          "mmap streaming buffers");
    t.add("file_path", POLE_QUAD_MEMBER(D, file.path), {}, "", kR,
          "File source: printf-style sequence (dir/image.%04d.pgm) or a video file");
    t.add("loop", POLE_QUAD_MEMBER(D, file.loop), {}, "", kR,
          "File source: restart at the first frame after the last");
    t.add("start_index", POLE_QUAD_MEMBER(D, file.start_index), closed(0, 100000000), "-", kR,
          "File source: first sequence index");
    t.add("auto_exposure", POLE_QUAD_MEMBER(D, controls.auto_exposure), {}, "", kR,
          "Auto exposure (off: brightness changes hurt the line tracker)");
    t.add("exposure", POLE_QUAD_MEMBER(D, controls.exposure), closed(0, 10000), "device units", kR,
          "Manual exposure (UVC: 100 us, keep it under the frame period; PS3 Eye: 0-255)");
    t.add("auto_gain", POLE_QUAD_MEMBER(D, controls.auto_gain), {}, "", kR, "Auto gain");
    t.add("gain", POLE_QUAD_MEMBER(D, controls.gain), closed(0, 1000), "device units", kR,
          "Manual gain");
    t.add("auto_white_balance", POLE_QUAD_MEMBER(D, controls.auto_white_balance), {}, "", kR,
          "Auto white balance");
    t.add("white_balance_temperature", POLE_QUAD_MEMBER(D, controls.white_balance_temperature),
          closed(1000, 10000), "K", kR, "Manual white balance temperature");
    t.add("frame_id", POLE_QUAD_MEMBER(D, frame_id), {}, "", kS, "frame_id of the images");
    t.add("camera_name", POLE_QUAD_MEMBER(D, camera_name), {}, "", kS,
          "Camera name for camera_info_manager");
    t.add("camera_info_url", POLE_QUAD_MEMBER(D, camera_info_url), {}, "", kS,
          "Calibration (camera_calibration_parsers YAML); for the live camera it must be for "
          "width x height");
    t.add("reconnect_period", POLE_QUAD_MEMBER(D, reconnect_period_s), closed(0.05, 60.0), "s", kS,
          "Between attempts to reopen a lost or absent camera");
    t.add("grab_timeout", POLE_QUAD_MEMBER(D, grab_timeout_s), closed(0.01, 1.0), "s", kS,
          "Wait for one frame before counting a timeout");
    t.add("require_matching_calibration", POLE_QUAD_MEMBER(D, require_matching_calibration), {}, "",
          kS, "Refuse to start the live camera with a calibration for another size");
    return t;
  }();
  return t;
}

}  // namespace camera
}  // namespace pole_quad
