// libFuzzer target for the MAVLink bridge's StreamParser (make fuzz FUZZ_TARGETS=
// mavlink_stream_parser). Feeds the input in chunks whose sizes come from the input itself and
// checks the parser's accounting and its promise to the bridge: every byte is counted; every
// frame with a valid checksum is either delivered or counted once (out of sequence, another
// source, not used, bad value); a delivered message has finite fields and a unit quaternion,
// since the filters take them as they are. ASan checks that nothing is read past the bytes.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "pole_quad/mavlink/codec.h"

namespace mav = pole_quad::mavlink;

namespace {

bool finite3(const Eigen::Vector3d& v) { return v.allFinite(); }

void check(const mav::Decoded& d) {
  using K = mav::Decoded::Kind;
  switch (d.kind) {
    case K::kAttitude: {
      const Eigen::Quaterniond& q = d.attitude.enu_from_flu;
      if (!q.coeffs().allFinite() || std::abs(q.norm() - 1.0) > 1e-6) std::abort();
      if (!finite3(d.attitude.rate_flu_radps) || !std::isfinite(d.attitude.heading_ned_rad) ||
          !std::isfinite(d.attitude.autopilot_time_s)) {
        std::abort();
      }
      break;
    }
    case K::kImu:
      if (!finite3(d.imu.accel_flu_mps2) || !finite3(d.imu.gyro_flu_radps) ||
          !std::isfinite(d.imu.autopilot_time_s)) {
        std::abort();
      }
      break;
    case K::kRange:
      if (!std::isfinite(d.range.range_m) || !std::isfinite(d.range.autopilot_time_s)) std::abort();
      break;
    case K::kBattery:
      if (!std::isfinite(d.battery.voltage_v)) std::abort();
      break;
    default:
      break;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* input, size_t input_size) {
  if (input_size == 0) return 0;
  // The first byte chooses the parser's parameters and is not fed: bit 7 another autopilot than
  // (1, 1), so that frames of the default one count as another source; the rest the late window.
  mav::ParserParams p;
  if (input[0] & 0x80) p.target_system = 2;
  p.late_window = 1 + input[0] % 64;
  const uint8_t* data = input + 1;
  const std::size_t size = input_size - 1;
  mav::StreamParser parser(p);
  uint64_t delivered = 0, observed = 0;
  parser.setHandler([&](const mav::Decoded& d) {
    ++delivered;
    check(d);
  });
  parser.setFrameObserver([&](uint32_t) { ++observed; });
  std::size_t i = 0;
  while (i < size) {
    const std::size_t chunk = 1 + data[i] % 97;
    const std::size_t n = chunk < size - i ? chunk : size - i;
    std::vector<uint8_t> piece(data + i, data + i + n);  // exact-size heap copy for ASan
    parser.feed(piece.data(), piece.size());
    i += n;
  }
  const mav::ParserStats& s = parser.stats();
  if (s.bytes != size || observed != s.frames || s.mavlink1 > s.frames) std::abort();
  const uint64_t accounted = delivered + s.count(mav::Rejection::kOutOfSequence) +
                             s.count(mav::Rejection::kBadValue) + s.other_source + s.not_used;
  if (accounted != s.frames) std::abort();
  // A frame is at least 8 bytes (MAVLink 1 with no payload).
  if (8 * s.frames > size) std::abort();
  return 0;
}
