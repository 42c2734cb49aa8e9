// A fake V4L2 camera behind the V4l2Io interface: it answers the ioctls a streaming capture
// makes (capabilities, format/size/interval enumeration, S_FMT, S_PARM, buffers, controls)
// like a small UVC/gspca driver, and lets a test produce frames, drop them, flag errors,
// fail a dequeue or unplug the device. Shared by the unit tests and the camera benchmark.
#pragma once

#include <fcntl.h>
#include <linux/videodev2.h>
#include <sys/mman.h>
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <deque>
#include <map>
#include <string>
#include <vector>

#include "pole_quad/camera/pixel_conversion.h"
#include "pole_quad/camera/v4l2_io.h"

namespace pole_quad {
namespace camera {
namespace testing {

struct FakeMode {
  uint32_t pixel_format;
  uint32_t width, height;
  std::vector<uint32_t> rates_hz;
};

struct FakeControl {
  int32_t minimum, maximum, value;
};

class FakeV4l2Device : public V4l2Io {
 public:
  FakeV4l2Device() {
    // A PS3 Eye (ov534) as the gspca driver presents it: YUYV only.
    modes = {{kFourccYuyv, 640, 480, {60, 50, 40, 30, 15}},
             {kFourccYuyv, 320, 240, {187, 150, 137, 125, 100, 75, 60, 50, 37, 30}}};
    controls[V4L2_CID_EXPOSURE] = {0, 255, 120};
    controls[V4L2_CID_GAIN] = {0, 63, 20};
    controls[V4L2_CID_AUTOGAIN] = {0, 1, 1};
    controls[V4L2_CID_AUTO_WHITE_BALANCE] = {0, 1, 1};
    controls[V4L2_CID_EXPOSURE_AUTO] = {0, 1, 0};
  }

  // ---- what the test configures
  std::string path = "/dev/video0";
  bool present = true;        // false: open fails with ENOENT, an open device fails ENODEV
  bool busy = false;          // open succeeds, S_FMT/REQBUFS fail with EBUSY
  bool busy_on_open = false;  // open itself fails with EBUSY (exclusive drivers)
  bool capture_capable = true;
  bool monotonic_stamps = true;
  bool rate_settable = true;
  uint32_t adjust_to_width = 0;  // S_FMT answers this size instead of the request (0: honest)
  std::vector<FakeMode> modes;
  std::map<uint32_t, FakeControl> controls;
  std::deque<int> dqbuf_errnos;  // errors the next VIDIOC_DQBUF calls return, in order
  int streamon_errno = 0;
  uint32_t buffers_granted = 0;  // 0: as requested
  bool fill_frames = true;       // false: produce() leaves the pixels (benchmarks)
  // Stepwise sizes (160x120 to 640x480, step 16) with continuous intervals (5 to 120 Hz) for
  // the first mode's format, as some UVC and platform drivers report them.
  bool stepwise = false;

  // ---- what the test observes
  int open_count = 0;
  int fds_open = 0;
  bool streaming = false;
  size_t mapped = 0;
  uint32_t width = 0, height = 0, pixel_format = 0;
  double rate_hz = 0.0;

  // Fills the oldest queued buffer with a frame whose luma at (x, y) is (x + y + seed) & 255
  // (chroma 128) and makes it ready to dequeue. Returns false when no buffer is queued (the
  // driver would drop the frame: it still consumes a sequence number).
  bool produce(double stamp_s, uint8_t seed = 0, bool error_flag = false, uint32_t bytes = 0) {
    const uint32_t seq = next_sequence_++;
    if (queued_.empty()) return false;
    const uint32_t i = queued_.front();
    queued_.pop_front();
    Buf& b = bufs_[i];
    const uint32_t bpp = pixel_format == kFourccGrey ? 1 : 2;
    for (uint32_t y = 0; fill_frames && y < height; ++y) {
      uint8_t* row = b.data.data() + static_cast<size_t>(y) * width * bpp;
      for (uint32_t x = 0; x < width; ++x) {
        const uint8_t luma = static_cast<uint8_t>((x + y + seed) & 255);
        if (bpp == 1) {
          row[x] = luma;
        } else {
          row[2 * x] = luma;
          row[2 * x + 1] = 128;
        }
      }
    }
    b.info = v4l2_buffer{};
    b.info.index = i;
    b.info.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    b.info.memory = V4L2_MEMORY_MMAP;
    b.info.sequence = seq;
    b.info.bytesused = bytes != 0 ? bytes : width * height * bpp;
    b.info.length = static_cast<uint32_t>(b.data.size());
    b.info.flags = (monotonic_stamps ? V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC : 0) |
                   (error_flag ? V4L2_BUF_FLAG_ERROR : 0) | V4L2_BUF_FLAG_DONE;
    b.info.timestamp.tv_sec = static_cast<time_t>(std::floor(stamp_s));
    b.info.timestamp.tv_usec =
        static_cast<suseconds_t>(std::lround((stamp_s - std::floor(stamp_s)) * 1e6));
    done_.push_back(i);
    return true;
  }
  // The driver lost frames: skips sequence numbers.
  void skipSequence(uint32_t n) { next_sequence_ += n; }

  // ---- V4l2Io
  int open(const char* p, int /*flags*/) override {
    if (!present || path != p) return setErrno(ENOENT);
    if (busy_on_open) return setErrno(EBUSY);
    ++open_count;
    ++fds_open;
    return 42;
  }
  int close(int fd) override {
    if (fd != 42) return setErrno(EBADF);
    --fds_open;
    // The last close releases the queue, as real drivers do (a replugged camera starts afresh).
    streaming = false;
    queued_.clear();
    done_.clear();
    return 0;
  }
  void* mmap(size_t length, int /*fd*/, off_t offset) override {
    const size_t i = static_cast<size_t>(offset) / kPage;
    if (!present || i >= bufs_.size() || length > bufs_[i].data.size()) {
      errno = present ? EINVAL : ENODEV;
      return MAP_FAILED;
    }
    ++mapped;
    return bufs_[i].data.data();
  }
  int munmap(void* /*address*/, size_t /*length*/) override {
    if (mapped > 0) --mapped;
    return 0;
  }
  int poll(int /*fd*/, int /*timeout_ms*/, bool* hangup) override {
    // Never sleeps: a frame is ready or it is a timeout.
    *hangup = !present;
    if (!present) return 1;
    return done_.empty() && dqbuf_errnos.empty() ? 0 : 1;
  }
  int ioctl(int /*fd*/, unsigned long request, void* arg) override {
    if (!present) return setErrno(ENODEV);
    switch (request) {
      case VIDIOC_QUERYCAP: {
        auto* c = static_cast<v4l2_capability*>(arg);
        *c = v4l2_capability{};
        std::strncpy(reinterpret_cast<char*>(c->driver), "fake", sizeof(c->driver) - 1);
        std::strncpy(reinterpret_cast<char*>(c->card), "Fake PS3 Eye", sizeof(c->card) - 1);
        c->device_caps =
            capture_capable ? (V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_STREAMING) : V4L2_CAP_META_CAPTURE;
        c->capabilities = c->device_caps | V4L2_CAP_DEVICE_CAPS;
        return 0;
      }
      case VIDIOC_ENUM_FMT: {
        auto* f = static_cast<v4l2_fmtdesc*>(arg);
        const auto formats = formatList();
        if (f->index >= formats.size()) return setErrno(EINVAL);
        f->pixelformat = formats[f->index];
        return 0;
      }
      case VIDIOC_ENUM_FRAMESIZES: {
        auto* s = static_cast<v4l2_frmsizeenum*>(arg);
        if (stepwise) {
          if (s->index > 0) return setErrno(EINVAL);
          s->type = V4L2_FRMSIZE_TYPE_STEPWISE;
          s->stepwise = v4l2_frmsize_stepwise{160, 640, 16, 120, 480, 16};
          return 0;
        }
        uint32_t k = 0;
        for (const FakeMode& m : modes) {
          if (m.pixel_format != s->pixel_format) continue;
          if (k++ == s->index) {
            s->type = V4L2_FRMSIZE_TYPE_DISCRETE;
            s->discrete.width = m.width;
            s->discrete.height = m.height;
            return 0;
          }
        }
        return setErrno(EINVAL);
      }
      case VIDIOC_ENUM_FRAMEINTERVALS: {
        auto* v = static_cast<v4l2_frmivalenum*>(arg);
        if (stepwise) {
          if (v->index > 0) return setErrno(EINVAL);
          v->type = V4L2_FRMIVAL_TYPE_CONTINUOUS;
          v->stepwise.min = v4l2_fract{1, 120};
          v->stepwise.max = v4l2_fract{1, 5};
          v->stepwise.step = v4l2_fract{1, 1};
          return 0;
        }
        const FakeMode* m = find(v->pixel_format, v->width, v->height);
        if (m == nullptr || v->index >= m->rates_hz.size()) return setErrno(EINVAL);
        v->type = V4L2_FRMIVAL_TYPE_DISCRETE;
        v->discrete.numerator = 1;
        v->discrete.denominator = m->rates_hz[v->index];
        return 0;
      }
      case VIDIOC_S_FMT: {
        if (busy || streaming) return setErrno(EBUSY);
        auto* f = static_cast<v4l2_format*>(arg);
        const FakeMode* m = find(f->fmt.pix.pixelformat, f->fmt.pix.width, f->fmt.pix.height);
        if (m == nullptr) m = &modes.front();  // drivers adjust rather than fail
        pixel_format = m->pixel_format;
        width = adjust_to_width != 0 ? adjust_to_width : m->width;
        height = m->height;
        if (stepwise) {
          width = std::min(640u, std::max(160u, f->fmt.pix.width / 16 * 16));
          height = std::min(480u, std::max(120u, f->fmt.pix.height / 16 * 16));
        }
        f->fmt.pix.pixelformat = pixel_format;
        f->fmt.pix.width = width;
        f->fmt.pix.height = height;
        f->fmt.pix.bytesperline = width * (pixel_format == kFourccGrey ? 1 : 2);
        f->fmt.pix.sizeimage = f->fmt.pix.bytesperline * height;
        return 0;
      }
      case VIDIOC_S_PARM: {
        if (!rate_settable) return setErrno(EINVAL);
        auto* p = static_cast<v4l2_streamparm*>(arg);
        const double want = static_cast<double>(p->parm.capture.timeperframe.denominator) /
                            p->parm.capture.timeperframe.numerator;
        const FakeMode* m = find(pixel_format, width, height);
        double best = 30.0;
        if (stepwise) best = std::min(120.0, std::max(5.0, want));
        if (m != nullptr && !stepwise) {
          for (uint32_t r : m->rates_hz) {
            if (std::abs(r - want) < std::abs(best - want)) best = r;
          }
        }
        rate_hz = best;
        p->parm.capture.capability = V4L2_CAP_TIMEPERFRAME;
        p->parm.capture.timeperframe.numerator = 1;
        p->parm.capture.timeperframe.denominator = static_cast<uint32_t>(best);
        return 0;
      }
      case VIDIOC_REQBUFS: {
        auto* r = static_cast<v4l2_requestbuffers*>(arg);
        if (r->memory != V4L2_MEMORY_MMAP) return setErrno(EINVAL);
        if (r->count == 0) {
          bufs_.clear();
          queued_.clear();
          done_.clear();
          return 0;
        }
        if (busy) return setErrno(EBUSY);
        queued_.clear();
        done_.clear();
        if (buffers_granted != 0) r->count = buffers_granted;
        const size_t bytes = static_cast<size_t>(width) * height * 2;
        bufs_.assign(r->count, Buf{});
        for (Buf& b : bufs_) b.data.assign(bytes, 0);
        return 0;
      }
      case VIDIOC_QUERYBUF: {
        auto* b = static_cast<v4l2_buffer*>(arg);
        if (b->index >= bufs_.size()) return setErrno(EINVAL);
        b->length = static_cast<uint32_t>(bufs_[b->index].data.size());
        b->m.offset = b->index * kPage;
        return 0;
      }
      case VIDIOC_QBUF: {
        auto* b = static_cast<v4l2_buffer*>(arg);
        if (b->index >= bufs_.size()) return setErrno(EINVAL);
        queued_.push_back(b->index);
        return 0;
      }
      case VIDIOC_DQBUF: {
        if (!dqbuf_errnos.empty()) {
          const int e = dqbuf_errnos.front();
          dqbuf_errnos.pop_front();
          return setErrno(e);
        }
        if (done_.empty()) return setErrno(EAGAIN);
        const uint32_t i = done_.front();
        done_.pop_front();
        *static_cast<v4l2_buffer*>(arg) = bufs_[i].info;
        return 0;
      }
      case VIDIOC_STREAMON:
        if (streamon_errno != 0) return setErrno(streamon_errno);
        streaming = true;
        next_sequence_ = 0;
        return 0;
      case VIDIOC_STREAMOFF:
        streaming = false;
        queued_.clear();
        done_.clear();
        return 0;
      case VIDIOC_QUERYCTRL: {
        auto* q = static_cast<v4l2_queryctrl*>(arg);
        auto it = controls.find(q->id);
        if (it == controls.end()) return setErrno(EINVAL);
        q->minimum = it->second.minimum;
        q->maximum = it->second.maximum;
        q->flags = 0;
        return 0;
      }
      case VIDIOC_S_CTRL: {
        auto* c = static_cast<v4l2_control*>(arg);
        auto it = controls.find(c->id);
        if (it == controls.end()) return setErrno(EINVAL);
        if (c->value < it->second.minimum || c->value > it->second.maximum) {
          return setErrno(ERANGE);
        }
        it->second.value = c->value;
        return 0;
      }
      default:
        return setErrno(ENOTTY);
    }
  }

 private:
  static constexpr size_t kPage = 4096 * 64;
  struct Buf {
    std::vector<uint8_t> data;
    v4l2_buffer info{};
  };
  static int setErrno(int e) {
    errno = e;
    return -1;
  }
  std::vector<uint32_t> formatList() const {
    std::vector<uint32_t> f;
    for (const FakeMode& m : modes) {
      bool seen = false;
      for (uint32_t x : f) seen = seen || x == m.pixel_format;
      if (!seen) f.push_back(m.pixel_format);
    }
    return f;
  }
  const FakeMode* find(uint32_t fmt, uint32_t w, uint32_t h) const {
    for (const FakeMode& m : modes) {
      if (m.pixel_format == fmt && m.width == w && m.height == h) return &m;
    }
    return nullptr;
  }
  std::vector<Buf> bufs_;
  std::deque<uint32_t> queued_, done_;
  uint32_t next_sequence_ = 0;
};

}  // namespace testing
}  // namespace camera
}  // namespace pole_quad
