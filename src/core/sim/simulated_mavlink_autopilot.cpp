#include "pole_quad/sim/simulated_mavlink_autopilot.h"

#include <cmath>
#include <cstring>

#include "pole_quad/geometry/frame_conventions.h"
#include "pole_quad/mavlink/codec.h"

// Generated at build time (CMakeLists.txt, mavgen); ardupilotmega includes common.
#include <mavlink_c/ardupilotmega/mavlink.h>

namespace pole_quad {
namespace sim {

namespace mav = pole_quad::mavlink;

struct SimulatedMavlinkAutopilot::Impl {
  Impl(std::uint8_t sysid, std::uint8_t compid) : encoder(sysid, compid) {
    std::memset(&rx, 0, sizeof(rx));
    std::memset(&status, 0, sizeof(status));
    std::memset(&out, 0, sizeof(out));
    std::memset(&out_status, 0, sizeof(out_status));
  }
  mav::Encoder encoder;
  mavlink_message_t rx, out;
  mavlink_status_t status, out_status;
};

namespace {
bool addressedToUs(std::uint8_t target_system, std::uint8_t target_component,
                   const SimulatedMavlinkAutopilotParams& p) {
  // 0 is MAVLink's broadcast for either.
  return (target_system == 0 || target_system == p.system_id) &&
         (target_component == 0 || target_component == p.component_id);
}
bool pilotMode(std::uint32_t m) {
  return m == px4_mode::kManual || m == px4_mode::kAltctl || m == px4_mode::kPosctl ||
         m == px4_mode::kStabilized;
}
double rateToInterval(double hz) { return hz > 0.0 ? 1.0 / hz : 0.0; }
}  // namespace

SimulatedMavlinkAutopilot::SimulatedMavlinkAutopilot(SilWorld* world,
                                                     const SimulatedMavlinkAutopilotParams& params)
    : world_(world), p_(params), impl_(new Impl(params.system_id, params.component_id)) {
  heartbeat_.interval_s = rateToInterval(p_.heartbeat_rate_hz);
  attitude_.interval_s = rateToInterval(p_.attitude_rate_hz);
  imu_.interval_s = rateToInterval(p_.imu_rate_hz);
  range_.interval_s = rateToInterval(p_.range_rate_hz);
  battery_.interval_s = rateToInterval(p_.battery_rate_hz);
  sys_status_.interval_s = rateToInterval(p_.sys_status_rate_hz);
  last_voltage_v_ = world_->truth().battery_v;
}

SimulatedMavlinkAutopilot::~SimulatedMavlinkAutopilot() = default;

void SimulatedMavlinkAutopilot::resetLink() {
  std::memset(&impl_->rx, 0, sizeof(impl_->rx));
  std::memset(&impl_->status, 0, sizeof(impl_->status));
}

void SimulatedMavlinkAutopilot::receive(const std::uint8_t* data, std::size_t n, double t_s) {
  Impl& s = *impl_;
  for (std::size_t i = 0; i < n; ++i) {
    ++stats_.bytes_received;
    const std::uint8_t r =
        mavlink_frame_char_buffer(&s.rx, &s.status, data[i], &s.out, &s.out_status);
    if (r == MAVLINK_FRAMING_OK) {
      ++stats_.frames_received;
      dispatch(&s.out, t_s);
    } else if ((r == MAVLINK_FRAMING_BAD_CRC || r == MAVLINK_FRAMING_BAD_SIGNATURE) &&
               s.status.parse_state != MAVLINK_PARSE_STATE_SIGNATURE_WAIT_BAD_CRC) {
      // Counted once, as the bridge's StreamParser does: a frame flagged as signed whose CRC is
      // wrong is reported at its CRC and again after its signature bytes.
      // Without an entry the parser has no CRC_EXTRA to check against: an id of another dialect.
      if (mavlink_get_msg_entry(s.rx.msgid) == nullptr) {
        ++stats_.rejected_unknown_id;
      } else {
        ++stats_.rejected_bad_crc;
      }
    }
  }
}

void SimulatedMavlinkAutopilot::dispatch(const void* raw, double t_s) {
  const mavlink_message_t& msg = *static_cast<const mavlink_message_t*>(raw);
  switch (msg.msgid) {
    case MAVLINK_MSG_ID_HEARTBEAT:
      ++stats_.heartbeats_received;
      break;
    case MAVLINK_MSG_ID_TIMESYNC: {
      mavlink_timesync_t m;
      mavlink_msg_timesync_decode(&msg, &m);
      if (m.tc1 != 0) {
        ++stats_.not_used;  // a reply: this autopilot sends no requests of its own
        break;
      }
      // The request's ts1 back, and our boot clock in tc1 (ns): the bridge's mapping.
      mav::Timesync reply;
      reply.tc1 = static_cast<std::int64_t>(std::llround(bootTime(t_s) * 1e9));
      reply.ts1 = m.ts1;
      replies_.push_back(impl_->encoder.timesync(reply));
      ++stats_.timesync_answered;
      break;
    }
    case MAVLINK_MSG_ID_SET_ATTITUDE_TARGET:
      onSetAttitudeTarget(raw, t_s);
      break;
    case MAVLINK_MSG_ID_COMMAND_LONG:
      onCommandLong(raw, t_s);
      break;
    default:
      ++stats_.not_used;
      break;
  }
}

void SimulatedMavlinkAutopilot::onSetAttitudeTarget(const void* raw, double t_s) {
  const mavlink_message_t& msg = *static_cast<const mavlink_message_t*>(raw);
  mavlink_set_attitude_target_t m;
  mavlink_msg_set_attitude_target_decode(&msg, &m);
  if (!addressedToUs(m.target_system, m.target_component, p_)) {
    ++stats_.not_for_us;
    return;
  }
  // Body-rate or thrust-less set-points are PX4's too, but not what this stand-in flies.
  if (m.type_mask &
      (ATTITUDE_TARGET_TYPEMASK_ATTITUDE_IGNORE | ATTITUDE_TARGET_TYPEMASK_THROTTLE_IGNORE)) {
    ++stats_.not_used;
    return;
  }
  const Eigen::Quaterniond q(m.q[0], m.q[1], m.q[2], m.q[3]);
  const double norm = q.norm();
  if (!std::isfinite(norm) || std::abs(norm - 1.0) > 0.01 || !std::isfinite(m.thrust) ||
      m.thrust < 0.0f || m.thrust > 1.0f || !std::isfinite(m.body_yaw_rate)) {
    ++stats_.rejected_bad_value;
    return;
  }
  if (last_setpoint_t_ < 0.0 || t_s - last_setpoint_t_ > p_.offboard_stream_max_gap_s) {
    if (stream_start_t_ >= 0.0) ++stats_.stream_restarts;
    stream_start_t_ = t_s;
  }
  last_setpoint_t_ = t_s;
  ++stats_.setpoints_received;
  if (offboard()) ++stats_.setpoints_applied;
  // NED here is the paper's W (z down, x towards the pole, the plant's yaw 0): the tilt relative
  // to the target's heading is the plant's roll and pitch (eq. 1 with yaw 0). The heading itself
  // is the one the bridge read from our ATTITUDE_QUATERNION; the plant holds yaw at zero.
  const Eigen::Vector3d tilt =
      geometry::tiltAndHeadingFromWorldFromBody(q.normalized().toRotationMatrix());
  AttitudeTargetInput a;
  a.roll_rad = tilt[0];
  a.pitch_rad = tilt[1];
  a.yaw_rate_radps = m.body_yaw_rate;
  a.thrust = m.thrust;
  world_->setAttitudeTarget(a);
}

void SimulatedMavlinkAutopilot::ack(std::uint16_t command, std::uint8_t result) {
  replies_.push_back(impl_->encoder.commandAck(command, result));
  ++stats_.acks_sent;
}

SimulatedMavlinkAutopilot::Stream* SimulatedMavlinkAutopilot::streamFor(std::uint32_t id,
                                                                        double* default_hz) {
  switch (id) {
    case MAVLINK_MSG_ID_ATTITUDE_QUATERNION:
      *default_hz = p_.attitude_rate_hz;
      return &attitude_;
    case MAVLINK_MSG_ID_HIGHRES_IMU:
      *default_hz = p_.imu_rate_hz;
      return &imu_;
    case MAVLINK_MSG_ID_DISTANCE_SENSOR:
      *default_hz = p_.range_rate_hz;
      return &range_;
    case MAVLINK_MSG_ID_BATTERY_STATUS:
      *default_hz = p_.battery_rate_hz;
      return &battery_;
    case MAVLINK_MSG_ID_SYS_STATUS:
      *default_hz = p_.sys_status_rate_hz;
      return &sys_status_;
    case MAVLINK_MSG_ID_HEARTBEAT:
      *default_hz = p_.heartbeat_rate_hz;
      return &heartbeat_;
    default:
      return nullptr;
  }
}

void SimulatedMavlinkAutopilot::onCommandLong(const void* raw, double t_s) {
  const mavlink_message_t& msg = *static_cast<const mavlink_message_t*>(raw);
  mavlink_command_long_t c;
  mavlink_msg_command_long_decode(&msg, &c);
  if (!addressedToUs(c.target_system, c.target_component, p_)) {
    ++stats_.not_for_us;
    return;
  }
  ++stats_.commands_received;
  if (c.command == MAV_CMD_SET_MESSAGE_INTERVAL) {
    ++stats_.interval_requests;
    double default_hz = 0.0;
    Stream* s = std::isfinite(c.param1)
                    ? streamFor(static_cast<std::uint32_t>(c.param1), &default_hz)
                    : nullptr;
    if (!std::isfinite(c.param1) || !std::isfinite(c.param2)) ++stats_.rejected_bad_value;
    const double us = c.param2;
    // param2: the interval [us]; -1 stops the stream, 0 restores the default.
    const bool ok = s != nullptr && std::isfinite(us) &&
                    (us == -1.0 || us == 0.0 || (us > 0.0 && 1e6 / us <= p_.max_stream_rate_hz));
    if (!ok) {
      ++stats_.interval_refused;
      ack(c.command, MAV_RESULT_DENIED);
      return;
    }
    s->interval_s = us > 0.0 ? us * 1e-6 : (us == 0.0 ? rateToInterval(default_hz) : 0.0);
    s->next_t = t_s;  // the first one at once
    ack(c.command, MAV_RESULT_ACCEPTED);
    return;
  }
  if (c.command == MAV_CMD_DO_SET_MODE) {
    ++stats_.mode_requests;
    const bool custom = std::isfinite(c.param1) &&
                        (static_cast<int>(c.param1) & MAV_MODE_FLAG_CUSTOM_MODE_ENABLED) != 0;
    if (!custom || !std::isfinite(c.param2) || c.param2 < 0.0f || c.param2 > 255.0f) {
      ++stats_.rejected_bad_value;
      ++stats_.mode_refused;
      ack(c.command, MAV_RESULT_DENIED);
      return;
    }
    onSetMode(static_cast<std::uint32_t>(c.param2), c.command, t_s);
    return;
  }
  ++stats_.commands_unsupported;
  ack(c.command, MAV_RESULT_UNSUPPORTED);
}

void SimulatedMavlinkAutopilot::onSetMode(std::uint32_t mode, std::uint16_t command, double t_s) {
  if (mode == px4_mode::kOffboard) {
    // PX4: OFFBOARD needs a set-point stream that has been alive (> 2 Hz) for a second; the
    // pilot holding his mode switch elsewhere keeps it (this simulator's rule for rc_takeover).
    const bool fresh =
        last_setpoint_t_ >= 0.0 && t_s - last_setpoint_t_ <= p_.offboard_stream_max_gap_s;
    const bool long_enough =
        stream_start_t_ >= 0.0 && t_s - stream_start_t_ >= p_.offboard_stream_min_s - 1e-9;
    if (!fresh || !long_enough || !world_->rcSwitchOn()) {
      ++stats_.offboard_refused;
      ack(command, MAV_RESULT_TEMPORARILY_REJECTED);
      return;
    }
    if (!offboard()) {
      ++stats_.offboard_entries;
      offboard_entry_t_ = t_s;
    }
    main_mode_ = mode;
    ack(command, MAV_RESULT_ACCEPTED);
    return;
  }
  if (!pilotMode(mode)) {
    ++stats_.mode_refused;
    ack(command, MAV_RESULT_DENIED);
    return;
  }
  if (offboard()) ++stats_.mode_hand_backs;
  main_mode_ = mode;
  ack(command, MAV_RESULT_ACCEPTED);
}

bool SimulatedMavlinkAutopilot::due(Stream* s, double t_s) {
  if (!(s->interval_s > 0.0) || t_s + 1e-9 < s->next_t) return false;
  s->next_t += s->interval_s;
  // After a stall of the caller: no burst to catch up.
  if (s->next_t < t_s) s->next_t = t_s + s->interval_s;
  return true;
}

void SimulatedMavlinkAutopilot::sendSample(bool attitude, bool imu, double t_s,
                                           std::vector<Message>* out) {
  const mikrokopter::FlightCtrlSample f = world_->flightCtrlSample();
  last_voltage_v_ = f.voltage_v;
  const double boot = bootTime(t_s);
  const std::uint32_t boot_ms = static_cast<std::uint32_t>(std::llround(boot * 1e3));
  // FRD body rates and specific force are the paper's B as they are; the attitude in NED (the
  // paper's W) as tilt and heading, the convention the bridge's set-points use.
  const Eigen::Vector3d rate(f.roll_rate_radps, f.pitch_rate_radps, f.yaw_rate_radps);
  mav::Encoder& e = impl_->encoder;
  if (attitude) {
    const Eigen::Quaterniond q(
        geometry::worldFromTiltAndHeading(f.roll_rad, f.pitch_rad, f.yaw_rad));
    out->push_back(e.attitudeQuaternion(boot_ms, q.normalized(), rate));
    ++stats_.attitude_sent;
  }
  if (imu) {
    out->push_back(e.highresImu(static_cast<std::uint64_t>(std::llround(boot * 1e6)),
                                Eigen::Vector3d(f.acc_x_mps2, f.acc_y_mps2, f.acc_z_mps2), rate));
    ++stats_.imu_sent;
  }
}

void SimulatedMavlinkAutopilot::step(double t_s, std::vector<Message>* out) {
  if (!std::isfinite(t_s)) return;
  const std::size_t first = out->size();
  if (offboard() && !world_->rcSwitchOn()) {
    main_mode_ = px4_mode::kPosctl;
    ++stats_.rc_mode_switch_hand_backs;
  }
  if (offboard() && t_s - last_setpoint_t_ > p_.offboard_loss_timeout_s) {
    // COM_OBL_RC_ACT's default: Position mode, the pilot flies.
    main_mode_ = px4_mode::kPosctl;
    ++stats_.offboard_loss_failsafes;
  }
  world_->step(t_s, offboard());
  for (Message& m : replies_) out->push_back(std::move(m));
  replies_.clear();
  mav::Encoder& e = impl_->encoder;
  if (due(&heartbeat_, t_s)) {
    const std::uint8_t base = MAV_MODE_FLAG_SAFETY_ARMED | MAV_MODE_FLAG_CUSTOM_MODE_ENABLED;
    out->push_back(e.autopilotHeartbeat(MAV_AUTOPILOT_PX4, base, main_mode_ << 16));
    ++stats_.heartbeats_sent;
  }
  const bool att = due(&attitude_, t_s);
  const bool imu = due(&imu_, t_s);
  if (att || imu) sendSample(att, imu, t_s, out);
  // One DISTANCE_SENSOR per new sonar reading, no more often than asked (10 % early allowed:
  // the reading and the request may both be 20 Hz).
  const double sonar_t = world_->sonarTime();
  if (range_.interval_s > 0.0 && sonar_t >= 0.0 && sonar_t > range_sent_sample_t_ &&
      t_s - range_sent_t_ >= 0.9 * range_.interval_s) {
    range_sent_sample_t_ = sonar_t;
    range_sent_t_ = t_s;
    const std::uint32_t ms = static_cast<std::uint32_t>(std::llround(bootTime(sonar_t) * 1e3));
    out->push_back(e.distanceSensor(ms, world_->sonarRange(), p_.range_min_m, p_.range_max_m,
                                    MAV_SENSOR_ROTATION_PITCH_270));
    ++stats_.range_sent;
  }
  if (due(&battery_, t_s)) {
    const int n = p_.battery_cells > 0 ? p_.battery_cells : 1;
    out->push_back(e.batteryStatus(std::vector<double>(n, last_voltage_v_ / n), -1.0, -1));
    ++stats_.battery_sent;
  }
  if (due(&sys_status_, t_s)) {
    out->push_back(e.sysStatus(last_voltage_v_, -1.0, -1));
    ++stats_.battery_sent;
  }
  applyWireFaults(first, out);
}

void SimulatedMavlinkAutopilot::applyWireFaults(std::size_t first, std::vector<Message>* out) {
  for (std::size_t i = first; i < out->size() && bad_crc_pending_ > 0; ++i) {
    Message& m = (*out)[i];
    // Not a HEARTBEAT: one lost is a 2 s gap, past the bridge's 1.5 s link timeout, which is
    // the link-loss test's business, not this one's. MAVLink 2: the message id in bytes 7-9.
    const bool heartbeat = m.size() > 9 && m[7] == 0 && m[8] == 0 && m[9] == 0;
    if (m.size() < 12 || heartbeat) continue;
    m[m.size() - 2] ^= 0x5a;  // the checksum's low byte (MAVLink 2 unsigned: the last two)
    --bad_crc_pending_;
    ++stats_.bad_crc_frames_sent;
  }
  if (garbage_pending_ == 0) return;
  Message g;
  while (g.size() < garbage_pending_) {
    garbage_state_ ^= garbage_state_ << 13;
    garbage_state_ ^= garbage_state_ >> 17;
    garbage_state_ ^= garbage_state_ << 5;
    const std::uint8_t b = static_cast<std::uint8_t>(garbage_state_);
    if (b != MAVLINK_STX && b != MAVLINK_STX_MAVLINK1) g.push_back(b);
  }
  stats_.garbage_bytes_sent += g.size();
  garbage_pending_ = 0;
  out->push_back(std::move(g));
}

}  // namespace sim
}  // namespace pole_quad
