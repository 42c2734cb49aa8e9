#include "pole_quad/camera/v4l2_capture.h"

#include <fcntl.h>
#include <linux/videodev2.h>
#include <sys/mman.h>
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <sstream>

#include "pole_quad/camera/camera_error.h"
#include "pole_quad/camera/pixel_conversion.h"

namespace pole_quad {
namespace camera {
namespace {

std::string errnoText(int err) {
  std::ostringstream s;
  s << std::strerror(err) << " (errno " << err << ")";
  return s.str();
}

std::string formatRate(double hz) {
  std::ostringstream s;
  s << std::round(hz * 100.0) / 100.0;
  return s.str();
}

double rateFromInterval(const v4l2_fract& f) {
  return f.numerator == 0 ? 0.0 : static_cast<double>(f.denominator) / f.numerator;
}

std::vector<uint32_t> acceptedFormats(PixelFormatPreference p) {
  switch (p) {
    case PixelFormatPreference::kYuyv:
      return {kFourccYuyv};
    case PixelFormatPreference::kGrey:
      return {kFourccGrey};
    case PixelFormatPreference::kAuto:
      break;
  }
  return {kFourccGrey, kFourccYuyv};  // GREY first: the conversion is a plain copy
}

bool rateOffered(const V4l2Mode& m, double hz, double tol) {
  if (m.rates_hz.empty() && m.max_rate_hz <= 0.0) return true;  // driver lists none: try it
  for (double r : m.rates_hz) {
    if (std::abs(r - hz) <= tol * hz) return true;
  }
  return m.max_rate_hz > 0.0 && hz >= m.min_rate_hz * (1.0 - tol) &&
         hz <= m.max_rate_hz * (1.0 + tol);
}

}  // namespace

std::string describeModes(const std::vector<V4l2Mode>& modes) {
  if (modes.empty()) return "(the device lists no modes)";
  std::ostringstream s;
  for (size_t i = 0; i < modes.size(); ++i) {
    const V4l2Mode& m = modes[i];
    if (i > 0) s << "; ";
    s << fourccToString(m.pixel_format) << ' ' << m.width << 'x' << m.height;
    if (!m.rates_hz.empty()) {
      s << " @ ";
      for (size_t k = 0; k < m.rates_hz.size(); ++k) {
        s << (k > 0 ? ", " : "") << formatRate(m.rates_hz[k]);
      }
      s << " Hz";
    } else if (m.max_rate_hz > 0.0) {
      s << " @ " << formatRate(m.min_rate_hz) << "-" << formatRate(m.max_rate_hz) << " Hz";
    }
    if (!isConvertibleToMono8(m.pixel_format)) s << " (not convertible to mono8)";
  }
  return s.str();
}

V4l2Capture::V4l2Capture(const CaptureParams& params, std::shared_ptr<V4l2Io> io)
    : params_(params), io_(std::move(io)) {}

V4l2Capture::~V4l2Capture() { stop(); }

std::string V4l2Capture::modeRequest() const {
  std::ostringstream s;
  s << params_.width << 'x' << params_.height << " @ " << formatRate(params_.rate_hz) << " Hz in ";
  const auto formats = acceptedFormats(params_.pixel_format);
  for (size_t i = 0; i < formats.size(); ++i) {
    s << (i > 0 ? " or " : "") << fourccToString(formats[i]);
  }
  return s.str();
}

void V4l2Capture::fail(const std::string& call, int err) {
  std::string where = params_.device + (card_.empty() ? "" : " (" + card_ + ")");
  std::string text = call + " on " + where + " failed: " + errnoText(err);
  CameraError::Kind kind = CameraError::Kind::kIo;
  if (err == ENOENT || err == ENODEV || err == ENXIO) {
    kind = CameraError::Kind::kDeviceAbsent;
    text += "; is the camera plugged in and the device path right?";
  } else if (err == EBUSY) {
    kind = CameraError::Kind::kDeviceBusy;
    text += "; another process is using the camera (check with fuser " + params_.device + ")";
  } else if (err == EACCES || err == EPERM) {
    kind = CameraError::Kind::kPermission;
    text += "; is the user in the 'video' group?";
  } else if (err == ENOSPC) {
    text += "; not enough USB bandwidth: move other cameras off this bus or lower the rate";
  }
  stop();
  throw CameraError(kind, text);
}

void V4l2Capture::start() {
  if (streaming_) return;
  openDevice();
  enumerateModes();
  negotiateFormat();
  negotiateRate();
  startStreaming();
}

void V4l2Capture::openDevice() {
  card_.clear();
  fd_ = io_->open(params_.device.c_str(), O_RDWR | O_NONBLOCK);
  if (fd_ < 0) fail("open", errno);
  v4l2_capability cap{};
  if (io_->ioctl(fd_, VIDIOC_QUERYCAP, &cap) < 0) {
    const int err = errno;
    if (err == ENODEV) fail("VIDIOC_QUERYCAP", err);
    stop();
    throw CameraError(
        CameraError::Kind::kNotACamera,
        params_.device + " is not a V4L2 device (VIDIOC_QUERYCAP: " + errnoText(err) + ")");
  }
  card_ = std::string(reinterpret_cast<const char*>(cap.card),
                      strnlen(reinterpret_cast<const char*>(cap.card), sizeof(cap.card)));
  const uint32_t caps =
      (cap.capabilities & V4L2_CAP_DEVICE_CAPS) ? cap.device_caps : cap.capabilities;
  if (!(caps & V4L2_CAP_VIDEO_CAPTURE) || !(caps & V4L2_CAP_STREAMING)) {
    const std::string name = params_.device + " (" + card_ + ")";
    stop();
    throw CameraError(CameraError::Kind::kNotACamera,
                      name +
                          " has no video capture with streaming I/O (it may be the "
                          "metadata node of a camera: try the other /dev/video* of it)");
  }
}

void V4l2Capture::enumerateModes() {
  modes_.clear();
  for (uint32_t fi = 0;; ++fi) {
    v4l2_fmtdesc fd{};
    fd.index = fi;
    fd.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    if (io_->ioctl(fd_, VIDIOC_ENUM_FMT, &fd) < 0) break;
    bool any_size = false;
    for (uint32_t si = 0;; ++si) {
      v4l2_frmsizeenum fs{};
      fs.index = si;
      fs.pixel_format = fd.pixelformat;
      if (io_->ioctl(fd_, VIDIOC_ENUM_FRAMESIZES, &fs) < 0) break;
      V4l2Mode m;
      m.pixel_format = fd.pixelformat;
      if (fs.type == V4L2_FRMSIZE_TYPE_DISCRETE) {
        m.width = static_cast<int>(fs.discrete.width);
        m.height = static_cast<int>(fs.discrete.height);
      } else {
        // Stepwise/continuous sizes: only the requested size matters, if it is in range.
        const auto& sw = fs.stepwise;
        const uint32_t w = params_.width, h = params_.height;
        if (w < sw.min_width || w > sw.max_width || h < sw.min_height || h > sw.max_height) {
          m.width = static_cast<int>(sw.max_width);
          m.height = static_cast<int>(sw.max_height);
        } else {
          m.width = params_.width;
          m.height = params_.height;
        }
      }
      for (uint32_t ii = 0;; ++ii) {
        v4l2_frmivalenum iv{};
        iv.index = ii;
        iv.pixel_format = fd.pixelformat;
        iv.width = static_cast<uint32_t>(m.width);
        iv.height = static_cast<uint32_t>(m.height);
        if (io_->ioctl(fd_, VIDIOC_ENUM_FRAMEINTERVALS, &iv) < 0) break;
        if (iv.type == V4L2_FRMIVAL_TYPE_DISCRETE) {
          const double r = rateFromInterval(iv.discrete);
          if (r > 0.0) m.rates_hz.push_back(r);
        } else {
          // Longest interval is the lowest rate.
          m.min_rate_hz = rateFromInterval(iv.stepwise.max);
          m.max_rate_hz = rateFromInterval(iv.stepwise.min);
          break;
        }
      }
      std::sort(m.rates_hz.rbegin(), m.rates_hz.rend());
      modes_.push_back(m);
      any_size = true;
      if (fs.type != V4L2_FRMSIZE_TYPE_DISCRETE) break;
    }
    if (!any_size) {
      // Drivers without VIDIOC_ENUM_FRAMESIZES: the format is offered at unknown sizes.
      V4l2Mode m;
      m.pixel_format = fd.pixelformat;
      m.width = params_.width;
      m.height = params_.height;
      modes_.push_back(m);
    }
  }
}

void V4l2Capture::negotiateFormat() {
  const auto formats = acceptedFormats(params_.pixel_format);
  const V4l2Mode* chosen = nullptr;
  for (uint32_t f : formats) {
    for (const V4l2Mode& m : modes_) {
      if (m.pixel_format == f && m.width == params_.width && m.height == params_.height &&
          rateOffered(m, params_.rate_hz, params_.rate_tolerance)) {
        chosen = &m;
        break;
      }
    }
    if (chosen != nullptr) break;
  }
  const std::string refused = "mode " + modeRequest() + " refused by " + params_.device + " (" +
                              card_ + "); offered: " + describeModes(modes_);
  if (chosen == nullptr) {
    stop();
    throw CameraError(CameraError::Kind::kModeRefused, refused);
  }
  v4l2_format fmt{};
  fmt.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  fmt.fmt.pix.width = static_cast<uint32_t>(chosen->width);
  fmt.fmt.pix.height = static_cast<uint32_t>(chosen->height);
  fmt.fmt.pix.pixelformat = chosen->pixel_format;
  fmt.fmt.pix.field = V4L2_FIELD_NONE;
  if (io_->ioctl(fd_, VIDIOC_S_FMT, &fmt) < 0) fail("VIDIOC_S_FMT", errno);
  // Drivers adjust a format they cannot do instead of failing: check what was set.
  if (static_cast<int>(fmt.fmt.pix.width) != params_.width ||
      static_cast<int>(fmt.fmt.pix.height) != params_.height ||
      !isConvertibleToMono8(fmt.fmt.pix.pixelformat)) {
    std::ostringstream s;
    s << refused << " (the driver answered " << fourccToString(fmt.fmt.pix.pixelformat) << ' '
      << fmt.fmt.pix.width << 'x' << fmt.fmt.pix.height << ")";
    stop();
    throw CameraError(CameraError::Kind::kModeRefused, s.str());
  }
  pixel_format_ = fmt.fmt.pix.pixelformat;
  width_ = static_cast<int>(fmt.fmt.pix.width);
  height_ = static_cast<int>(fmt.fmt.pix.height);
  bytes_per_line_ = static_cast<int>(fmt.fmt.pix.bytesperline);
}

void V4l2Capture::negotiateRate() {
  rate_hz_ = params_.rate_hz;
  rate_set_by_driver_ = false;
  v4l2_streamparm parm{};
  parm.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  parm.parm.capture.timeperframe.numerator = 1000;
  parm.parm.capture.timeperframe.denominator =
      static_cast<uint32_t>(std::lround(params_.rate_hz * 1000.0));
  if (io_->ioctl(fd_, VIDIOC_S_PARM, &parm) < 0) {
    const int err = errno;
    if (err == EINVAL || err == ENOTTY) return;  // no frame-rate control: runs at its own rate
    fail("VIDIOC_S_PARM", err);
  }
  if (!(parm.parm.capture.capability & V4L2_CAP_TIMEPERFRAME)) return;
  const double set = rateFromInterval(parm.parm.capture.timeperframe);
  if (set <= 0.0) return;
  if (std::abs(set - params_.rate_hz) > params_.rate_tolerance * params_.rate_hz) {
    const std::string text = "mode " + modeRequest() + " refused by " + params_.device + " (" +
                             card_ + "): the driver set " + formatRate(set) +
                             " Hz; offered: " + describeModes(modes_);
    stop();
    throw CameraError(CameraError::Kind::kModeRefused, text);
  }
  rate_hz_ = set;
  rate_set_by_driver_ = true;
}

void V4l2Capture::startStreaming() {
  v4l2_requestbuffers req{};
  req.count = static_cast<uint32_t>(std::max(2, params_.buffer_count));
  req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  req.memory = V4L2_MEMORY_MMAP;
  if (io_->ioctl(fd_, VIDIOC_REQBUFS, &req) < 0) fail("VIDIOC_REQBUFS", errno);
  if (req.count < 2) fail("VIDIOC_REQBUFS (fewer than 2 buffers granted)", ENOMEM);
  buffers_.assign(req.count, Buffer{});
  for (uint32_t i = 0; i < req.count; ++i) {
    v4l2_buffer b{};
    b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    b.memory = V4L2_MEMORY_MMAP;
    b.index = i;
    if (io_->ioctl(fd_, VIDIOC_QUERYBUF, &b) < 0) fail("VIDIOC_QUERYBUF", errno);
    void* p = io_->mmap(b.length, fd_, static_cast<off_t>(b.m.offset));
    if (p == MAP_FAILED) fail("mmap", errno);
    buffers_[i].start = p;
    buffers_[i].length = b.length;
  }
  for (uint32_t i = 0; i < req.count; ++i) {
    v4l2_buffer b{};
    b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    b.memory = V4L2_MEMORY_MMAP;
    b.index = i;
    if (io_->ioctl(fd_, VIDIOC_QBUF, &b) < 0) fail("VIDIOC_QBUF", errno);
  }
  int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  if (io_->ioctl(fd_, VIDIOC_STREAMON, &type) < 0) fail("VIDIOC_STREAMON", errno);
  streaming_ = true;
  sequence_.reset();
  consecutive_dequeue_errors_ = 0;
  pending_failure_.clear();
}

void V4l2Capture::stop() {
  if (fd_ >= 0 && streaming_) {
    int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    io_->ioctl(fd_, VIDIOC_STREAMOFF, &type);  // best effort: the device may be gone
  }
  streaming_ = false;
  for (Buffer& b : buffers_) {
    if (b.start != nullptr) io_->munmap(b.start, b.length);
  }
  if (fd_ >= 0 && !buffers_.empty()) {
    v4l2_requestbuffers req{};
    req.count = 0;
    req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    req.memory = V4L2_MEMORY_MMAP;
    io_->ioctl(fd_, VIDIOC_REQBUFS, &req);
  }
  buffers_.clear();
  if (fd_ >= 0) io_->close(fd_);
  fd_ = -1;
}

GrabResult V4l2Capture::grab(double timeout_s, cv::Mat* image, FrameInfo* info) {
  GrabResult result;
  if (!streaming_) {
    result.status = GrabStatus::kFailed;
    result.message = params_.device + " is not streaming";
    return result;
  }
  if (!pending_failure_.empty()) {
    result.status = GrabStatus::kFailed;
    result.message = pending_failure_;
    return result;
  }
  bool hangup = false;
  const int timeout_ms = static_cast<int>(std::max(0.0, timeout_s) * 1000.0 + 0.5);
  const int ready = io_->poll(fd_, timeout_ms, &hangup);
  if (ready < 0) {
    result.status = GrabStatus::kFailed;
    result.message = "poll on " + params_.device + " failed: " + errnoText(errno);
    return result;
  }
  if (ready == 0) {
    result.status = GrabStatus::kTimeout;
    result.message =
        "no frame from " + params_.device + " within " + std::to_string(timeout_ms) + " ms";
    return result;
  }
  v4l2_buffer b{};
  b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  b.memory = V4L2_MEMORY_MMAP;
  if (io_->ioctl(fd_, VIDIOC_DQBUF, &b) < 0) {
    const int err = errno;
    if (err == EAGAIN && !hangup) {
      result.status = GrabStatus::kTimeout;
      result.message = "no frame ready on " + params_.device;
      return result;
    }
    if (err == EIO) {
      ++dequeue_errors_;
      if (++consecutive_dequeue_errors_ < kMaxConsecutiveDequeueErrors) {
        result.status = GrabStatus::kTransientError;
        result.message = "VIDIOC_DQBUF on " + params_.device + ": " + errnoText(err);
        return result;
      }
    }
    result.status = GrabStatus::kFailed;
    result.message =
        "VIDIOC_DQBUF on " + params_.device + " failed: " +
        (hangup && err == EAGAIN ? std::string("device reported an error") : errnoText(err)) +
        (err == ENODEV ? " (device lost: unplugged?)" : "");
    return result;
  }
  consecutive_dequeue_errors_ = 0;
  if (b.index >= buffers_.size()) {
    result.status = GrabStatus::kFailed;
    result.message = "VIDIOC_DQBUF returned buffer index " + std::to_string(b.index) + " of " +
                     std::to_string(buffers_.size());
    return result;
  }
  const uint32_t gap = sequence_.update(b.sequence);
  const bool flagged = (b.flags & V4L2_BUF_FLAG_ERROR) != 0;
  bool converted = false;
  if (!flagged) {
    converted = convertToMono8(static_cast<const uint8_t*>(buffers_[b.index].start),
                               std::min<size_t>(b.bytesused, buffers_[b.index].length),
                               pixel_format_, width_, height_, bytes_per_line_, image);
  }
  if (converted && info != nullptr) {
    info->stamp_s = static_cast<double>(b.timestamp.tv_sec) + 1e-6 * b.timestamp.tv_usec;
    const uint32_t ts = b.flags & V4L2_BUF_FLAG_TIMESTAMP_MASK;
    info->clock = (ts == V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC && info->stamp_s > 0.0)
                      ? StampClock::kMonotonic
                      : StampClock::kUnknown;
    info->sequence = b.sequence;
    info->dropped = gap;
    info->width = width_;
    info->height = height_;
  }
  // The buffer goes back to the driver at once; the frame already lives in *image.
  if (io_->ioctl(fd_, VIDIOC_QBUF, &b) < 0) {
    pending_failure_ = "VIDIOC_QBUF on " + params_.device + " failed: " + errnoText(errno);
  }
  if (!converted) {
    ++corrupt_frames_;
    result.status = GrabStatus::kTransientError;
    result.message = flagged ? "driver flagged frame " + std::to_string(b.sequence) + " as corrupt"
                             : "short frame " + std::to_string(b.sequence) + " (" +
                                   std::to_string(b.bytesused) + " bytes)";
    return result;
  }
  result.status = GrabStatus::kFrame;
  return result;
}

std::string V4l2Capture::description() const {
  std::ostringstream s;
  s << params_.device;
  if (!card_.empty()) s << " (" << card_ << ")";
  if (streaming_) {
    s << ' ' << width_ << 'x' << height_ << ' ' << fourccToString(pixel_format_) << " @ "
      << formatRate(rate_hz_) << " Hz" << (rate_set_by_driver_ ? "" : " (rate not settable)");
  }
  return s.str();
}

bool V4l2Capture::setControl(uint32_t id, int value, const char* name, ControlReport* report) {
  v4l2_queryctrl q{};
  q.id = id;
  if (io_->ioctl(fd_, VIDIOC_QUERYCTRL, &q) < 0 || (q.flags & V4L2_CTRL_FLAG_DISABLED)) {
    return false;
  }
  // Menus (the exposure mode) are not clamped: a neighbouring entry means something else.
  const bool menu = id == V4L2_CID_EXPOSURE_AUTO;
  const int clamped = menu ? value : std::min(std::max(value, q.minimum), q.maximum);
  v4l2_control c{};
  c.id = id;
  c.value = clamped;
  std::ostringstream s;
  if (menu && (value < q.minimum || value > q.maximum)) {
    ++report->failed;
    s << name << ": menu entry " << value << " not offered";
  } else if (io_->ioctl(fd_, VIDIOC_S_CTRL, &c) < 0) {
    ++report->failed;
    s << name << ": refused " << clamped << " (" << errnoText(errno) << ")";
  } else {
    ++report->applied;
    s << name << " = " << clamped;
    if (clamped != value) s << " (clamped from " << value << ")";
  }
  report->text += (report->text.empty() ? "" : "; ") + s.str();
  return true;
}

ControlReport V4l2Capture::applyControls(const CameraControls& c) {
  ControlReport r;
  if (fd_ < 0) {
    r.failed = 1;
    r.text = params_.device + " is not open";
    return r;
  }
  auto unsupported = [&r](const char* name) {
    ++r.unsupported;
    r.text += (r.text.empty() ? "" : "; ") + std::string(name) + ": not supported";
  };
  // Auto modes first: a manual value is refused (or inactive) while its auto mode is on.
  if (c.auto_exposure) {
    // UVC cameras offer aperture priority (3), gspca drivers such as the PS3 Eye's auto (0).
    ControlReport probe;
    if (!setControl(V4L2_CID_EXPOSURE_AUTO, V4L2_EXPOSURE_APERTURE_PRIORITY, "auto_exposure",
                    &probe)) {
      unsupported("auto_exposure");
    } else if (probe.failed > 0) {
      if (!setControl(V4L2_CID_EXPOSURE_AUTO, V4L2_EXPOSURE_AUTO, "auto_exposure", &r)) {
        unsupported("auto_exposure");
      }
    } else {
      r.applied += probe.applied;
      r.text += (r.text.empty() ? "" : "; ") + probe.text;
    }
  } else {
    if (!setControl(V4L2_CID_EXPOSURE_AUTO, V4L2_EXPOSURE_MANUAL, "auto_exposure", &r)) {
      unsupported("auto_exposure");
    }
    if (!setControl(V4L2_CID_EXPOSURE_ABSOLUTE, c.exposure, "exposure", &r) &&
        !setControl(V4L2_CID_EXPOSURE, c.exposure, "exposure", &r)) {
      unsupported("exposure");
    }
  }
  // UVC cameras may stretch the frame period for a long exposure unless told not to; the
  // control exists on UVC only, so its absence is not reported.
  setControl(V4L2_CID_EXPOSURE_AUTO_PRIORITY, 0, "exposure_auto_priority", &r);
  if (!setControl(V4L2_CID_AUTOGAIN, c.auto_gain ? 1 : 0, "auto_gain", &r)) {
    unsupported("auto_gain");
  }
  if (!c.auto_gain && !setControl(V4L2_CID_GAIN, c.gain, "gain", &r)) unsupported("gain");
  if (!setControl(V4L2_CID_AUTO_WHITE_BALANCE, c.auto_white_balance ? 1 : 0, "auto_white_balance",
                  &r)) {
    unsupported("auto_white_balance");
  }
  if (!c.auto_white_balance &&
      !setControl(V4L2_CID_WHITE_BALANCE_TEMPERATURE, c.white_balance_temperature,
                  "white_balance_temperature", &r)) {
    unsupported("white_balance_temperature");
  }
  return r;
}

}  // namespace camera
}  // namespace pole_quad
