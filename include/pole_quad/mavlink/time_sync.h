// The autopilot's clock mapped onto the onboard computer's by MAVLink's TIMESYNC handshake, so
// that a sample is stamped with the time it was measured (the autopilot's time_boot_ms or
// time_usec), not the time it arrived (delayed by the link and its buffering). We send
// (tc1 = 0, ts1 = our ns); the autopilot answers (tc1 = its ns, ts1 = ours), and the midpoint
// of the round trip gives offset = autopilot - local. The autopilot's own requests are answered
// (PX4 syncs both ways). The offset is filtered; slow replies are ignored, and a sustained jump
// (a reboot of the autopilot) restarts the estimate. Clock-free: times are passed in [s].
#pragma once

#include <cstdint>
#include <optional>

#include "pole_quad/mavlink/mavlink_params.h"
#include "pole_quad/mavlink/messages.h"

namespace pole_quad {
namespace mavlink {

struct TimeSyncCounters {
  uint64_t requests_sent = 0;
  uint64_t samples = 0;            // replies used
  uint64_t rejected_rtt = 0;       // replies slower than max_rtt_s, or from the future
  uint64_t requests_answered = 0;  // the autopilot's requests
  uint64_t resets = 0;             // estimate restarted after a jump
  uint64_t unsynced_stamps = 0;    // toLocal() before synced(): reception time used instead
  // toLocal() gave a time after the reception (by more than max_rtt_s) or more than
  // max_sample_age_s before it: the mapping is wrong for this sample, reception time used.
  uint64_t implausible_stamps = 0;
};

class TimeSync {
 public:
  explicit TimeSync(const TimeSyncParams& p = TimeSyncParams()) : params_(p) {}
  void setParams(const TimeSyncParams& p) { params_ = p; }

  // Our request at local time t (ts1 = t in ns).
  Timesync request(double local_s);
  // A TIMESYNC received at local time t. A request of the autopilot's returns the reply to send.
  std::optional<Timesync> onTimesync(const Timesync& m, double local_s);

  bool synced() const { return samples_in_estimate_ >= params_.min_samples; }
  double offsetS() const { return offset_s_; }  // autopilot - local
  double lastRttS() const { return last_rtt_s_; }
  // An autopilot time as local time; before synced(), or when the result is implausible for a
  // sample received at `received_local_s`, that reception time (and counted).
  double toLocal(double autopilot_s, double received_local_s);
  const TimeSyncCounters& counters() const { return counters_; }

 private:
  TimeSyncParams params_;
  double offset_s_ = 0.0;
  double last_rtt_s_ = -1.0;
  int samples_in_estimate_ = 0;
  int disagreeing_in_row_ = 0;
  TimeSyncCounters counters_;
};

int64_t secondsToNs(double s);
double nsToSeconds(int64_t ns);

}  // namespace mavlink
}  // namespace pole_quad
