#include "pole_quad/camera/file_frame_source.h"

#include <sys/stat.h>
#include <cctype>
#include <cstdio>
#include <sstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "pole_quad/camera/camera_error.h"

namespace pole_quad {
namespace camera {
namespace {

bool fileExists(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

// Converts any decoded image to mono8 into *out (in place when *out already fits).
bool toMono8(const cv::Mat& in, cv::Mat* out) {
  if (in.empty()) return false;
  cv::Mat src = in;
  if (in.depth() != CV_8U) {
    // 16-bit footage: keep the top 8 bits, as a camera's 8-bit mode would.
    in.convertTo(src, CV_8U, in.depth() == CV_16U ? 1.0 / 256.0 : 1.0);
  }
  out->create(in.rows, in.cols, CV_8UC1);
  switch (src.channels()) {
    case 1:
      src.copyTo(*out);
      return true;
    case 3:
      cv::cvtColor(src, *out, cv::COLOR_BGR2GRAY);
      return true;
    case 4:
      cv::cvtColor(src, *out, cv::COLOR_BGRA2GRAY);
      return true;
    default:
      return false;
  }
}

}  // namespace

bool isSequencePattern(const std::string& path) { return path.find('%') != std::string::npos; }

std::string formatSequencePath(const std::string& pattern, int index) {
  // Hand-written check rather than a regex: the accepted grammar is tiny and the message says
  // exactly what was wrong.
  int conversions = 0;
  for (size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i] != '%') continue;
    if (i + 1 < pattern.size() && pattern[i + 1] == '%') {
      ++i;
      continue;
    }
    size_t j = i + 1;
    while (j < pattern.size() && (std::isdigit(static_cast<unsigned char>(pattern[j])) != 0)) ++j;
    if (j >= pattern.size() || (pattern[j] != 'd' && pattern[j] != 'i' && pattern[j] != 'u') ||
        j - i > 4) {
      throw CameraError(CameraError::Kind::kFileSource,
                        "image sequence pattern '" + pattern +
                            "' must hold one integer conversion such as %04d (and %% for a "
                            "literal percent)");
    }
    ++conversions;
    i = j;
  }
  if (conversions != 1) {
    throw CameraError(CameraError::Kind::kFileSource, "image sequence pattern '" + pattern +
                                                          "' holds " + std::to_string(conversions) +
                                                          " integer conversions; it needs one");
  }
  char buffer[4096];
  const int n = std::snprintf(buffer, sizeof(buffer), pattern.c_str(), index);
  if (n < 0 || n >= static_cast<int>(sizeof(buffer))) {
    throw CameraError(CameraError::Kind::kFileSource, "image sequence path too long");
  }
  return std::string(buffer, static_cast<size_t>(n));
}

FileFrameSource::FileFrameSource(const FileSourceParams& params) : params_(params) {}

FileFrameSource::~FileFrameSource() { stop(); }

void FileFrameSource::start() {
  if (running_) return;
  if (!(params_.rate_hz > 0.0)) {
    throw CameraError(CameraError::Kind::kFileSource, "file source rate must be positive (got " +
                                                          std::to_string(params_.rate_hz) + " Hz)");
  }
  if (params_.path.empty()) {
    throw CameraError(CameraError::Kind::kFileSource,
                      "file source needs a path: an image sequence pattern such as "
                      "dir/image.%04d.pgm or a video file");
  }
  sequence_ = isSequencePattern(params_.path);
  if (sequence_) {
    const std::string first = formatSequencePath(params_.path, params_.start_index);
    if (!fileExists(first)) {  // checked first: OpenCV would also log a warning per attempt
      throw CameraError(CameraError::Kind::kFileSource,
                        "no first frame " + first + " of image sequence " + params_.path);
    }
    const cv::Mat m = cv::imread(first, cv::IMREAD_GRAYSCALE);
    if (m.empty()) {
      throw CameraError(CameraError::Kind::kFileSource, "cannot decode first frame " + first +
                                                            " of image sequence " + params_.path);
    }
    width_ = m.cols;
    height_ = m.rows;
    next_index_ = params_.start_index;
  } else {
    if (!fileExists(params_.path)) {
      throw CameraError(CameraError::Kind::kFileSource, "no video file " + params_.path);
    }
    video_ = std::make_unique<cv::VideoCapture>(params_.path);
    if (!video_->isOpened()) {
      video_.reset();
      throw CameraError(CameraError::Kind::kFileSource, "OpenCV cannot open video " + params_.path);
    }
    width_ = static_cast<int>(video_->get(cv::CAP_PROP_FRAME_WIDTH));
    height_ = static_cast<int>(video_->get(cv::CAP_PROP_FRAME_HEIGHT));
    if (width_ <= 0 || height_ <= 0) {
      video_.reset();
      throw CameraError(CameraError::Kind::kFileSource,
                        "video " + params_.path + " reports no frame size");
    }
  }
  frames_in_pass_ = 0;
  frames_per_pass_ = 0;
  loops_ = 0;
  delivered_ = 0;
  running_ = true;
}

void FileFrameSource::stop() {
  running_ = false;
  video_.reset();
}

bool FileFrameSource::rewind(GrabResult* result) {
  if (frames_per_pass_ == 0) frames_per_pass_ = frames_in_pass_;
  if (!params_.loop || frames_in_pass_ == 0) {
    result->status = GrabStatus::kEndOfStream;
    result->message = "end of " + params_.path + " after " + std::to_string(delivered_) +
                      " frames" + (params_.loop ? " (no readable frame in the last pass)" : "");
    return false;
  }
  ++loops_;
  frames_in_pass_ = 0;
  if (sequence_) {
    next_index_ = params_.start_index;
    return true;
  }
  video_ = std::make_unique<cv::VideoCapture>(params_.path);
  if (!video_->isOpened()) {
    result->status = GrabStatus::kFailed;
    result->message = "cannot reopen video " + params_.path + " to loop";
    return false;
  }
  return true;
}

bool FileFrameSource::readSequenceFrame(cv::Mat* image, GrabResult* result) {
  for (int attempt = 0; attempt < 2; ++attempt) {
    const std::string path = formatSequencePath(params_.path, next_index_);
    if (!fileExists(path)) {
      if (!rewind(result)) return false;
      continue;
    }
    ++next_index_;
    const cv::Mat m = cv::imread(path, cv::IMREAD_GRAYSCALE);
    if (m.empty()) {
      result->status = GrabStatus::kTransientError;
      result->message = "cannot decode " + path + " (skipped)";
      return false;
    }
    if (m.cols != width_ || m.rows != height_) {
      result->status = GrabStatus::kTransientError;
      result->message = path + " is " + std::to_string(m.cols) + "x" + std::to_string(m.rows) +
                        ", the sequence started at " + std::to_string(width_) + "x" +
                        std::to_string(height_) + " (skipped)";
      return false;
    }
    if (!toMono8(m, image)) {
      result->status = GrabStatus::kTransientError;
      result->message = "cannot convert " + path + " to mono8 (skipped)";
      return false;
    }
    return true;
  }
  result->status = GrabStatus::kEndOfStream;
  result->message = "no frames in " + params_.path;
  return false;
}

bool FileFrameSource::readVideoFrame(cv::Mat* image, GrabResult* result) {
  for (int attempt = 0; attempt < 2; ++attempt) {
    if (!video_->read(decoded_) || decoded_.empty()) {
      if (!rewind(result)) return false;
      continue;
    }
    if (decoded_.cols != width_ || decoded_.rows != height_ || !toMono8(decoded_, image)) {
      result->status = GrabStatus::kTransientError;
      result->message = "undecodable or resized frame in " + params_.path + " (skipped)";
      return false;
    }
    return true;
  }
  result->status = GrabStatus::kEndOfStream;
  result->message = "no frames in " + params_.path;
  return false;
}

GrabResult FileFrameSource::grab(double /*timeout_s*/, cv::Mat* image, FrameInfo* info) {
  GrabResult result;
  if (!running_) {
    result.status = GrabStatus::kFailed;
    result.message = "file source " + params_.path + " is not started";
    return result;
  }
  const bool ok = sequence_ ? readSequenceFrame(image, &result) : readVideoFrame(image, &result);
  if (!ok) return result;
  ++frames_in_pass_;
  if (info != nullptr) {
    info->stamp_s = static_cast<double>(delivered_) / params_.rate_hz;
    info->clock = StampClock::kSourceTime;
    info->sequence = static_cast<uint32_t>(delivered_);
    info->dropped = 0;
    info->width = width_;
    info->height = height_;
  }
  ++delivered_;
  result.status = GrabStatus::kFrame;
  return result;
}

std::string FileFrameSource::description() const {
  std::ostringstream s;
  s << (sequence_ ? "image sequence " : "video ") << params_.path << ' ' << width_ << 'x' << height_
    << " @ " << params_.rate_hz << " Hz" << (params_.loop ? " looping" : "");
  return s.str();
}

}  // namespace camera
}  // namespace pole_quad
