// Live capture from a V4L2 camera (the paper's PS3 Eye at 320x240, 100 Hz, Sec. VI) with
// memory-mapped streaming buffers: mode negotiation against what the device offers, mono8
// conversion straight from the driver's buffer, kernel capture stamps and drop counting.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "pole_quad/camera/camera_params.h"
#include "pole_quad/camera/frame_source.h"
#include "pole_quad/camera/sequence_gap_counter.h"
#include "pole_quad/camera/v4l2_io.h"

namespace pole_quad {
namespace camera {

// One format and size the device offers, with its frame rates.
struct V4l2Mode {
  uint32_t pixel_format = 0;
  int width = 0;                                // [px]
  int height = 0;                               // [px]
  std::vector<double> rates_hz;                 // discrete rates [Hz]
  double min_rate_hz = 0.0, max_rate_hz = 0.0;  // stepwise/continuous range [Hz] (0: none)
};

// "YUYV 320x240 @ 125, 100, 75 Hz; ..." (formats not convertible to mono8 are marked).
std::string describeModes(const std::vector<V4l2Mode>& modes);

// Outcome of applying CameraControls: counts and one line per control.
struct ControlReport {
  int applied = 0;
  int unsupported = 0;  // the device has no such control (not an error)
  int failed = 0;       // the device refused the value
  std::string text;
};

class V4l2Capture : public FrameSource {
 public:
  // Consecutive dequeue errors (EIO) after which the stream is declared failed [-].
  static constexpr int kMaxConsecutiveDequeueErrors = 10;

  explicit V4l2Capture(const CaptureParams& params,
                       std::shared_ptr<V4l2Io> io = std::make_shared<SystemV4l2Io>());
  ~V4l2Capture() override;
  V4l2Capture(const V4l2Capture&) = delete;
  V4l2Capture& operator=(const V4l2Capture&) = delete;

  void start() override;
  void stop() override;
  bool running() const override { return streaming_; }
  GrabResult grab(double timeout_s, cv::Mat* image, FrameInfo* info) override;
  int width() const override { return width_; }
  int height() const override { return height_; }
  double rateHz() const override { return rate_hz_; }
  std::string description() const override;

  // Sets the controls on the open device (live while streaming); call after start().
  ControlReport applyControls(const CameraControls& controls);

  const std::vector<V4l2Mode>& offeredModes() const { return modes_; }
  uint32_t pixelFormat() const { return pixel_format_; }
  const SequenceGapCounter& sequence() const { return sequence_; }
  uint64_t corruptFrames() const { return corrupt_frames_; }  // flagged or short buffers
  uint64_t dequeueErrors() const { return dequeue_errors_; }  // VIDIOC_DQBUF failures (EIO)

 private:
  struct Buffer {
    void* start = nullptr;
    size_t length = 0;
  };
  void openDevice();
  void enumerateModes();
  void negotiateFormat();
  void negotiateRate();
  void startStreaming();
  std::string modeRequest() const;
  [[noreturn]] void fail(const std::string& call, int err);
  bool setControl(uint32_t id, int value, const char* name, ControlReport* report);

  CaptureParams params_;
  std::shared_ptr<V4l2Io> io_;
  int fd_ = -1;
  bool streaming_ = false;
  std::string card_;
  std::vector<V4l2Mode> modes_;
  std::vector<Buffer> buffers_;
  uint32_t pixel_format_ = 0;
  int width_ = 0, height_ = 0, bytes_per_line_ = 0;
  double rate_hz_ = 0.0;
  bool rate_set_by_driver_ = false;
  SequenceGapCounter sequence_;
  uint64_t corrupt_frames_ = 0, dequeue_errors_ = 0;
  int consecutive_dequeue_errors_ = 0;
  std::string pending_failure_;  // a requeue failed: the next grab reports it
};

}  // namespace camera
}  // namespace pole_quad
