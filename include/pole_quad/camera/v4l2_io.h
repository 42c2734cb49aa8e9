// The handful of system calls a V4L2 streaming capture makes (open, ioctl, mmap, poll), behind
// an interface so that the capture logic is tested against a fake device where no camera is
// attached. Return values and errno follow the POSIX calls they stand for.
#pragma once

#include <sys/types.h>
#include <cstddef>

namespace pole_quad {
namespace camera {

class V4l2Io {
 public:
  virtual ~V4l2Io() = default;
  // Like open(2): a descriptor, or -1 with errno set.
  virtual int open(const char* path, int flags) = 0;
  virtual int close(int fd) = 0;
  // Like ioctl(2); implementations retry EINTR themselves.
  virtual int ioctl(int fd, unsigned long request, void* arg) = 0;
  // Like mmap(2) of a buffer offset returned by VIDIOC_QUERYBUF: MAP_FAILED on error.
  virtual void* mmap(size_t length, int fd, off_t offset) = 0;
  virtual int munmap(void* address, size_t length) = 0;
  // Waits for a readable descriptor: >0 readable, 0 timeout, -1 error (errno). Sets *hangup
  // when the device reported POLLERR/POLLHUP (unplugged).
  virtual int poll(int fd, int timeout_ms, bool* hangup) = 0;
};

// The real system calls.
class SystemV4l2Io : public V4l2Io {
 public:
  int open(const char* path, int flags) override;
  int close(int fd) override;
  int ioctl(int fd, unsigned long request, void* arg) override;
  void* mmap(size_t length, int fd, off_t offset) override;
  int munmap(void* address, size_t length) override;
  int poll(int fd, int timeout_ms, bool* hangup) override;
};

}  // namespace camera
}  // namespace pole_quad
