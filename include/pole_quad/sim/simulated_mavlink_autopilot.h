// A stand-in PX4 autopilot for the MAVLink software-in-the-loop flight, without ROS, sockets or
// clocks: bytes in, messages out, time passed in as seconds. It flies the same sim::SilWorld as
// the simulated MikroKopter FlightCtrl (plant with eq. 23, IMU, sonar, battery, RC pilot):
//  - HEARTBEAT at 1 Hz, MAV_TYPE_QUADROTOR / MAV_AUTOPILOT_PX4, armed, custom_mode = PX4's main
//    mode (bits 16-23): POSCTL while the pilot flies, OFFBOARD while it follows set-points;
//  - ATTITUDE_QUATERNION, HIGHRES_IMU (FRD/NED, from the world's FlightCtrl sample),
//    DISTANCE_SENSOR (the sonar, facing down) and BATTERY_STATUS / SYS_STATUS at the rates
//    MAV_CMD_SET_MESSAGE_INTERVAL asks for (COMMAND_LONG, answered by COMMAND_ACK), stamped
//    with its own boot clock; TIMESYNC requests answered with that clock;
//  - MAV_CMD_DO_SET_MODE to OFFBOARD accepted only after SET_ATTITUDE_TARGET has streamed for
//    offboard_stream_min_s without a gap (else MAV_RESULT_TEMPORARILY_REJECTED, as PX4's
//    commander answers a mode it cannot enter) and while the pilot's mode switch allows it;
//    other pilot modes (MANUAL, ALTCTL, POSCTL, STABILIZED) accepted at any time;
//  - in OFFBOARD the newest attitude target drives the world (SilWorld::setAttitudeTarget);
//  - offboard-loss failsafe: no set-point for offboard_loss_timeout_s (COM_OF_LOSS_T) -> POSCTL,
//    counted; the pilot's mode switch (SilWorld::rcTakeover: the RC switch off) -> POSCTL,
//    counted as a hand-back. OFFBOARD is entered again only when DO_SET_MODE asks for it.
//  - every frame that fails its checksum, has an unknown id or carries an unusable value is
//    counted by reason and otherwise ignored.
// Serial links are not rate-limited here (a MAVLink port runs at 921600 baud, ~25x what these
// streams need).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "pole_quad/sim/sil_world.h"
#include "pole_quad/sim/simulated_mavlink_autopilot_params.h"

namespace pole_quad {
namespace sim {

// PX4's main modes (custom_mode bits 16-23).
namespace px4_mode {
constexpr std::uint32_t kManual = 1, kAltctl = 2, kPosctl = 3, kOffboard = 6, kStabilized = 7;
}

struct SimulatedMavlinkAutopilotStats {
  std::uint64_t bytes_received = 0;
  std::uint64_t frames_received = 0;      // valid checksum
  std::uint64_t rejected_bad_crc = 0;     // checksum mismatch on an id of the dialect
  std::uint64_t rejected_unknown_id = 0;  // an id the dialect does not define
  std::uint64_t rejected_bad_value =
      0;                         // a set-point or command with a non-finite or impossible field
  std::uint64_t not_for_us = 0;  // addressed to another system or component
  std::uint64_t not_used = 0;    // valid messages this autopilot ignores
  std::uint64_t heartbeats_received = 0;
  std::uint64_t setpoints_received = 0;  // usable SET_ATTITUDE_TARGET
  std::uint64_t setpoints_applied = 0;   // of those, received while in OFFBOARD
  std::uint64_t stream_restarts = 0;     // a set-point after a gap: the 1 s count began again
  std::uint64_t commands_received = 0;
  std::uint64_t commands_unsupported = 0;
  std::uint64_t interval_requests = 0;
  std::uint64_t interval_refused = 0;
  std::uint64_t mode_requests = 0;
  std::uint64_t offboard_refused = 0;  // DO_SET_MODE OFFBOARD answered TEMPORARILY_REJECTED
  std::uint64_t mode_refused = 0;      // DO_SET_MODE to a mode this autopilot does not fly
  std::uint64_t offboard_entries = 0;
  std::uint64_t offboard_loss_failsafes = 0;    // COM_OF_LOSS_T expired in OFFBOARD
  std::uint64_t rc_mode_switch_hand_backs = 0;  // the pilot's switch took OFFBOARD away
  std::uint64_t mode_hand_backs = 0;            // DO_SET_MODE left OFFBOARD (the bridge's)
  std::uint64_t timesync_answered = 0;
  std::uint64_t heartbeats_sent = 0, attitude_sent = 0, imu_sent = 0, range_sent = 0;
  std::uint64_t battery_sent = 0, acks_sent = 0;
  std::uint64_t bad_crc_frames_sent = 0;  // fault: frames sent with a corrupted checksum
  std::uint64_t garbage_bytes_sent = 0;   // fault: random bytes between the frames
};

class SimulatedMavlinkAutopilot {
 public:
  using Message = std::vector<std::uint8_t>;  // one MAVLink 2 frame (one UDP datagram)

  // world is stepped by step(); it must outlive this object.
  SimulatedMavlinkAutopilot(SilWorld* world, const SimulatedMavlinkAutopilotParams& params = {});
  ~SimulatedMavlinkAutopilot();
  SimulatedMavlinkAutopilot(const SimulatedMavlinkAutopilot&) = delete;
  SimulatedMavlinkAutopilot& operator=(const SimulatedMavlinkAutopilot&) = delete;

  // Bytes from the onboard computer, received at world time t_s (any chunking). Replies
  // (COMMAND_ACK, TIMESYNC) go out at the next step().
  void receive(const std::uint8_t* data, std::size_t n, double t_s);
  void receive(const Message& m, double t_s) { receive(m.data(), m.size(), t_s); }
  // Runs the failsafes, advances the world to t_s (non-decreasing) and appends the messages due
  // by then (replies first, then the streams) to *out.
  void step(double t_s, std::vector<Message>* out);
  // A new wire (the pseudo-terminal reopened): forgets a half-received frame.
  void resetLink();
  // Faults on what it sends: the next n frames other than HEARTBEAT with a corrupted checksum
  // (the bridge must count and drop them), and n random bytes (never a MAVLink start byte) as
  // one message of their own.
  void injectBadCrc(int n) { bad_crc_pending_ += n > 0 ? n : 0; }
  void injectGarbage(std::size_t n) { garbage_pending_ += n; }

  std::uint32_t mainMode() const { return main_mode_; }
  bool offboard() const { return main_mode_ == px4_mode::kOffboard; }
  // The autopilot's own clock at world time t_s [s since its boot].
  double bootTime(double t_s) const { return t_s + p_.boot_offset_s; }
  // Since when the current set-point stream has run without a gap (-1: none), and the newest
  // set-point's world time (-1: none).
  double streamStartS() const { return stream_start_t_; }
  double lastSetpointS() const { return last_setpoint_t_; }
  // World time OFFBOARD was last entered (-1: never).
  double lastOffboardEntryS() const { return offboard_entry_t_; }
  // Stream intervals now [s]; <= 0: off.
  double attitudeIntervalS() const { return attitude_.interval_s; }
  double imuIntervalS() const { return imu_.interval_s; }
  double rangeIntervalS() const { return range_.interval_s; }
  double batteryIntervalS() const { return battery_.interval_s; }
  const SimulatedMavlinkAutopilotStats& stats() const { return stats_; }
  const SimulatedMavlinkAutopilotParams& params() const { return p_; }

 private:
  struct Stream {
    double interval_s = 0.0;  // <= 0: off
    double next_t = 0.0;
  };
  struct Impl;  // the generated library's parser state and the encoder (codec.cpp's)
  void dispatch(const void* msg, double t_s);
  void onSetAttitudeTarget(const void* msg, double t_s);
  void onCommandLong(const void* msg, double t_s);
  void onSetMode(std::uint32_t mode, std::uint16_t command, double t_s);
  void ack(std::uint16_t command, std::uint8_t result);
  Stream* streamFor(std::uint32_t message_id, double* default_rate_hz);
  static bool due(Stream* s, double t_s);
  void sendSample(bool attitude, bool imu, double t_s, std::vector<Message>* out);
  void applyWireFaults(std::size_t first, std::vector<Message>* out);

  SilWorld* world_;
  SimulatedMavlinkAutopilotParams p_;
  std::unique_ptr<Impl> impl_;
  std::uint32_t main_mode_ = px4_mode::kPosctl;
  double stream_start_t_ = -1.0, last_setpoint_t_ = -1.0, offboard_entry_t_ = -1.0;
  Stream heartbeat_, attitude_, imu_, range_, battery_, sys_status_;
  double range_sent_sample_t_ = -1.0;  // the sonar reading last sent, and when
  double range_sent_t_ = -1e9;
  double last_voltage_v_ = 0.0;
  std::vector<Message> replies_;
  int bad_crc_pending_ = 0;
  std::size_t garbage_pending_ = 0;
  std::uint32_t garbage_state_ = 0x2545F491u;  // xorshift32: the fault's bytes, reproducible
  SimulatedMavlinkAutopilotStats stats_;
};

}  // namespace sim
}  // namespace pole_quad
