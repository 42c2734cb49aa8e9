#include "pole_quad/mavlink/engagement.h"

#include <cmath>
#include <sstream>

namespace pole_quad {
namespace mavlink {

namespace {
constexpr uint32_t kPx4MainModeOffboard = 6;
constexpr uint32_t kArduCopterGuidedNoGps = 20;
constexpr uint8_t kAutopilotArduPilotMega = 3;
constexpr uint8_t kAutopilotPx4 = 12;
constexpr uint8_t kResultAccepted = 0;
constexpr uint8_t kResultInProgress = 5;
}  // namespace

const char* engageStateName(EngageState s) {
  switch (s) {
    case EngageState::kDisabled:
      return "disabled";
    case EngageState::kStreaming:
      return "streaming";
    case EngageState::kModeRequested:
      return "mode_requested";
    case EngageState::kEngaged:
      return "engaged";
    case EngageState::kHandedBack:
      return "handed_back";
  }
  return "?";
}

const char* handBackReasonName(HandBackReason r) {
  switch (r) {
    case HandBackReason::kNone:
      return "none";
    case HandBackReason::kOperator:
      return "operator";
    case HandBackReason::kReleased:
      return "released";
    case HandBackReason::kStaleStream:
      return "stale_stream";
    case HandBackReason::kPilotMode:
      return "pilot_mode";
    case HandBackReason::kDisarmed:
      return "disarmed";
    case HandBackReason::kLinkLost:
      return "link_lost";
    case HandBackReason::kModeRefused:
      return "mode_refused";
    case HandBackReason::kBattery:
      return "battery";
    default:
      return "?";
  }
}

uint32_t px4MainMode(uint32_t custom_mode) { return (custom_mode >> 16) & 0xffu; }

bool inControlMode(Autopilot a, uint32_t custom_mode) {
  return a == Autopilot::kPx4 ? px4MainMode(custom_mode) == kPx4MainModeOffboard
                              : custom_mode == kArduCopterGuidedNoGps;
}

uint32_t controlModeRequest(Autopilot a) {
  return a == Autopilot::kPx4 ? kPx4MainModeOffboard : kArduCopterGuidedNoGps;
}

void Engagement::enable(double t_s) {
  ++counters_.enables;
  state_ = EngageState::kStreaming;
  last_reason_ = HandBackReason::kNone;
  // The stream counts from the first set-point after the enable, never from before it.
  last_command_t_ = -1.0;
  stream_start_t_ = -1.0;
  mode_requested_t_ = -1.0;
  hand_back_pending_ = false;
  (void)t_s;
}

void Engagement::disable(double t_s) {
  const bool asked = state_ == EngageState::kModeRequested || state_ == EngageState::kEngaged;
  if (enabled()) {
    ++counters_.hand_backs;
    ++counters_.hand_backs_by[static_cast<int>(HandBackReason::kOperator)];
    last_reason_ = HandBackReason::kOperator;
  }
  state_ = EngageState::kDisabled;
  stream_start_t_ = -1.0;
  if (asked && params_.hand_back_mode >= 0) {
    hand_back_pending_ = true;
    hand_back_since_t_ = t_s;
    next_hand_back_t_ = t_s;
  }
}

bool Engagement::onCommand(bool valid, double t_s) {
  if (state_ == EngageState::kDisabled) {
    ++counters_.commands_ignored;
    return false;
  }
  if (state_ == EngageState::kHandedBack) {
    ++counters_.commands_refused_latched;
    return false;
  }
  if (!valid) {
    latch(HandBackReason::kReleased, t_s);
    return false;
  }
  if (!streamFresh(t_s)) {
    if (stream_start_t_ >= 0.0) ++counters_.stream_restarts;
    stream_start_t_ = t_s;
  }
  last_command_t_ = t_s;
  ++counters_.setpoints_sent;
  return true;
}

void Engagement::onHeartbeat(const Heartbeat& hb, double t_s) {
  heartbeat_ = hb;
  heartbeat_t_ = t_s;
  const bool ours = inControlMode(params_.autopilot, hb.custom_mode);
  if (!ours) hand_back_pending_ = false;  // a requested hand-back has happened, or the pilot's
  switch (state_) {
    case EngageState::kStreaming:
    case EngageState::kModeRequested:
      if (!hb.armed) {
        latch(HandBackReason::kDisarmed, t_s);
      } else if (ours && streamFresh(t_s)) {
        state_ = EngageState::kEngaged;
        ++counters_.engagements;
      }
      break;
    case EngageState::kEngaged:
      if (!hb.armed) {
        latch(HandBackReason::kDisarmed, t_s);
      } else if (!ours) {
        // The pilot's switch on the RC (or the autopilot's own failsafe): theirs now, latched.
        latch(HandBackReason::kPilotMode, t_s);
      }
      break;
    default:
      break;
  }
}

void Engagement::onModeAck(uint8_t result, double t_s) {
  if (state_ != EngageState::kModeRequested) return;
  if (result != kResultAccepted && result != kResultInProgress) {
    latch(HandBackReason::kModeRefused, t_s);
  }
}

bool Engagement::handBack(HandBackReason reason, double t_s) {
  if (!enabled()) return false;
  latch(reason, t_s);
  return true;
}

void Engagement::latch(HandBackReason reason, double t_s) {
  const bool asked = state_ == EngageState::kModeRequested || state_ == EngageState::kEngaged;
  state_ = EngageState::kHandedBack;
  last_reason_ = reason;
  stream_start_t_ = -1.0;
  ++counters_.hand_backs;
  ++counters_.hand_backs_by[static_cast<int>(reason)];
  // The pilot's own mode switch and a disarm need no mode from us.
  if (asked && params_.hand_back_mode >= 0 && reason != HandBackReason::kPilotMode &&
      reason != HandBackReason::kDisarmed) {
    hand_back_pending_ = true;
    hand_back_since_t_ = t_s;
    next_hand_back_t_ = t_s;
  }
}

std::optional<ModeRequest> Engagement::poll(double t_s) {
  if (enabled() && (heartbeat_t_ < 0.0 || t_s - heartbeat_t_ > params_.link_timeout_s)) {
    latch(HandBackReason::kLinkLost, t_s);
  }
  switch (state_) {
    case EngageState::kStreaming: {
      if (!streamFresh(t_s)) break;
      const double needed =
          params_.autopilot == Autopilot::kPx4 ? params_.px4_stream_before_mode_s : 0.0;
      if (t_s - stream_start_t_ >= needed) {
        state_ = EngageState::kModeRequested;
        mode_requested_t_ = t_s;
        next_mode_request_t_ = t_s + params_.mode_retry_s;
        ++counters_.mode_requests;
        return ModeRequest{controlModeRequest(params_.autopilot), false};
      }
      break;
    }
    case EngageState::kModeRequested:
      if (!streamFresh(t_s)) {
        latch(HandBackReason::kStaleStream, t_s);
        break;
      }
      if (t_s - mode_requested_t_ > params_.mode_timeout_s) {
        latch(HandBackReason::kModeRefused, t_s);
        break;
      }
      if (t_s >= next_mode_request_t_) {
        next_mode_request_t_ = t_s + params_.mode_retry_s;
        ++counters_.mode_requests;
        return ModeRequest{controlModeRequest(params_.autopilot), false};
      }
      break;
    case EngageState::kEngaged:
      if (!streamFresh(t_s)) latch(HandBackReason::kStaleStream, t_s);
      break;
    default:
      break;
  }
  if (hand_back_pending_) {
    if (t_s - hand_back_since_t_ > params_.mode_timeout_s) {
      hand_back_pending_ = false;  // the autopilot's own set-point-loss failsafe remains
    } else if (t_s >= next_hand_back_t_) {
      next_hand_back_t_ = t_s + params_.mode_retry_s;
      ++counters_.hand_back_requests;
      return ModeRequest{static_cast<uint32_t>(params_.hand_back_mode), true};
    }
  }
  return std::nullopt;
}

PreflightResult preflightCheck(const PreflightInputs& in, const PreflightParams& p,
                               const EngagementParams& e) {
  PreflightResult r;
  std::ostringstream m;
  auto fail = [&](const char* check, const std::string& why) {
    r.failed_check = check;
    r.message = std::string("pre-flight check '") + check + "' failed: " + why;
    return r;
  };
  auto age = [&](double t) { return t < 0.0 ? -1.0 : in.t_s - t; };
  const double hb_age = age(in.heartbeat_t_s);
  if (!in.has_heartbeat || hb_age < 0.0 || hb_age > e.link_timeout_s) {
    m << "no HEARTBEAT from the autopilot within " << e.link_timeout_s << " s";
    return fail("link", m.str());
  }
  const uint8_t want = e.autopilot == Autopilot::kPx4 ? kAutopilotPx4 : kAutopilotArduPilotMega;
  if (in.heartbeat.autopilot != want) {
    m << "~autopilot is " << autopilotName(e.autopilot)
      << " but the HEARTBEAT reports MAV_AUTOPILOT " << static_cast<int>(in.heartbeat.autopilot);
    return fail("autopilot", m.str());
  }
  if (p.require_armed && !in.heartbeat.armed) return fail("armed", "the vehicle is not armed");
  const double att_age = age(in.attitude_t_s);
  if (att_age < 0.0 || att_age > p.max_sample_age_s) {
    m << "newest attitude "
      << (att_age < 0.0 ? std::string("never") : std::to_string(att_age) + " s old") << " (limit "
      << p.max_sample_age_s << " s)";
    return fail("attitude", m.str());
  }
  const double imu_age = age(in.imu_t_s);
  if (imu_age < 0.0 || imu_age > p.max_sample_age_s) {
    m << "newest IMU sample "
      << (imu_age < 0.0 ? std::string("never") : std::to_string(imu_age) + " s old") << " (limit "
      << p.max_sample_age_s << " s)";
    return fail("imu", m.str());
  }
  if (p.require_timesync && !in.timesync_ok) {
    return fail("timesync", "TIMESYNC has not converged: the stamps would be reception times");
  }
  if (p.min_battery_v >= 0.0 && (!in.has_battery || in.battery_v < p.min_battery_v)) {
    m << (in.has_battery ? "battery at " + std::to_string(in.battery_v) + " V"
                         : std::string("no battery voltage"))
      << ", needs " << p.min_battery_v << " V";
    return fail("battery", m.str());
  }
  r.ok = true;
  return r;
}

}  // namespace mavlink
}  // namespace pole_quad
