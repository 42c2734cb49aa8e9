#include "pole_quad/camera/v4l2_io.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <unistd.h>
#include <cerrno>

namespace pole_quad {
namespace camera {

int SystemV4l2Io::open(const char* path, int flags) { return ::open(path, flags); }

int SystemV4l2Io::close(int fd) { return ::close(fd); }

int SystemV4l2Io::ioctl(int fd, unsigned long request, void* arg) {
  int r;
  do {
    r = ::ioctl(fd, request, arg);
  } while (r == -1 && errno == EINTR);
  return r;
}

void* SystemV4l2Io::mmap(size_t length, int fd, off_t offset) {
  return ::mmap(nullptr, length, PROT_READ | PROT_WRITE, MAP_SHARED, fd, offset);
}

int SystemV4l2Io::munmap(void* address, size_t length) { return ::munmap(address, length); }

int SystemV4l2Io::poll(int fd, int timeout_ms, bool* hangup) {
  pollfd p{};
  p.fd = fd;
  p.events = POLLIN;
  int r;
  do {
    r = ::poll(&p, 1, timeout_ms);
  } while (r == -1 && errno == EINTR);
  if (hangup != nullptr) *hangup = r > 0 && (p.revents & (POLLERR | POLLHUP | POLLNVAL)) != 0;
  return r;
}

}  // namespace camera
}  // namespace pole_quad
