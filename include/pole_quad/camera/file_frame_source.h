// Recorded footage as a frame source, so that replayed images travel the same path as live
// frames from the 100 Hz camera: a printf-style image sequence ("dir/image.%04d.pgm") or a
// video file read with OpenCV. Frame n is stamped n / rate_hz on the source's own time line.
#pragma once

#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "pole_quad/camera/camera_params.h"
#include "pole_quad/camera/frame_source.h"

namespace cv {
class VideoCapture;
}

namespace pole_quad {
namespace camera {

// True when the path is a sequence pattern (contains '%').
bool isSequencePattern(const std::string& path);
// Substitutes index into a pattern with exactly one integer conversion (%d, %04d, %5i, ...;
// "%%" is a literal percent). Throws CameraError(kFileSource) for any other pattern, so that
// a user-supplied string never reaches printf unchecked.
std::string formatSequencePath(const std::string& pattern, int index);

class FileFrameSource : public FrameSource {
 public:
  explicit FileFrameSource(const FileSourceParams& params);
  ~FileFrameSource() override;

  // Opens the footage and reads the first frame's size; throws CameraError(kFileSource).
  void start() override;
  void stop() override;
  bool running() const override { return running_; }
  // Never waits (timeout_s is ignored): the caller paces playback at rateHz().
  GrabResult grab(double timeout_s, cv::Mat* image, FrameInfo* info) override;
  int width() const override { return width_; }
  int height() const override { return height_; }
  double rateHz() const override { return params_.rate_hz; }
  std::string description() const override;

  // Completed passes through the footage (loops) and frames delivered since start().
  int loops() const { return loops_; }
  uint64_t delivered() const { return delivered_; }
  // Frames per pass, known after the first pass (0 before).
  int framesPerPass() const { return frames_per_pass_; }

 private:
  bool readSequenceFrame(cv::Mat* image, GrabResult* result);
  bool readVideoFrame(cv::Mat* image, GrabResult* result);
  bool rewind(GrabResult* result);

  FileSourceParams params_;
  bool sequence_ = false;
  bool running_ = false;
  std::unique_ptr<cv::VideoCapture> video_;
  cv::Mat decoded_;  // the video decoder's frame, reused
  int next_index_ = 0;
  int frames_in_pass_ = 0;
  int frames_per_pass_ = 0;
  int loops_ = 0;
  uint64_t delivered_ = 0;
  int width_ = 0, height_ = 0;
};

}  // namespace camera
}  // namespace pole_quad
