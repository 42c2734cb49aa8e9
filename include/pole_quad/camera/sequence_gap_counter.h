// Counts frames the camera captured but never delivered, from gaps in the driver's V4L2
// sequence numbers: at 100 Hz (Sec. VI) a lost frame is a missed EKF update, so it is counted.
#pragma once

#include <cstdint>

namespace pole_quad {
namespace camera {

class SequenceGapCounter {
 public:
  // Takes the next delivered sequence number and returns how many frames are missing before
  // it. The first number after reset() counts no gap; 32-bit wrap-around is a normal step; a
  // number that goes backwards (the driver restarted its count) counts no gap and a restart.
  uint32_t update(uint32_t sequence);
  // Call when streaming (re)starts: drivers number from 0 after VIDIOC_STREAMON.
  void reset() { have_last_ = false; }

  uint64_t dropped() const { return dropped_; }
  uint64_t delivered() const { return delivered_; }
  uint64_t restarts() const { return restarts_; }

 private:
  bool have_last_ = false;
  uint32_t last_ = 0;
  uint64_t dropped_ = 0;
  uint64_t delivered_ = 0;
  uint64_t restarts_ = 0;
};

}  // namespace camera
}  // namespace pole_quad
