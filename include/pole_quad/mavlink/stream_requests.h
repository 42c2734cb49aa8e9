// Which streams the bridge asks the autopilot for (MAV_CMD_SET_MESSAGE_INTERVAL) and when it asks
// again: each once at start (an autopilot streams its own defaults, e.g. PX4's 50 Hz attitude on
// an onboard link, so a stream already flowing is asked for too), again after restart() (the
// link came back: the autopilot may have rebooted and forgotten), and whenever a stream has not
// been seen for stream_request_retry_s (a request lost on the link). A stream counts as seen when
// its message or its stand-in arrives (ATTITUDE for ATTITUDE_QUATERNION, SCALED_IMU for
// HIGHRES_IMU), so an autopilot that offers only the stand-in is asked at most every retry period.
#pragma once

#include <cstdint>
#include <vector>

#include "pole_quad/mavlink/mavlink_params.h"

namespace pole_quad {
namespace mavlink {

struct StreamRequest {
  uint32_t message_id = 0;
  double rate_hz = 0.0;
};

class StreamRequests {
 public:
  // ArduPilot sends no HIGHRES_IMU: SCALED_IMU (1 mG, 1 mrad/s) is asked for instead.
  explicit StreamRequests(const MavlinkLinkParams& p, Autopilot autopilot = Autopilot::kPx4);
  void onMessage(uint32_t message_id, double t_s);
  // Every stream is asked for again at the next due().
  void restart();
  // The requests to send now.
  std::vector<StreamRequest> due(double t_s);
  uint64_t requestsSent() const { return requests_sent_; }

 private:
  struct Stream {
    uint32_t id;
    uint32_t stand_in;  // satisfies it too (id itself when none)
    double rate_hz;
    double seen_t = -1.0;
    double asked_t = -1.0;
    bool asked_once = false;
  };
  double retry_s_;
  std::vector<Stream> streams_;
  uint64_t requests_sent_ = 0;
};

}  // namespace mavlink
}  // namespace pole_quad
