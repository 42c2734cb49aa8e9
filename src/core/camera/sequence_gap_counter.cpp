#include "pole_quad/camera/sequence_gap_counter.h"

namespace pole_quad {
namespace camera {

uint32_t SequenceGapCounter::update(uint32_t sequence) {
  ++delivered_;
  uint32_t gap = 0;
  if (have_last_) {
    const uint32_t step = sequence - last_;  // modulo 2^32: wrap-around is a step of 1
    if (step == 0 || step > 0x80000000u) {
      ++restarts_;  // repeated or backwards: a new numbering, not 4 billion lost frames
    } else {
      gap = step - 1;
    }
  }
  have_last_ = true;
  last_ = sequence;
  dropped_ += gap;
  return gap;
}

}  // namespace camera
}  // namespace pole_quad
