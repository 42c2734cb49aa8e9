// MAVLink 2 on the wire, for the bridge to an autopilot (PX4 offboard, ArduPilot GUIDED_NOGPS):
// an Encoder of the messages the bridge sends (and, for tests and a simulated autopilot, of those
// an autopilot sends), and a StreamParser that frames arbitrarily chunked bytes, converts the
// messages the bridge uses into the REP-103 structs of messages.h and counts every rejected
// frame by reason. The generated C headers (mavgen, at build time) are seen only by codec.cpp,
// so this header and its users stay free of them. Each object keeps its own sequence number and
// parser state: nothing lives in the generated library's per-channel globals.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <vector>

#include "pole_quad/mavlink/messages.h"

namespace pole_quad {
namespace mavlink {

using Bytes = std::vector<uint8_t>;

// Message ids and constants of the common dialect the bridge uses (checked against the generated
// headers in codec.cpp, so a definition that moved fails the build).
namespace ids {
constexpr uint32_t kHeartbeat = 0;
constexpr uint32_t kSysStatus = 1;
constexpr uint32_t kScaledImu = 26;
constexpr uint32_t kAttitude = 30;
constexpr uint32_t kAttitudeQuaternion = 31;
constexpr uint32_t kCommandLong = 76;
constexpr uint32_t kCommandAck = 77;
constexpr uint32_t kSetAttitudeTarget = 82;
constexpr uint32_t kHighresImu = 105;
constexpr uint32_t kTimesync = 111;
constexpr uint32_t kDistanceSensor = 132;
constexpr uint32_t kBatteryStatus = 147;
constexpr uint16_t kCmdDoSetMode = 176;
constexpr uint16_t kCmdSetMessageInterval = 511;
constexpr uint8_t kAutopilotArduPilot = 3;   // MAV_AUTOPILOT_ARDUPILOTMEGA
constexpr uint8_t kAutopilotPx4 = 12;        // MAV_AUTOPILOT_PX4
constexpr uint8_t kSensorRotationDown = 25;  // MAV_SENSOR_ROTATION_PITCH_270
}  // namespace ids

// What SET_ATTITUDE_TARGET carries: FRD body in NED, body yaw rate, normalised thrust.
struct AttitudeTarget {
  Eigen::Quaterniond ned_from_frd = Eigen::Quaterniond::Identity();
  double body_yaw_rate_radps = 0.0;
  double thrust = 0.0;  // 0..1
};

class Encoder {
 public:
  Encoder(uint8_t system_id, uint8_t component_id)
      : system_id_(system_id), component_id_(component_id) {}

  // --- sent by the bridge
  // MAV_TYPE_ONBOARD_CONTROLLER, MAV_AUTOPILOT_INVALID, MAV_STATE_ACTIVE.
  Bytes heartbeat();
  // Roll and pitch rates ignored; attitude, yaw rate and thrust used.
  Bytes setAttitudeTarget(uint32_t time_boot_ms, uint8_t target_system, uint8_t target_component,
                          const AttitudeTarget& target);
  Bytes commandLong(uint8_t target_system, uint8_t target_component, uint16_t command,
                    const std::array<float, 7>& param, uint8_t confirmation = 0);
  // rate_hz > 0: that rate; 0: the autopilot's default; < 0: stop the stream.
  Bytes setMessageInterval(uint8_t target_system, uint8_t target_component, uint32_t message_id,
                           double rate_hz);
  // base_mode MAV_MODE_FLAG_CUSTOM_MODE_ENABLED with custom mode `mode` (PX4: the main mode,
  // ArduPilot: the mode number) and PX4's sub mode.
  Bytes doSetMode(uint8_t target_system, uint8_t target_component, uint32_t mode,
                  uint32_t sub_mode = 0);
  Bytes timesync(const Timesync& t);

  // --- sent by an autopilot (tests, a simulated autopilot); raw wire conventions (FRD/NED).
  Bytes autopilotHeartbeat(uint8_t autopilot, uint8_t base_mode, uint32_t custom_mode);
  Bytes attitudeQuaternion(uint32_t time_boot_ms, const Eigen::Quaterniond& ned_from_frd,
                           const Eigen::Vector3d& rate_frd_radps);
  Bytes attitude(uint32_t time_boot_ms, double roll_rad, double pitch_rad, double yaw_rad,
                 const Eigen::Vector3d& rate_frd_radps);
  Bytes highresImu(uint64_t time_usec, const Eigen::Vector3d& accel_frd_mps2,
                   const Eigen::Vector3d& gyro_frd_radps);
  Bytes scaledImu(uint32_t time_boot_ms, const Eigen::Vector3d& accel_frd_mps2,
                  const Eigen::Vector3d& gyro_frd_radps);
  Bytes distanceSensor(uint32_t time_boot_ms, double range_m, double min_m, double max_m,
                       uint8_t orientation, double variance_m2 = -1.0, uint8_t id = 0);
  Bytes batteryStatus(const std::vector<double>& cell_voltages_v, double current_a,
                      int remaining_percent);
  Bytes sysStatus(double voltage_v, double current_a, int remaining_percent);
  Bytes commandAck(uint16_t command, uint8_t result);

  uint8_t nextSequence() const { return seq_; }
  void setNextSequence(uint8_t s) { seq_ = s; }

 private:
  uint8_t system_id_, component_id_;
  uint8_t seq_ = 0;
};

enum class Rejection {
  kBadCrc = 0,     // checksum mismatch on a message id of the dialect
  kUnknownId,      // a message id the dialects do not define (its CRC cannot be checked)
  kOutOfSequence,  // a repeated or late sequence number from a source (dropped)
  kBadValue,       // a message the bridge uses with a non-finite or impossible field
  kCount
};
constexpr int kRejectionCount = static_cast<int>(Rejection::kCount);
const char* rejectionName(Rejection r);

struct ParserStats {
  uint64_t bytes = 0;
  uint64_t frames = 0;  // frames with a valid checksum
  uint64_t rejected[kRejectionCount] = {};
  uint64_t sequence_gaps = 0;  // forward jumps of a source's sequence (frames lost before it)
  uint64_t frames_lost = 0;    // their sum
  uint64_t other_source = 0;   // valid frames from a system/component we do not talk to
  uint64_t not_used = 0;       // valid frames of messages the bridge does not use
  uint64_t mavlink1 = 0;       // valid MAVLink 1 frames (accepted; the autopilot's port may be v1)
  uint64_t count(Rejection r) const { return rejected[static_cast<int>(r)]; }
  uint64_t totalRejected() const;
};

// One decoded message the bridge uses; only the member of `kind` is meaningful.
struct Decoded {
  enum class Kind { kHeartbeat, kAttitude, kImu, kRange, kBattery, kTimesync, kCommandAck };
  Kind kind = Kind::kHeartbeat;
  uint32_t message_id = 0;
  uint8_t system_id = 0, component_id = 0;
  Heartbeat heartbeat;
  AttitudeSample attitude;
  ImuSample imu;
  RangeSample range;
  BatterySample battery;
  Timesync timesync;
  CommandAck ack;
};

struct ParserParams {
  uint8_t target_system = 1;
  uint8_t target_component = 1;
  // Sequence numbers this far behind a source's last one are a repeat or a late frame (dropped
  // and counted); a larger step back is taken as a jump (the autopilot rebooted, frames lost).
  int late_window = 16;
};

class StreamParser {
 public:
  using Handler = std::function<void(const Decoded&)>;
  explicit StreamParser(const ParserParams& p = ParserParams());
  ~StreamParser();
  StreamParser(const StreamParser&) = delete;
  StreamParser& operator=(const StreamParser&) = delete;

  void setHandler(Handler h) { handler_ = std::move(h); }
  // Consumes data[0..n); calls the handler for each message the bridge uses.
  void feed(const uint8_t* data, std::size_t n);
  void feed(const Bytes& b) { feed(b.data(), b.size()); }
  const ParserStats& stats() const { return stats_; }
  // Id of the last valid frame of any kind (so a stream requester sees every stream).
  using FrameObserver = std::function<void(uint32_t message_id)>;
  void setFrameObserver(FrameObserver f) { observer_ = std::move(f); }

 private:
  struct State;
  bool acceptSequence(uint8_t sysid, uint8_t compid, uint8_t seq);
  void dispatch(const void* msg);  // a mavlink_message_t with a valid checksum

  ParserParams params_;
  std::unique_ptr<State> state_;
  std::map<uint16_t, uint8_t> last_seq_;  // (sysid << 8 | compid) -> last accepted seq
  std::map<uint16_t, int> late_in_row_;   // consecutive late frames per source
  ParserStats stats_;
  Handler handler_;
  FrameObserver observer_;
};

}  // namespace mavlink
}  // namespace pole_quad
