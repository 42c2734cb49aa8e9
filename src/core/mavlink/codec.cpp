#include "pole_quad/mavlink/codec.h"

#include <cmath>
#include <cstring>
#include <limits>

// Generated at build time (CMakeLists.txt, mavgen); ardupilotmega includes common.
#include <mavlink_c/ardupilotmega/mavlink.h>

namespace pole_quad {
namespace mavlink {

static_assert(ids::kHeartbeat == MAVLINK_MSG_ID_HEARTBEAT &&
              ids::kSysStatus == MAVLINK_MSG_ID_SYS_STATUS &&
              ids::kScaledImu == MAVLINK_MSG_ID_SCALED_IMU &&
              ids::kAttitude == MAVLINK_MSG_ID_ATTITUDE &&
              ids::kAttitudeQuaternion == MAVLINK_MSG_ID_ATTITUDE_QUATERNION &&
              ids::kCommandLong == MAVLINK_MSG_ID_COMMAND_LONG &&
              ids::kCommandAck == MAVLINK_MSG_ID_COMMAND_ACK &&
              ids::kSetAttitudeTarget == MAVLINK_MSG_ID_SET_ATTITUDE_TARGET &&
              ids::kHighresImu == MAVLINK_MSG_ID_HIGHRES_IMU &&
              ids::kTimesync == MAVLINK_MSG_ID_TIMESYNC &&
              ids::kDistanceSensor == MAVLINK_MSG_ID_DISTANCE_SENSOR &&
              ids::kBatteryStatus == MAVLINK_MSG_ID_BATTERY_STATUS);
static_assert(ids::kCmdDoSetMode == MAV_CMD_DO_SET_MODE &&
              ids::kCmdSetMessageInterval == MAV_CMD_SET_MESSAGE_INTERVAL);
static_assert(ids::kAutopilotPx4 == MAV_AUTOPILOT_PX4 &&
              ids::kAutopilotArduPilot == MAV_AUTOPILOT_ARDUPILOTMEGA &&
              ids::kSensorRotationDown == MAV_SENSOR_ROTATION_PITCH_270);

const char* autopilotName(Autopilot a) { return a == Autopilot::kPx4 ? "px4" : "ardupilot"; }

const char* rejectionName(Rejection r) {
  switch (r) {
    case Rejection::kBadCrc:
      return "bad_crc";
    case Rejection::kUnknownId:
      return "unknown_id";
    case Rejection::kOutOfSequence:
      return "out_of_sequence";
    case Rejection::kBadValue:
      return "bad_value";
    default:
      return "?";
  }
}

uint64_t ParserStats::totalRejected() const {
  uint64_t n = 0;
  for (uint64_t r : rejected) n += r;
  return n;
}

namespace {

// REP-103 against MAVLink's: the body FLU = FRD turned by pi about x; the world ENU = NED with x
// and y swapped and z flipped.
const Eigen::Quaterniond& enuFromNed() {
  static const Eigen::Quaterniond q(0.0, std::sqrt(0.5), std::sqrt(0.5), 0.0);
  return q;
}
const Eigen::Quaterniond& frdFromFlu() {
  static const Eigen::Quaterniond q(0.0, 1.0, 0.0, 0.0);
  return q;
}
Eigen::Vector3d fluFromFrd(const Eigen::Vector3d& v) {
  return Eigen::Vector3d(v.x(), -v.y(), -v.z());
}
Eigen::Vector3d fluFromFrd(float x, float y, float z) {
  return fluFromFrd(Eigen::Vector3d(x, y, z));
}
double headingOf(const Eigen::Quaterniond& ned_from_frd) {
  const Eigen::Quaterniond& q = ned_from_frd;
  return std::atan2(2.0 * (q.w() * q.z() + q.x() * q.y()),
                    1.0 - 2.0 * (q.y() * q.y() + q.z() * q.z()));
}
bool finite(const Eigen::Vector3d& v) { return v.allFinite(); }

// Every generated mavlink_msg_*_encode_status has this signature: the message's ids, the
// link's status (its tx sequence number), the message to fill and the payload struct.
template <class Payload>
using EncodeStatusFn = uint16_t (*)(uint8_t, uint8_t, mavlink_status_t*, mavlink_message_t*,
                                    const Payload*);

template <class Payload>
Bytes pack(uint8_t* seq, uint8_t system_id, uint8_t component_id, EncodeStatusFn<Payload> encode,
           const Payload& payload) {
  mavlink_status_t st;
  std::memset(&st, 0, sizeof(st));
  st.current_tx_seq = *seq;
  mavlink_message_t msg;
  std::memset(&msg, 0, sizeof(msg));
  encode(system_id, component_id, &st, &msg, &payload);
  *seq = st.current_tx_seq;
  Bytes out(MAVLINK_MAX_PACKET_LEN);
  out.resize(mavlink_msg_to_send_buffer(out.data(), &msg));
  return out;
}

}  // namespace

Bytes Encoder::heartbeat() {
  mavlink_heartbeat_t m{};
  m.type = MAV_TYPE_ONBOARD_CONTROLLER;
  m.autopilot = MAV_AUTOPILOT_INVALID;
  m.system_status = MAV_STATE_ACTIVE;
  m.mavlink_version = 3;
  return pack(&seq_, system_id_, component_id_, mavlink_msg_heartbeat_encode_status, m);
}

Bytes Encoder::setAttitudeTarget(uint32_t time_boot_ms, uint8_t target_system,
                                 uint8_t target_component, const AttitudeTarget& t) {
  mavlink_set_attitude_target_t m{};
  m.time_boot_ms = time_boot_ms;
  m.target_system = target_system;
  m.target_component = target_component;
  m.type_mask = ATTITUDE_TARGET_TYPEMASK_BODY_ROLL_RATE_IGNORE |
                ATTITUDE_TARGET_TYPEMASK_BODY_PITCH_RATE_IGNORE;
  const Eigen::Quaterniond q = t.ned_from_frd.normalized();
  m.q[0] = static_cast<float>(q.w());
  m.q[1] = static_cast<float>(q.x());
  m.q[2] = static_cast<float>(q.y());
  m.q[3] = static_cast<float>(q.z());
  m.body_yaw_rate = static_cast<float>(t.body_yaw_rate_radps);
  m.thrust = static_cast<float>(t.thrust);
  return pack(&seq_, system_id_, component_id_, mavlink_msg_set_attitude_target_encode_status, m);
}

Bytes Encoder::commandLong(uint8_t target_system, uint8_t target_component, uint16_t command,
                           const std::array<float, 7>& p, uint8_t confirmation) {
  mavlink_command_long_t m{};
  m.target_system = target_system;
  m.target_component = target_component;
  m.command = command;
  m.confirmation = confirmation;
  m.param1 = p[0];
  m.param2 = p[1];
  m.param3 = p[2];
  m.param4 = p[3];
  m.param5 = p[4];
  m.param6 = p[5];
  m.param7 = p[6];
  return pack(&seq_, system_id_, component_id_, mavlink_msg_command_long_encode_status, m);
}

Bytes Encoder::setMessageInterval(uint8_t target_system, uint8_t target_component,
                                  uint32_t message_id, double rate_hz) {
  // MAV_CMD_SET_MESSAGE_INTERVAL: param2 is the interval [us], -1 stops, 0 the default.
  const float interval_us =
      rate_hz > 0.0 ? static_cast<float>(1e6 / rate_hz) : (rate_hz < 0.0 ? -1.0f : 0.0f);
  return commandLong(target_system, target_component, MAV_CMD_SET_MESSAGE_INTERVAL,
                     {static_cast<float>(message_id), interval_us, 0, 0, 0, 0, 0});
}

Bytes Encoder::doSetMode(uint8_t target_system, uint8_t target_component, uint32_t mode,
                         uint32_t sub_mode) {
  return commandLong(target_system, target_component, MAV_CMD_DO_SET_MODE,
                     {static_cast<float>(MAV_MODE_FLAG_CUSTOM_MODE_ENABLED),
                      static_cast<float>(mode), static_cast<float>(sub_mode), 0, 0, 0, 0});
}

Bytes Encoder::timesync(const Timesync& t) {
  mavlink_timesync_t m{};
  m.tc1 = t.tc1;
  m.ts1 = t.ts1;
  return pack(&seq_, system_id_, component_id_, mavlink_msg_timesync_encode_status, m);
}

Bytes Encoder::autopilotHeartbeat(uint8_t autopilot, uint8_t base_mode, uint32_t custom_mode) {
  mavlink_heartbeat_t m{};
  m.type = MAV_TYPE_QUADROTOR;
  m.autopilot = autopilot;
  m.base_mode = base_mode;
  m.custom_mode = custom_mode;
  m.system_status = MAV_STATE_ACTIVE;
  m.mavlink_version = 3;
  return pack(&seq_, system_id_, component_id_, mavlink_msg_heartbeat_encode_status, m);
}

Bytes Encoder::attitudeQuaternion(uint32_t time_boot_ms, const Eigen::Quaterniond& ned_from_frd,
                                  const Eigen::Vector3d& rate) {
  mavlink_attitude_quaternion_t m{};
  m.time_boot_ms = time_boot_ms;
  m.q1 = static_cast<float>(ned_from_frd.w());
  m.q2 = static_cast<float>(ned_from_frd.x());
  m.q3 = static_cast<float>(ned_from_frd.y());
  m.q4 = static_cast<float>(ned_from_frd.z());
  m.rollspeed = static_cast<float>(rate.x());
  m.pitchspeed = static_cast<float>(rate.y());
  m.yawspeed = static_cast<float>(rate.z());
  return pack(&seq_, system_id_, component_id_, mavlink_msg_attitude_quaternion_encode_status, m);
}

Bytes Encoder::attitude(uint32_t time_boot_ms, double roll, double pitch, double yaw,
                        const Eigen::Vector3d& rate) {
  mavlink_attitude_t m{};
  m.time_boot_ms = time_boot_ms;
  m.roll = static_cast<float>(roll);
  m.pitch = static_cast<float>(pitch);
  m.yaw = static_cast<float>(yaw);
  m.rollspeed = static_cast<float>(rate.x());
  m.pitchspeed = static_cast<float>(rate.y());
  m.yawspeed = static_cast<float>(rate.z());
  return pack(&seq_, system_id_, component_id_, mavlink_msg_attitude_encode_status, m);
}

Bytes Encoder::highresImu(uint64_t time_usec, const Eigen::Vector3d& a, const Eigen::Vector3d& g) {
  mavlink_highres_imu_t m{};
  m.time_usec = time_usec;
  m.xacc = static_cast<float>(a.x());
  m.yacc = static_cast<float>(a.y());
  m.zacc = static_cast<float>(a.z());
  m.xgyro = static_cast<float>(g.x());
  m.ygyro = static_cast<float>(g.y());
  m.zgyro = static_cast<float>(g.z());
  m.fields_updated = 0x3f;  // accelerometer and gyroscope
  return pack(&seq_, system_id_, component_id_, mavlink_msg_highres_imu_encode_status, m);
}

Bytes Encoder::scaledImu(uint32_t time_boot_ms, const Eigen::Vector3d& a,
                         const Eigen::Vector3d& g) {
  mavlink_scaled_imu_t m{};
  m.time_boot_ms = time_boot_ms;
  const double mg = 1000.0 / 9.80665;
  m.xacc = static_cast<int16_t>(std::lround(a.x() * mg));
  m.yacc = static_cast<int16_t>(std::lround(a.y() * mg));
  m.zacc = static_cast<int16_t>(std::lround(a.z() * mg));
  m.xgyro = static_cast<int16_t>(std::lround(g.x() * 1000.0));
  m.ygyro = static_cast<int16_t>(std::lround(g.y() * 1000.0));
  m.zgyro = static_cast<int16_t>(std::lround(g.z() * 1000.0));
  return pack(&seq_, system_id_, component_id_, mavlink_msg_scaled_imu_encode_status, m);
}

Bytes Encoder::distanceSensor(uint32_t time_boot_ms, double range_m, double min_m, double max_m,
                              uint8_t orientation, double variance_m2, uint8_t id) {
  mavlink_distance_sensor_t m{};
  m.time_boot_ms = time_boot_ms;
  m.current_distance = static_cast<uint16_t>(std::lround(range_m * 100.0));
  m.min_distance = static_cast<uint16_t>(std::lround(min_m * 100.0));
  m.max_distance = static_cast<uint16_t>(std::lround(max_m * 100.0));
  m.type = MAV_DISTANCE_SENSOR_ULTRASOUND;
  m.id = id;
  m.orientation = orientation;
  m.covariance = variance_m2 < 0.0
                     ? UINT8_MAX
                     : static_cast<uint8_t>(std::min(254.0, std::round(variance_m2 * 1e4)));
  return pack(&seq_, system_id_, component_id_, mavlink_msg_distance_sensor_encode_status, m);
}

Bytes Encoder::batteryStatus(const std::vector<double>& cells_v, double current_a, int remaining) {
  mavlink_battery_status_t m{};
  for (int i = 0; i < 10; ++i) m.voltages[i] = UINT16_MAX;
  for (std::size_t i = 0; i < cells_v.size() && i < 10; ++i) {
    m.voltages[i] = static_cast<uint16_t>(std::lround(cells_v[i] * 1000.0));
  }
  m.current_battery = current_a < 0.0 ? -1 : static_cast<int16_t>(std::lround(current_a * 100.0));
  m.battery_remaining = static_cast<int8_t>(remaining);
  m.temperature = INT16_MAX;
  m.current_consumed = -1;
  m.energy_consumed = -1;
  return pack(&seq_, system_id_, component_id_, mavlink_msg_battery_status_encode_status, m);
}

Bytes Encoder::sysStatus(double voltage_v, double current_a, int remaining) {
  mavlink_sys_status_t m{};
  m.voltage_battery = static_cast<uint16_t>(std::lround(voltage_v * 1000.0));
  m.current_battery = current_a < 0.0 ? -1 : static_cast<int16_t>(std::lround(current_a * 100.0));
  m.battery_remaining = static_cast<int8_t>(remaining);
  return pack(&seq_, system_id_, component_id_, mavlink_msg_sys_status_encode_status, m);
}

Bytes Encoder::commandAck(uint16_t command, uint8_t result) {
  mavlink_command_ack_t m{};
  m.command = command;
  m.result = result;
  return pack(&seq_, system_id_, component_id_, mavlink_msg_command_ack_encode_status, m);
}

// ------------------------------------------------------------------------------------------ parser

struct StreamParser::State {
  mavlink_message_t rx;
  mavlink_status_t status;
  mavlink_message_t out;
  mavlink_status_t out_status;
};

StreamParser::StreamParser(const ParserParams& p) : params_(p), state_(new State) {
  std::memset(state_.get(), 0, sizeof(State));
}
StreamParser::~StreamParser() = default;

void StreamParser::feed(const uint8_t* data, std::size_t n) {
  State& s = *state_;
  for (std::size_t i = 0; i < n; ++i) {
    ++stats_.bytes;
    const uint8_t r = mavlink_frame_char_buffer(&s.rx, &s.status, data[i], &s.out, &s.out_status);
    if (r == MAVLINK_FRAMING_OK) {
      ++stats_.frames;
      if (s.out.magic == MAVLINK_STX_MAVLINK1) ++stats_.mavlink1;
      if (observer_) observer_(s.out.msgid);
      if (acceptSequence(s.out.sysid, s.out.compid, s.out.seq)) dispatch(&s.out);
    } else if ((r == MAVLINK_FRAMING_BAD_CRC || r == MAVLINK_FRAMING_BAD_SIGNATURE) &&
               s.status.parse_state != MAVLINK_PARSE_STATE_SIGNATURE_WAIT_BAD_CRC) {
      // A frame flagged as signed whose CRC is wrong is reported twice by the generated parser:
      // at its CRC and again after its 13 signature bytes; it is counted at the second.
      // Without an entry the parser has no CRC_EXTRA to check against: an id of another dialect.
      ++stats_.rejected[static_cast<int>(mavlink_get_msg_entry(s.rx.msgid) == nullptr
                                             ? Rejection::kUnknownId
                                             : Rejection::kBadCrc)];
    }
  }
}

bool StreamParser::acceptSequence(uint8_t sysid, uint8_t compid, uint8_t seq) {
  const uint16_t key = static_cast<uint16_t>(sysid << 8 | compid);
  auto it = last_seq_.find(key);
  if (it == last_seq_.end()) {
    last_seq_[key] = seq;
    return true;
  }
  const int step = (seq - it->second) & 0xff;  // 1: the next one
  int& late = late_in_row_[key];
  if (step == 0 || step > 256 - params_.late_window) {
    // Three in a row are no longer a late frame but a source that restarted its count.
    if (++late < 3) {
      ++stats_.rejected[static_cast<int>(Rejection::kOutOfSequence)];
      return false;
    }
  } else if (step > 1) {
    ++stats_.sequence_gaps;
    stats_.frames_lost += static_cast<uint64_t>(step - 1);
  }
  late = 0;
  it->second = seq;
  return true;
}

void StreamParser::dispatch(const void* raw) {
  const mavlink_message_t& msg = *static_cast<const mavlink_message_t*>(raw);
  if (msg.sysid != params_.target_system || msg.compid != params_.target_component) {
    ++stats_.other_source;
    return;
  }
  Decoded d;
  d.message_id = msg.msgid;
  d.system_id = msg.sysid;
  d.component_id = msg.compid;
  auto bad = [this] { ++stats_.rejected[static_cast<int>(Rejection::kBadValue)]; };
  switch (msg.msgid) {
    case MAVLINK_MSG_ID_HEARTBEAT: {
      mavlink_heartbeat_t m;
      mavlink_msg_heartbeat_decode(&msg, &m);
      d.kind = Decoded::Kind::kHeartbeat;
      d.heartbeat.type = m.type;
      d.heartbeat.autopilot = m.autopilot;
      d.heartbeat.base_mode = m.base_mode;
      d.heartbeat.custom_mode = m.custom_mode;
      d.heartbeat.system_status = m.system_status;
      d.heartbeat.armed = (m.base_mode & MAV_MODE_FLAG_SAFETY_ARMED) != 0;
      break;
    }
    case MAVLINK_MSG_ID_ATTITUDE_QUATERNION:
    case MAVLINK_MSG_ID_ATTITUDE: {
      Eigen::Quaterniond ned_from_frd;
      Eigen::Vector3d rate;
      uint32_t t_ms;
      if (msg.msgid == MAVLINK_MSG_ID_ATTITUDE_QUATERNION) {
        mavlink_attitude_quaternion_t m;
        mavlink_msg_attitude_quaternion_decode(&msg, &m);
        ned_from_frd = Eigen::Quaterniond(m.q1, m.q2, m.q3, m.q4);
        rate = Eigen::Vector3d(m.rollspeed, m.pitchspeed, m.yawspeed);
        t_ms = m.time_boot_ms;
      } else {
        mavlink_attitude_t m;
        mavlink_msg_attitude_decode(&msg, &m);
        ned_from_frd = Eigen::AngleAxisd(m.yaw, Eigen::Vector3d::UnitZ()) *
                       Eigen::AngleAxisd(m.pitch, Eigen::Vector3d::UnitY()) *
                       Eigen::AngleAxisd(m.roll, Eigen::Vector3d::UnitX());
        rate = Eigen::Vector3d(m.rollspeed, m.pitchspeed, m.yawspeed);
        t_ms = m.time_boot_ms;
      }
      const double norm = ned_from_frd.norm();
      if (!std::isfinite(norm) || std::abs(norm - 1.0) > 0.01 || !finite(rate)) return bad();
      ned_from_frd.normalize();
      d.kind = Decoded::Kind::kAttitude;
      d.attitude.autopilot_time_s = t_ms * 1e-3;
      d.attitude.enu_from_flu = enuFromNed() * ned_from_frd * frdFromFlu();
      d.attitude.rate_flu_radps = fluFromFrd(rate);
      d.attitude.heading_ned_rad = headingOf(ned_from_frd);
      break;
    }
    case MAVLINK_MSG_ID_HIGHRES_IMU: {
      mavlink_highres_imu_t m;
      mavlink_msg_highres_imu_decode(&msg, &m);
      // fields_updated 0: a sender that does not fill it; otherwise accelerometer and gyroscope
      // must both be new (PX4 also sends updates of the magnetometer or barometer alone).
      if (m.fields_updated != 0 && (m.fields_updated & 0x3f) != 0x3f) {
        ++stats_.not_used;
        return;
      }
      d.kind = Decoded::Kind::kImu;
      d.imu.autopilot_time_s = static_cast<double>(m.time_usec) * 1e-6;
      d.imu.accel_flu_mps2 = fluFromFrd(m.xacc, m.yacc, m.zacc);
      d.imu.gyro_flu_radps = fluFromFrd(m.xgyro, m.ygyro, m.zgyro);
      d.imu.from_highres = true;
      if (!finite(d.imu.accel_flu_mps2) || !finite(d.imu.gyro_flu_radps)) return bad();
      break;
    }
    case MAVLINK_MSG_ID_SCALED_IMU: {
      mavlink_scaled_imu_t m;
      mavlink_msg_scaled_imu_decode(&msg, &m);
      const double mps2_per_mg = 9.80665e-3;
      d.kind = Decoded::Kind::kImu;
      d.imu.autopilot_time_s = m.time_boot_ms * 1e-3;
      d.imu.accel_flu_mps2 = fluFromFrd(m.xacc, m.yacc, m.zacc) * mps2_per_mg;
      d.imu.gyro_flu_radps = fluFromFrd(m.xgyro, m.ygyro, m.zgyro) * 1e-3;
      break;
    }
    case MAVLINK_MSG_ID_DISTANCE_SENSOR: {
      mavlink_distance_sensor_t m;
      mavlink_msg_distance_sensor_decode(&msg, &m);
      if (m.orientation != MAV_SENSOR_ROTATION_PITCH_270) {
        ++stats_.not_used;  // only the downward range is the altitude filter's
        return;
      }
      d.kind = Decoded::Kind::kRange;
      d.range.autopilot_time_s = m.time_boot_ms * 1e-3;
      d.range.range_m = m.current_distance * 0.01;
      d.range.min_m = m.min_distance * 0.01;
      d.range.max_m = m.max_distance * 0.01;
      d.range.variance_m2 = m.covariance == UINT8_MAX ? -1.0 : m.covariance * 1e-4;
      d.range.sensor_id = m.id;
      d.range.orientation = m.orientation;
      break;
    }
    case MAVLINK_MSG_ID_BATTERY_STATUS: {
      mavlink_battery_status_t m;
      mavlink_msg_battery_status_decode(&msg, &m);
      if (m.id != 0) {
        ++stats_.not_used;
        return;
      }
      double v = 0.0;
      for (int i = 0; i < 10; ++i) {
        if (m.voltages[i] != UINT16_MAX) v += m.voltages[i] * 1e-3;
      }
      if (m.voltages[0] == UINT16_MAX) return bad();
      d.kind = Decoded::Kind::kBattery;
      d.battery.voltage_v = v;
      d.battery.current_a = m.current_battery < 0 ? -1.0 : m.current_battery * 0.01;
      d.battery.remaining = m.battery_remaining < 0 ? -1.0 : m.battery_remaining * 0.01;
      break;
    }
    case MAVLINK_MSG_ID_SYS_STATUS: {
      mavlink_sys_status_t m;
      mavlink_msg_sys_status_decode(&msg, &m);
      if (m.voltage_battery == UINT16_MAX || m.voltage_battery == 0) {
        ++stats_.not_used;  // no battery monitor configured
        return;
      }
      d.kind = Decoded::Kind::kBattery;
      d.battery.voltage_v = m.voltage_battery * 1e-3;
      d.battery.current_a = m.current_battery < 0 ? -1.0 : m.current_battery * 0.01;
      d.battery.remaining = m.battery_remaining < 0 ? -1.0 : m.battery_remaining * 0.01;
      d.battery.from_sys_status = true;
      break;
    }
    case MAVLINK_MSG_ID_TIMESYNC: {
      mavlink_timesync_t m;
      mavlink_msg_timesync_decode(&msg, &m);
      d.kind = Decoded::Kind::kTimesync;
      d.timesync.tc1 = m.tc1;
      d.timesync.ts1 = m.ts1;
      break;
    }
    case MAVLINK_MSG_ID_COMMAND_ACK: {
      mavlink_command_ack_t m;
      mavlink_msg_command_ack_decode(&msg, &m);
      d.kind = Decoded::Kind::kCommandAck;
      d.ack.command = m.command;
      d.ack.result = m.result;
      break;
    }
    default:
      ++stats_.not_used;
      return;
  }
  if (handler_) handler_(d);
}

}  // namespace mavlink
}  // namespace pole_quad
