// The simulator's end of a pseudo-terminal that the onboard bridge opens as its serial port
// (POSIX only, no ROS): opens a PTY pair, publishes its slave under a fixed path through an
// atomically replaced symlink, moves bytes without blocking, and can be closed and reopened to
// play an unplugged cable ("the serial device gone for 2 s").
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace pole_quad {
namespace sim {

class SilPtyLink {
 public:
  explicit SilPtyLink(std::string link_path) : link_path_(std::move(link_path)) {}
  ~SilPtyLink() { close(); }
  SilPtyLink(const SilPtyLink&) = delete;
  SilPtyLink& operator=(const SilPtyLink&) = delete;

  // Opens a new PTY and points link_path at its slave. False (with error()) on failure.
  bool open();
  // Closes the master (the bridge's reads fail) and removes the link if it is still ours.
  void close();
  bool isOpen() const { return master_ >= 0; }
  // True once the other end has written something since open(): bytes written before would
  // pile up in the PTY and arrive as a stale burst, so nothing is sent until then.
  bool peerSeen() const { return peer_seen_; }

  // Reads what is available (non-blocking); returns the byte count (0 if none or closed).
  std::size_t read(uint8_t* buf, std::size_t capacity);
  // Queues bytes and writes as much as the PTY takes; the backlog is capped at 64 kB (oldest
  // dropped), like a serial driver's buffer overflowing. Nothing is queued before peerSeen().
  void write(const std::string& bytes);

  const std::string& linkPath() const { return link_path_; }
  const std::string& slavePath() const { return slave_path_; }
  const std::string& error() const { return error_; }
  std::uint64_t opens() const { return opens_; }

 private:
  std::string link_path_, slave_path_, error_, backlog_;
  int master_ = -1;
  bool peer_seen_ = false;
  std::uint64_t opens_ = 0;
};

}  // namespace sim
}  // namespace pole_quad
