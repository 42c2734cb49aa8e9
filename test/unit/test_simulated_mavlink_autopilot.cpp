// The simulated PX4 of the MAVLink SIL without ROS: its HEARTBEAT, the streams at the rates
// asked for, TIMESYNC on its boot clock, PX4's 1 s rule for OFFBOARD, the offboard-loss
// failsafe at COM_OF_LOSS_T, the pilot's mode switch as a hand-back, bad frames counted, and
// the attitude target reaching the plant; then the bridge's own core pieces (Encoder,
// StreamParser, TimeSync, StreamRequests, Engagement) closing the loop against it.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <vector>

#include "pole_quad/geometry/frame_conventions.h"
#include "pole_quad/mavlink/codec.h"
#include "pole_quad/mavlink/command_conversion.h"
#include "pole_quad/mavlink/engagement.h"
#include "pole_quad/mavlink/stream_requests.h"
#include "pole_quad/mavlink/time_sync.h"
#include "pole_quad/sim/simulated_mavlink_autopilot.h"

using namespace pole_quad;
namespace mav = pole_quad::mavlink;
using sim::SimulatedMavlinkAutopilot;
namespace px4 = sim::px4_mode;

namespace {

constexpr uint8_t kAccepted = 0, kTemporarilyRejected = 1, kDenied = 2;

// The world, the autopilot, and the bridge's side of the wire: its encoder (system 1,
// component 191) and a parser of what the autopilot sends.
struct Rig {
  explicit Rig(std::uint32_t seed = 1) : world(sim::SilWorldParams(), seed), ap(&world) {
    parser.setHandler([this](const mav::Decoded& d) { got.push_back({t, d}); });
  }
  void send(const mav::Bytes& b) { ap.receive(b, t); }
  // Steps the autopilot to t_end in steps of dt; before each step, each() may send.
  template <class F>
  void run(double t_end, double dt, F each) {
    while (t + dt <= t_end + 1e-9) {
      t += dt;
      each();
      std::vector<SimulatedMavlinkAutopilot::Message> out;
      ap.step(t, &out);
      for (const auto& m : out) parser.feed(m);
    }
  }
  void run(double t_end, double dt = 0.01) {
    run(t_end, dt, [] {});
  }
  double hoverThrust() const {
    const sim::PlantParams& p = world.params().plant;
    const double v = world.truth().battery_v;
    return p.mass_kg * p.gravity_mps2 / (p.thrust_coefficient_n_per_v2 * v * v);
  }
  // A level set-point at hover thrust, or the given tilt.
  void sendSetpoint(double roll = 0.0, double pitch = 0.0, double thrust = -1.0) {
    mav::AttitudeTarget a;
    a.ned_from_frd = Eigen::Quaterniond(geometry::worldFromTiltAndHeading(roll, pitch, 0.0));
    a.thrust = thrust < 0.0 ? hoverThrust() : thrust;
    send(bridge.setAttitudeTarget(static_cast<uint32_t>(t * 1e3), 1, 1, a));
  }
  void askMode(uint32_t mode) { send(bridge.doSetMode(1, 1, mode)); }
  // The result of the newest COMMAND_ACK for command (-1: none).
  int lastAck(uint16_t command) const {
    for (auto it = got.rbegin(); it != got.rend(); ++it) {
      if (it->second.kind == mav::Decoded::Kind::kCommandAck && it->second.ack.command == command) {
        return it->second.ack.result;
      }
    }
    return -1;
  }
  int count(mav::Decoded::Kind k, double t0 = -1.0) const {
    int n = 0;
    for (const auto& g : got) n += g.second.kind == k && g.first > t0;
    return n;
  }
  // Streams set-points at 100 Hz for `stream_s`, then asks for OFFBOARD (accepted).
  void engage(double stream_s = 1.05) {
    const double t0 = t;
    run(t0 + stream_s, 0.01, [this] { sendSetpoint(); });
    askMode(px4::kOffboard);
    run(t + 0.01, 0.01, [this] { sendSetpoint(); });
  }

  sim::SilWorld world;
  SimulatedMavlinkAutopilot ap;
  mav::Encoder bridge{1, 191};
  mav::StreamParser parser;
  std::vector<std::pair<double, mav::Decoded>> got;
  double t = 0.0;
};

}  // namespace

TEST(SimulatedMavlinkAutopilot, HeartbeatIsAnArmedPx4QuadrotorInPositionModeAt1Hz) {
  Rig r;
  r.run(5.0);
  std::vector<mav::Heartbeat> hb;
  for (const auto& g : r.got) {
    if (g.second.kind == mav::Decoded::Kind::kHeartbeat) hb.push_back(g.second.heartbeat);
  }
  // The first at the first step (t = 0.01 s), then on the 1 s schedule from t = 0: 1, 2 .. 5 s.
  ASSERT_EQ(hb.size(), 6u);
  for (const auto& h : hb) {
    EXPECT_EQ(h.type, 2);        // MAV_TYPE_QUADROTOR
    EXPECT_EQ(h.autopilot, 12);  // MAV_AUTOPILOT_PX4
    EXPECT_TRUE(h.armed);
    EXPECT_EQ(mav::px4MainMode(h.custom_mode), px4::kPosctl);
  }
  EXPECT_FALSE(r.world.externalActive());
}

TEST(SimulatedMavlinkAutopilot, StreamsAtTheRequestedRatesStampedWithItsBootClock) {
  Rig r;
  r.send(r.bridge.setMessageInterval(1, 1, mav::ids::kHighresImu, 100.0));
  r.send(r.bridge.setMessageInterval(1, 1, mav::ids::kAttitudeQuaternion, -1.0));  // stop
  r.send(r.bridge.setMessageInterval(1, 1, 33, 10.0));  // GLOBAL_POSITION_INT: none here
  r.run(0.01);
  EXPECT_EQ(r.ap.stats().interval_requests, 3u);
  EXPECT_EQ(r.ap.stats().interval_refused, 1u);
  r.run(2.01, 0.001);
  using K = mav::Decoded::Kind;
  // 100 Hz over (0.01, 2.01] s from a 1 kHz loop: 200, +-1 for where the first one fell.
  EXPECT_NEAR(r.count(K::kImu, 0.01), 200, 1);
  EXPECT_EQ(r.count(K::kAttitude, 0.01), 0);
  // The sonar's 20 Hz, once per reading: 40 +- 1 in 2 s.
  EXPECT_NEAR(r.count(K::kRange, 0.01), 40, 1);
  // BATTERY_STATUS and SYS_STATUS at their 1 Hz defaults: 2 each.
  EXPECT_NEAR(r.count(K::kBattery, 0.01), 4, 1);
  for (const auto& g : r.got) {
    if (g.second.kind != K::kImu) continue;
    // Sampled at the step's time: boot clock = world time + boot_offset_s (1 us resolution).
    EXPECT_NEAR(g.second.imu.autopilot_time_s, g.first + r.ap.params().boot_offset_s, 1e-6);
    // Level, at rest: the accelerometer feels +g up (REP-145 after the parser's FLU map),
    // within the accelerometer's 0.3 m/s^2 white noise and 0.02 bias (5 sigma).
    EXPECT_NEAR(g.second.imu.accel_flu_mps2.z(), 9.81, 1.6);
  }
  for (const auto& g : r.got) {
    if (g.second.kind == K::kRange) {
      EXPECT_EQ(g.second.range.orientation, mav::ids::kSensorRotationDown);
    }
    if (g.second.kind == K::kBattery && !g.second.battery.from_sys_status) {
      // 3 cells of V/3, each rounded to 1 mV.
      EXPECT_NEAR(g.second.battery.voltage_v, r.world.truth().battery_v, 0.1);
    }
  }
}

TEST(SimulatedMavlinkAutopilot, TimesyncIsAnsweredWithTheBootClock) {
  Rig r;
  r.run(2.0);
  mav::Timesync req;
  req.tc1 = 0;
  req.ts1 = 123456789012345;
  r.send(r.bridge.timesync(req));
  r.run(2.01);
  const mav::Decoded* reply = nullptr;
  for (const auto& g : r.got) {
    if (g.second.kind == mav::Decoded::Kind::kTimesync) reply = &g.second;
  }
  ASSERT_NE(reply, nullptr);
  EXPECT_EQ(reply->timesync.ts1, req.ts1);
  // Received at t = 2.0 s: tc1 = (2.0 + boot_offset_s) s in ns, exactly (llround).
  EXPECT_EQ(reply->timesync.tc1,
            static_cast<int64_t>(std::llround((2.0 + r.ap.params().boot_offset_s) * 1e9)));
  EXPECT_EQ(r.ap.stats().timesync_answered, 1u);
}

TEST(SimulatedMavlinkAutopilot, OffboardIsRefusedAtHalfASecondOfStreamAndAcceptedAfterOne) {
  Rig r;
  r.run(0.5);
  r.askMode(px4::kOffboard);  // no stream at all
  r.run(0.51);
  EXPECT_EQ(r.lastAck(mav::ids::kCmdDoSetMode), kTemporarilyRejected);
  const double stream_start = r.t + 0.01;
  r.run(stream_start + 0.5, 0.01, [&] { r.sendSetpoint(); });
  EXPECT_NEAR(r.ap.streamStartS(), stream_start, 1e-9);
  r.askMode(px4::kOffboard);  // 0.5 s of stream
  r.run(r.t + 0.01, 0.01, [&] { r.sendSetpoint(); });
  EXPECT_EQ(r.lastAck(mav::ids::kCmdDoSetMode), kTemporarilyRejected);
  EXPECT_EQ(r.ap.mainMode(), px4::kPosctl);
  EXPECT_FALSE(r.world.externalActive());
  r.run(stream_start + 1.0, 0.01, [&] { r.sendSetpoint(); });
  r.askMode(px4::kOffboard);  // 1.0 s of stream
  r.run(r.t + 0.01, 0.01, [&] { r.sendSetpoint(); });
  EXPECT_EQ(r.lastAck(mav::ids::kCmdDoSetMode), kAccepted);
  EXPECT_EQ(r.ap.mainMode(), px4::kOffboard);
  EXPECT_TRUE(r.world.externalActive());
  EXPECT_EQ(r.ap.stats().offboard_refused, 2u);
  EXPECT_EQ(r.ap.stats().offboard_entries, 1u);
  // The next HEARTBEAT says so.
  r.run(r.t + 1.0, 0.01, [&] { r.sendSetpoint(); });
  uint32_t mode = 0;
  for (const auto& g : r.got) {
    if (g.second.kind == mav::Decoded::Kind::kHeartbeat) mode = g.second.heartbeat.custom_mode;
  }
  EXPECT_EQ(mav::px4MainMode(mode), px4::kOffboard);
  // A mode PX4 has but this stand-in does not fly (AUTO) is denied; OFFBOARD stays.
  r.askMode(4);
  r.run(r.t + 0.01, 0.01, [&] { r.sendSetpoint(); });
  EXPECT_EQ(r.lastAck(mav::ids::kCmdDoSetMode), kDenied);
  EXPECT_EQ(r.ap.mainMode(), px4::kOffboard);
}

TEST(SimulatedMavlinkAutopilot, AGapLongerThanHalfASecondRestartsTheSecond) {
  Rig r;
  r.run(0.8, 0.01, [&] { r.sendSetpoint(); });
  r.run(1.4);  // 0.6 s without a set-point: below PX4's 2 Hz
  r.run(2.0, 0.01, [&] { r.sendSetpoint(); });
  // 1.99 s since the first set-point but 0.59 s since the stream began again.
  r.askMode(px4::kOffboard);
  r.run(2.01, 0.01, [&] { r.sendSetpoint(); });
  EXPECT_EQ(r.lastAck(mav::ids::kCmdDoSetMode), kTemporarilyRejected);
  EXPECT_EQ(r.ap.stats().stream_restarts, 1u);
}

TEST(SimulatedMavlinkAutopilot, OffboardLossFailsafeAtComOfLossTWithinOneTick) {
  Rig r;
  r.engage();
  ASSERT_TRUE(r.ap.offboard());
  const double last_setpoint = r.t;
  EXPECT_NEAR(r.ap.lastSetpointS(), last_setpoint, 1e-12);
  const double dt = 0.01;
  double left = -1.0;
  r.run(last_setpoint + 2.0, dt, [&] {
    if (left < 0.0 && !r.ap.offboard()) left = r.t - dt;  // the step that left it
  });
  // The first step more than COM_OF_LOSS_T (1.0 s) after the last set-point: (1.0, 1.0 + dt].
  ASSERT_GT(left, 0.0);
  EXPECT_GT(left - last_setpoint, r.ap.params().offboard_loss_timeout_s);
  EXPECT_LE(left - last_setpoint, r.ap.params().offboard_loss_timeout_s + dt + 1e-9);
  EXPECT_EQ(r.ap.mainMode(), px4::kPosctl);
  EXPECT_EQ(r.ap.stats().offboard_loss_failsafes, 1u);
  EXPECT_EQ(r.world.stats().hand_backs, 1u);
  EXPECT_FALSE(r.world.externalActive());
  // Set-points again: the pilot keeps it until OFFBOARD is asked for.
  r.run(r.t + 1.5, 0.01, [&] { r.sendSetpoint(); });
  EXPECT_EQ(r.ap.mainMode(), px4::kPosctl);
  r.askMode(px4::kOffboard);
  r.run(r.t + 0.01, 0.01, [&] { r.sendSetpoint(); });
  EXPECT_TRUE(r.ap.offboard());
  EXPECT_EQ(r.ap.stats().offboard_entries, 2u);
}

TEST(SimulatedMavlinkAutopilot, ThePilotsModeSwitchHandsBackAndOffboardWaitsForARequest) {
  Rig r;
  r.engage();
  ASSERT_TRUE(r.ap.offboard());
  r.world.rcTakeover(2.0);  // the pilot's switch to POSCTL, held 2 s
  r.run(r.t + 0.01, 0.01, [&] { r.sendSetpoint(); });
  EXPECT_EQ(r.ap.mainMode(), px4::kPosctl);
  EXPECT_EQ(r.ap.stats().rc_mode_switch_hand_backs, 1u);
  EXPECT_EQ(r.world.stats().hand_backs, 1u);
  // While he holds it OFFBOARD is refused, set-points or not.
  r.askMode(px4::kOffboard);
  r.run(r.t + 0.01, 0.01, [&] { r.sendSetpoint(); });
  EXPECT_EQ(r.lastAck(mav::ids::kCmdDoSetMode), kTemporarilyRejected);
  // His switch released, the set-points still flowing: still his until asked.
  r.run(r.t + 2.5, 0.01, [&] { r.sendSetpoint(); });
  EXPECT_TRUE(r.world.rcSwitchOn());
  EXPECT_EQ(r.ap.mainMode(), px4::kPosctl);
  EXPECT_EQ(r.world.stats().hand_backs, 1u);
  r.askMode(px4::kOffboard);
  r.run(r.t + 0.01, 0.01, [&] { r.sendSetpoint(); });
  EXPECT_TRUE(r.ap.offboard());
  EXPECT_EQ(r.ap.stats().offboard_loss_failsafes, 0u);
}

TEST(SimulatedMavlinkAutopilot, BadFramesAreCountedAndChangeNothing) {
  Rig r;
  r.run(0.1);
  mav::AttitudeTarget a;
  a.thrust = 0.5;
  mav::Bytes bad_crc = r.bridge.setAttitudeTarget(100, 1, 1, a);
  bad_crc[12] ^= 0x20;  // a payload byte
  r.send(bad_crc);
  mav::Bytes unknown = r.bridge.setAttitudeTarget(100, 1, 1, a);
  unknown[9] = 0x7f;  // msgid's high byte: no such message
  r.send(unknown);
  a.thrust = std::nan("");
  r.send(r.bridge.setAttitudeTarget(100, 1, 1, a));
  mav::AttitudeTarget other;
  other.thrust = 0.5;
  r.send(r.bridge.setAttitudeTarget(100, 7, 1, other));  // for system 7
  r.send(mav::Bytes{0x00, 0x13, 0x37, 0x55});            // noise between frames
  // Flagged as signed: its CRC no longer matches, and the parser would report it twice (at the
  // CRC and after the 13 signature bytes): counted once, as the bridge counts it.
  mav::Bytes signed_bad = r.bridge.setAttitudeTarget(100, 1, 1, a);
  signed_bad[2] |= 0x01;  // incompat_flags: MAVLINK_IFLAG_SIGNED
  signed_bad.insert(signed_bad.end(), 13, std::uint8_t{0});
  r.send(signed_bad);
  r.run(0.2);
  const auto& s = r.ap.stats();
  EXPECT_EQ(s.rejected_bad_crc, 2u);
  EXPECT_EQ(s.rejected_unknown_id, 1u);
  EXPECT_EQ(s.rejected_bad_value, 1u);
  EXPECT_EQ(s.not_for_us, 1u);
  EXPECT_EQ(s.setpoints_received, 0u);
  EXPECT_LT(r.ap.streamStartS(), 0.0);
  // An unsupported command is answered, not ignored.
  r.send(r.bridge.commandLong(1, 1, 400, {1, 0, 0, 0, 0, 0, 0}));  // ARM_DISARM
  r.run(0.21);
  EXPECT_EQ(r.lastAck(400), 3);  // MAV_RESULT_UNSUPPORTED
  EXPECT_EQ(r.world.stats().non_finite_inputs, 0u);
}

TEST(SimulatedMavlinkAutopilot, ItsWireFaultsAreWhatTheBridgesParserCounts) {
  Rig r;
  r.run(0.5);
  const uint64_t frames = r.parser.stats().frames;
  r.ap.injectBadCrc(3);
  r.ap.injectGarbage(40);
  r.run(1.0);
  EXPECT_EQ(r.ap.stats().bad_crc_frames_sent, 3u);
  EXPECT_EQ(r.ap.stats().garbage_bytes_sent, 40u);
  // Exactly the three frames refused for their checksum; the garbage holds no start byte, so
  // it frames nothing and every other frame still arrives.
  EXPECT_EQ(r.parser.stats().count(mav::Rejection::kBadCrc), 3u);
  EXPECT_EQ(r.parser.stats().totalRejected(), 3u);
  EXPECT_GT(r.parser.stats().frames, frames + 20);
}

TEST(SimulatedMavlinkAutopilot, TheAttitudeTargetReachesThePlant) {
  Rig r;
  r.run(1.0);  // the pilot settles
  r.engage();
  ASSERT_TRUE(r.ap.offboard());
  const double roll = 0.06, pitch = -0.04, thrust = r.hoverThrust() + 0.02;
  r.run(r.t + 1.0, 0.01, [&] { r.sendSetpoint(roll, pitch, thrust); });
  // Eq. 23's poles (radius 0.897 per 13.5 ms) leave e^(74 ln 0.897) = 3e-4 of the step after
  // 1 s; the quaternion is float (1e-7 rad). 1 mrad bounds both with room.
  EXPECT_NEAR(r.world.truth().roll_rad, roll, 1e-3);
  EXPECT_NEAR(r.world.truth().pitch_rad, pitch, 1e-3);
  // The thrust is applied as it is (no stick mixing in OFFBOARD), to float precision.
  EXPECT_NEAR(r.world.appliedSticks().thrust, thrust, 1e-6);
  EXPECT_EQ(r.ap.stats().setpoints_applied, 100u + 1u);
}

// The bridge's own core pieces (what MavlinkBridgeNodelet drives) against the simulated PX4:
// streams asked for and delivered, TIMESYNC converged on the offset between the two clocks,
// OFFBOARD asked for after the bridge's 1.1 s and granted, then the controller stops and the
// bridge's stale-stream hand-back asks for ALTCTL before PX4's own failsafe would act.
TEST(SimulatedMavlinkAutopilot, ClosedLoopWithTheBridgesCorePieces) {
  Rig r(5);
  const double local_offset = 1000.0;  // the onboard computer's clock: t + 1000 s
  mav::MavlinkLinkParams link;
  mav::StreamRequests streams(link);
  mav::TimeSync timesync;
  mav::Engagement engagement;
  std::optional<double> heading;
  r.parser.setFrameObserver([&](uint32_t id) { streams.onMessage(id, r.t); });
  r.parser.setHandler([&](const mav::Decoded& d) {
    r.got.push_back({r.t, d});
    using K = mav::Decoded::Kind;
    if (d.kind == K::kHeartbeat) engagement.onHeartbeat(d.heartbeat, r.t);
    if (d.kind == K::kAttitude) heading = d.attitude.heading_ned_rad;
    if (d.kind == K::kTimesync) timesync.onTimesync(d.timesync, r.t + local_offset);
    if (d.kind == K::kCommandAck && d.ack.command == mav::ids::kCmdDoSetMode) {
      engagement.onModeAck(d.ack.result, r.t);
    }
  });
  bool commanding = true;
  double mode_asked_t = -1.0, stream_start_t = -1.0, engaged_t = -1.0;
  int step = 0;
  auto bridge = [&] {
    ++step;
    if (step % 100 == 1) r.send(r.bridge.heartbeat());
    if (step % 10 == 1) r.send(r.bridge.timesync(timesync.request(r.t + local_offset)));
    if (engagement.lastHeartbeatS() >= 0.0) {
      for (const auto& s : streams.due(r.t)) {
        r.send(r.bridge.setMessageInterval(1, 1, s.message_id, s.rate_hz));
      }
    }
    if (commanding && r.t >= 2.0) {
      if (engagement.state() == mav::EngageState::kDisabled) engagement.enable(r.t);
      mav::AttitudeCommand c;
      c.thrust = r.hoverThrust();
      c.valid = true;
      mav::AttitudeTarget target;
      const bool ok =
          heading && mav::attitudeTargetFromCommand(c, *heading, mav::CommandLimits(), &target);
      if (engagement.onCommand(ok, r.t)) {
        if (stream_start_t < 0.0) stream_start_t = r.t;
        r.send(r.bridge.setAttitudeTarget(static_cast<uint32_t>(r.t * 1e3), 1, 1, target));
      }
    }
    if (auto m = engagement.poll(r.t)) {
      if (!m->hand_back && mode_asked_t < 0.0) mode_asked_t = r.t;
      r.send(r.bridge.doSetMode(1, 1, m->mode));
    }
    if (engaged_t < 0.0 && engagement.state() == mav::EngageState::kEngaged) engaged_t = r.t;
  };
  r.run(8.0, 0.01, bridge);
  ASSERT_GT(engaged_t, 0.0) << mav::engageStateName(engagement.state());
  EXPECT_TRUE(r.ap.offboard());
  // The bridge asked after its 1.1 s of set-points, PX4 granted it at once (no refusal), and
  // the HEARTBEAT (1 Hz) showed it within a second.
  EXPECT_GE(mode_asked_t - stream_start_t, engagement.params().px4_stream_before_mode_s - 1e-9);
  EXPECT_EQ(r.ap.stats().offboard_refused, 0u);
  EXPECT_LE(engaged_t - mode_asked_t, 1.0 + 0.02);
  // TIMESYNC: offset = autopilot - local = (t + 37) - (t + 1000), exact but for the 10 ms
  // step between request and reply, whose midpoint the estimate takes: within 5 ms.
  ASSERT_TRUE(timesync.synced());
  EXPECT_NEAR(timesync.offsetS(), r.ap.params().boot_offset_s - local_offset, 0.005);
  // The bridge's 100 Hz IMU and attitude, asked for at start.
  EXPECT_NEAR(r.ap.imuIntervalS(), 0.01, 1e-9);
  EXPECT_NEAR(r.ap.attitudeIntervalS(), 0.01, 1e-9);
  EXPECT_NEAR(r.count(mav::Decoded::Kind::kImu, 7.0), 100, 1);
  // The controller stops: the bridge's 0.1 s stale-stream rule hands back and asks for its
  // hand_back_mode (ALTCTL), which PX4 obeys before its own 1 s failsafe.
  commanding = false;
  r.run(9.0, 0.01, bridge);
  EXPECT_EQ(engagement.state(), mav::EngageState::kHandedBack);
  EXPECT_EQ(engagement.lastReason(), mav::HandBackReason::kStaleStream);
  EXPECT_EQ(r.ap.mainMode(), px4::kAltctl);
  EXPECT_EQ(r.ap.stats().mode_hand_backs, 1u);
  EXPECT_EQ(r.ap.stats().offboard_loss_failsafes, 0u);
  EXPECT_EQ(r.world.stats().hand_backs, 1u);
  EXPECT_EQ(r.ap.stats().rejected_bad_crc + r.ap.stats().rejected_unknown_id +
                r.ap.stats().rejected_bad_value,
            0u);
}
