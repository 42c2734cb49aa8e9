#include "pole_quad/mavlink/time_sync.h"

#include <cmath>

namespace pole_quad {
namespace mavlink {

int64_t secondsToNs(double s) { return static_cast<int64_t>(std::llround(s * 1e9)); }
double nsToSeconds(int64_t ns) { return static_cast<double>(ns) * 1e-9; }

Timesync TimeSync::request(double local_s) {
  ++counters_.requests_sent;
  Timesync t;
  t.tc1 = 0;
  t.ts1 = secondsToNs(local_s);
  return t;
}

std::optional<Timesync> TimeSync::onTimesync(const Timesync& m, double local_s) {
  if (m.tc1 == 0) {
    ++counters_.requests_answered;
    Timesync reply;
    reply.tc1 = secondsToNs(local_s);
    reply.ts1 = m.ts1;
    return reply;
  }
  // ts1 is our own send time, mirrored; ns arithmetic keeps the precision of large epochs.
  const double rtt_s = nsToSeconds(secondsToNs(local_s) - m.ts1);
  if (!(rtt_s >= 0.0) || rtt_s > params_.max_rtt_s) {
    ++counters_.rejected_rtt;
    return std::nullopt;
  }
  last_rtt_s_ = rtt_s;
  // Offset at the midpoint of the round trip: autopilot - local, in ns first.
  const int64_t mid_ns = m.ts1 + (secondsToNs(local_s) - m.ts1) / 2;
  const double sample_s = nsToSeconds(m.tc1 - mid_ns);
  ++counters_.samples;
  if (samples_in_estimate_ == 0) {
    offset_s_ = sample_s;
    samples_in_estimate_ = 1;
    return std::nullopt;
  }
  if (std::abs(sample_s - offset_s_) > params_.reset_jump_s) {
    if (++disagreeing_in_row_ >= params_.reset_after) {
      ++counters_.resets;
      offset_s_ = sample_s;
      samples_in_estimate_ = 1;
      disagreeing_in_row_ = 0;
    }
    return std::nullopt;
  }
  disagreeing_in_row_ = 0;
  // The first samples average with a growing window (1/n), then the filter's own gain.
  const double gain = std::max(params_.offset_gain, 1.0 / (samples_in_estimate_ + 1));
  offset_s_ += gain * (sample_s - offset_s_);
  if (samples_in_estimate_ < (1 << 20)) ++samples_in_estimate_;
  return std::nullopt;
}

double TimeSync::toLocal(double autopilot_s, double received_local_s) {
  if (!synced()) {
    ++counters_.unsynced_stamps;
    return received_local_s;
  }
  const double local_s = autopilot_s - offset_s_;
  if (local_s > received_local_s + params_.max_rtt_s ||
      local_s < received_local_s - params_.max_sample_age_s) {
    ++counters_.implausible_stamps;
    return received_local_s;
  }
  return local_s;
}

}  // namespace mavlink
}  // namespace pole_quad
