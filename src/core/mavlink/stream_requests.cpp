#include "pole_quad/mavlink/stream_requests.h"

#include "pole_quad/mavlink/codec.h"

namespace pole_quad {
namespace mavlink {

StreamRequests::StreamRequests(const MavlinkLinkParams& p, Autopilot autopilot)
    : retry_s_(p.stream_request_retry_s) {
  auto add = [this](uint32_t id, uint32_t stand_in, double rate) {
    if (rate > 0.0) streams_.push_back(Stream{id, stand_in, rate});
  };
  add(ids::kAttitudeQuaternion, ids::kAttitude, p.attitude_rate_hz);
  if (autopilot == Autopilot::kArduPilot) {
    add(ids::kScaledImu, ids::kHighresImu, p.imu_rate_hz);
  } else {
    add(ids::kHighresImu, ids::kScaledImu, p.imu_rate_hz);
  }
  add(ids::kDistanceSensor, ids::kDistanceSensor, p.range_rate_hz);
  add(ids::kBatteryStatus, ids::kSysStatus, p.battery_rate_hz);
  add(ids::kSysStatus, ids::kSysStatus, p.battery_rate_hz);
}

void StreamRequests::onMessage(uint32_t id, double t_s) {
  for (Stream& s : streams_) {
    if (s.id == id || s.stand_in == id) s.seen_t = t_s;
  }
}

void StreamRequests::restart() {
  for (Stream& s : streams_) s.asked_once = false;
}

std::vector<StreamRequest> StreamRequests::due(double t_s) {
  std::vector<StreamRequest> out;
  for (Stream& s : streams_) {
    const bool missing = s.seen_t < 0.0 || t_s - s.seen_t > retry_s_;
    const bool may_ask = s.asked_t < 0.0 || t_s - s.asked_t >= retry_s_;
    if (!s.asked_once || (missing && may_ask)) {
      s.asked_once = true;
      s.asked_t = t_s;
      out.push_back(StreamRequest{s.id, s.rate_hz});
      ++requests_sent_;
    }
  }
  return out;
}

}  // namespace mavlink
}  // namespace pole_quad
