#include "pole_quad/sim/sil_pty_link.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

namespace pole_quad {
namespace sim {

bool SilPtyLink::open() {
  close();
  const int fd = ::posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK);
  char name[128];
  if (fd < 0 || ::grantpt(fd) != 0 || ::unlockpt(fd) != 0 ||
      ::ptsname_r(fd, name, sizeof(name)) != 0) {
    error_ = std::string("cannot open a pseudo-terminal: ") + std::strerror(errno);
    if (fd >= 0) ::close(fd);
    return false;
  }
  master_ = fd;
  slave_path_ = name;
  // A new link next to the old one, renamed over it: the bridge never sees a half-made link.
  const std::string tmp = link_path_ + ".tmp";
  ::unlink(tmp.c_str());
  if (::symlink(slave_path_.c_str(), tmp.c_str()) != 0 ||
      ::rename(tmp.c_str(), link_path_.c_str()) != 0) {
    error_ = "cannot link " + link_path_ + ": " + std::strerror(errno);
    close();
    return false;
  }
  peer_seen_ = false;
  backlog_.clear();
  error_.clear();
  ++opens_;
  return true;
}

void SilPtyLink::close() {
  if (master_ < 0) return;
  ::close(master_);
  master_ = -1;
  peer_seen_ = false;
  backlog_.clear();
  // Only our own link is removed (another simulator may have replaced it meanwhile).
  char target[256];
  const ssize_t n = ::readlink(link_path_.c_str(), target, sizeof(target) - 1);
  if (n > 0 && std::string(target, static_cast<std::size_t>(n)) == slave_path_) {
    ::unlink(link_path_.c_str());
  }
}

std::size_t SilPtyLink::read(uint8_t* buf, std::size_t capacity) {
  if (master_ < 0) return 0;
  std::size_t total = 0;
  while (total < capacity) {
    const ssize_t n = ::read(master_, buf + total, capacity - total);
    if (n <= 0) {
      if (n < 0 && errno == EIO) peer_seen_ = false;  // the slave side was closed
      break;
    }
    peer_seen_ = true;
    total += static_cast<std::size_t>(n);
  }
  return total;
}

void SilPtyLink::write(const std::string& bytes) {
  if (master_ < 0 || !peer_seen_) return;
  backlog_ += bytes;
  constexpr std::size_t kMaxBacklog = 65536;
  if (backlog_.size() > kMaxBacklog) backlog_.erase(0, backlog_.size() - kMaxBacklog);
  while (!backlog_.empty()) {
    const ssize_t n = ::write(master_, backlog_.data(), backlog_.size());
    if (n <= 0) break;
    backlog_.erase(0, static_cast<std::size_t>(n));
  }
}

}  // namespace sim
}  // namespace pole_quad
