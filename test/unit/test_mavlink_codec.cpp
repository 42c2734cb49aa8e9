// The MAVLink codec against the generated library: what the bridge sends decodes to the fields
// it meant, what an autopilot sends arrives in REP-103, and every rejected frame is counted by
// its reason (a corrupted byte, an id of no dialect, a repeated sequence number).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>
#include <vector>

#include <mavlink_c/ardupilotmega/mavlink.h>

#include "pole_quad/mavlink/codec.h"

using namespace pole_quad::mavlink;

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Collector {
  std::vector<Decoded> got;
  explicit Collector(StreamParser* p) {
    p->setHandler([this](const Decoded& d) { got.push_back(d); });
  }
};

// Frames the bridge sent, decoded by the generated library's own parser (an independent reader).
std::vector<mavlink_message_t> decodeAll(const Bytes& bytes) {
  std::vector<mavlink_message_t> out;
  mavlink_message_t rx, msg;
  mavlink_status_t st, ost;
  std::memset(&rx, 0, sizeof(rx));
  std::memset(&st, 0, sizeof(st));
  for (uint8_t b : bytes) {
    if (mavlink_frame_char_buffer(&rx, &st, b, &msg, &ost) == MAVLINK_FRAMING_OK)
      out.push_back(msg);
  }
  return out;
}

Eigen::Quaterniond nedFromFrd(double roll, double pitch, double yaw) {
  return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
}

}  // namespace

TEST(MavlinkCodec, SetAttitudeTargetDecodesToTheFieldsSent) {
  Encoder enc(1, 191);
  AttitudeTarget t;
  t.ned_from_frd = nedFromFrd(0.1, -0.05, kPi / 2);
  t.body_yaw_rate_radps = 0.25;
  t.thrust = 0.61;
  const Bytes b = enc.setAttitudeTarget(1234, 1, 1, t);
  EXPECT_EQ(b[0], 0xFD);  // MAVLink 2
  const auto msgs = decodeAll(b);
  ASSERT_EQ(msgs.size(), 1u);
  EXPECT_EQ(msgs[0].msgid, static_cast<uint32_t>(MAVLINK_MSG_ID_SET_ATTITUDE_TARGET));
  EXPECT_EQ(msgs[0].sysid, 1);
  EXPECT_EQ(msgs[0].compid, 191);
  mavlink_set_attitude_target_t m;
  mavlink_msg_set_attitude_target_decode(&msgs[0], &m);
  EXPECT_EQ(m.time_boot_ms, 1234u);
  EXPECT_EQ(m.type_mask, 3);  // roll and pitch rates ignored; attitude, yaw rate, thrust used
  EXPECT_NEAR(m.q[0], t.ned_from_frd.w(), 1e-6);
  EXPECT_NEAR(m.q[1], t.ned_from_frd.x(), 1e-6);
  EXPECT_NEAR(m.q[2], t.ned_from_frd.y(), 1e-6);
  EXPECT_NEAR(m.q[3], t.ned_from_frd.z(), 1e-6);
  EXPECT_FLOAT_EQ(m.body_yaw_rate, 0.25f);
  EXPECT_FLOAT_EQ(m.thrust, 0.61f);
}

TEST(MavlinkCodec, SequenceNumbersIncreasePerEncoderAndWrap) {
  Encoder enc(1, 191);
  enc.setNextSequence(254);
  Bytes all;
  for (int i = 0; i < 3; ++i) {
    const Bytes b = enc.heartbeat();
    all.insert(all.end(), b.begin(), b.end());
  }
  const auto msgs = decodeAll(all);
  ASSERT_EQ(msgs.size(), 3u);
  EXPECT_EQ(msgs[0].seq, 254);
  EXPECT_EQ(msgs[1].seq, 255);
  EXPECT_EQ(msgs[2].seq, 0);
  mavlink_heartbeat_t hb;
  mavlink_msg_heartbeat_decode(&msgs[0], &hb);
  EXPECT_EQ(hb.type, MAV_TYPE_ONBOARD_CONTROLLER);
  EXPECT_EQ(hb.autopilot, MAV_AUTOPILOT_INVALID);
}

TEST(MavlinkCodec, CommandsCarryTheirParameters) {
  Encoder enc(1, 191);
  Bytes b = enc.setMessageInterval(1, 1, MAVLINK_MSG_ID_ATTITUDE_QUATERNION, 100.0);
  const Bytes m2 = enc.doSetMode(1, 1, 6);
  b.insert(b.end(), m2.begin(), m2.end());
  const auto msgs = decodeAll(b);
  ASSERT_EQ(msgs.size(), 2u);
  mavlink_command_long_t c;
  mavlink_msg_command_long_decode(&msgs[0], &c);
  EXPECT_EQ(c.command, MAV_CMD_SET_MESSAGE_INTERVAL);
  EXPECT_FLOAT_EQ(c.param1, 31.0f);
  EXPECT_FLOAT_EQ(c.param2, 10000.0f);  // us
  EXPECT_EQ(c.target_system, 1);
  mavlink_msg_command_long_decode(&msgs[1], &c);
  EXPECT_EQ(c.command, MAV_CMD_DO_SET_MODE);
  EXPECT_FLOAT_EQ(c.param1, 1.0f);  // MAV_MODE_FLAG_CUSTOM_MODE_ENABLED
  EXPECT_FLOAT_EQ(c.param2, 6.0f);  // PX4 OFFBOARD
}

TEST(MavlinkCodec, AttitudeArrivesInRep103) {
  Encoder ap(1, 1);
  StreamParser parser;
  Collector c(&parser);
  // Level, facing north (NED heading 0): in ENU the FLU body's x points along +y, yaw +90 deg.
  parser.feed(ap.attitudeQuaternion(5000, nedFromFrd(0, 0, 0), Eigen::Vector3d(0.1, 0.2, 0.3)));
  // Facing east (heading 90 deg) with 0.1 rad roll (right side down): ENU yaw 0, and the FLU
  // roll is the same rotation about x, so it reads +0.1 rad there too.
  parser.feed(ap.attitude(6000, 0.1, 0.0, kPi / 2, Eigen::Vector3d::Zero()));
  ASSERT_EQ(c.got.size(), 2u);
  const AttitudeSample& a = c.got[0].attitude;
  EXPECT_EQ(c.got[0].kind, Decoded::Kind::kAttitude);
  EXPECT_DOUBLE_EQ(a.autopilot_time_s, 5.0);
  const Eigen::Matrix3d r = a.enu_from_flu.toRotationMatrix();
  EXPECT_NEAR(r(0, 0), 0.0, 1e-6);
  EXPECT_NEAR(r(1, 0), 1.0, 1e-6);  // body x along ENU y (north)
  EXPECT_NEAR(r(2, 2), 1.0, 1e-6);  // z up
  EXPECT_NEAR(a.heading_ned_rad, 0.0, 1e-6);
  EXPECT_NEAR(a.rate_flu_radps.x(), 0.1, 1e-6);
  EXPECT_NEAR(a.rate_flu_radps.y(), -0.2, 1e-6);
  EXPECT_NEAR(a.rate_flu_radps.z(), -0.3, 1e-6);
  const AttitudeSample& e = c.got[1].attitude;
  EXPECT_NEAR(e.heading_ned_rad, kPi / 2, 1e-6);
  const Eigen::Quaterniond expect(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()));
  EXPECT_NEAR(e.enu_from_flu.angularDistance(expect), 0.0, 1e-6);
}

TEST(MavlinkCodec, ImuRangeAndBatteryArriveInSiUnits) {
  Encoder ap(1, 1);
  StreamParser parser;
  Collector c(&parser);
  parser.feed(
      ap.highresImu(123456789, Eigen::Vector3d(0.5, 0.0, -9.81), Eigen::Vector3d(0.1, 0.2, 0.3)));
  parser.feed(ap.scaledImu(2000, Eigen::Vector3d(0, 0, -9.80665), Eigen::Vector3d(0, 0, 0.5)));
  parser.feed(ap.distanceSensor(3000, 1.37, 0.2, 4.0, ids::kSensorRotationDown, 0.0004));
  parser.feed(ap.distanceSensor(3000, 2.0, 0.2, 4.0, 0));  // forward-facing: not the altitude's
  parser.feed(ap.batteryStatus({4.1, 4.0, 3.9}, 12.5, 80));
  parser.feed(ap.sysStatus(11.9, -1.0, -1));
  ASSERT_EQ(c.got.size(), 5u);
  const ImuSample& h = c.got[0].imu;
  EXPECT_DOUBLE_EQ(h.autopilot_time_s, 123.456789);
  EXPECT_NEAR(h.accel_flu_mps2.z(), 9.81, 1e-5);  // REP-145: +g up at rest
  EXPECT_NEAR(h.accel_flu_mps2.x(), 0.5, 1e-6);
  EXPECT_NEAR(h.gyro_flu_radps.y(), -0.2, 1e-6);
  EXPECT_TRUE(h.from_highres);
  const ImuSample& s = c.got[1].imu;
  EXPECT_NEAR(s.accel_flu_mps2.z(), 9.80665, 1e-3);  // 1000 mG
  EXPECT_NEAR(s.gyro_flu_radps.z(), -0.5, 1e-9);
  EXPECT_FALSE(s.from_highres);
  const RangeSample& r = c.got[2].range;
  EXPECT_NEAR(r.range_m, 1.37, 1e-9);
  EXPECT_NEAR(r.max_m, 4.0, 1e-9);
  EXPECT_NEAR(r.variance_m2, 0.0004, 1e-9);
  EXPECT_EQ(parser.stats().not_used, 1u);
  EXPECT_NEAR(c.got[3].battery.voltage_v, 12.0, 1e-9);
  EXPECT_NEAR(c.got[3].battery.current_a, 12.5, 1e-9);
  EXPECT_NEAR(c.got[3].battery.remaining, 0.8, 1e-9);
  EXPECT_NEAR(c.got[4].battery.voltage_v, 11.9, 1e-9);
  EXPECT_DOUBLE_EQ(c.got[4].battery.current_a, -1.0);
  EXPECT_TRUE(c.got[4].battery.from_sys_status);
}

TEST(MavlinkCodec, ACorruptedByteIsCountedAndTheNextFrameStillArrives) {
  Encoder ap(1, 1);
  StreamParser parser;
  Collector c(&parser);
  Bytes bad = ap.autopilotHeartbeat(ids::kAutopilotPx4, 0x81, 6u << 16);
  bad[12] ^= 0x40;  // a payload byte
  parser.feed(bad);
  parser.feed(ap.autopilotHeartbeat(ids::kAutopilotPx4, 0x81, 6u << 16));
  EXPECT_EQ(parser.stats().count(Rejection::kBadCrc), 1u);
  EXPECT_EQ(parser.stats().frames, 1u);
  ASSERT_EQ(c.got.size(), 1u);
  EXPECT_TRUE(c.got[0].heartbeat.armed);
  EXPECT_EQ(c.got[0].heartbeat.custom_mode, 6u << 16);
  EXPECT_EQ(c.got[0].heartbeat.autopilot, ids::kAutopilotPx4);
}

// The generated parser reports a frame flagged as signed whose CRC is wrong twice (at its CRC and
// after its signature); it is one rejected frame.
TEST(MavlinkCodec, ACorruptedFrameFlaggedAsSignedIsCountedOnce) {
  Encoder ap(1, 1);
  StreamParser parser;
  Collector c(&parser);
  Bytes bad = ap.autopilotHeartbeat(ids::kAutopilotPx4, 0x81, 6u << 16);
  bad[2] |= MAVLINK_IFLAG_SIGNED;         // incompat_flags: the CRC no longer matches
  bad.insert(bad.end(), 13, uint8_t{0});  // the signature block the flag announces
  parser.feed(bad);
  parser.feed(ap.autopilotHeartbeat(ids::kAutopilotPx4, 0x81, 6u << 16));
  EXPECT_EQ(parser.stats().count(Rejection::kBadCrc), 1u);
  EXPECT_EQ(parser.stats().totalRejected(), 1u);
  EXPECT_EQ(c.got.size(), 1u);
}

TEST(MavlinkCodec, AnIdOfNoDialectIsCountedAsUnknown) {
  Encoder ap(1, 1);
  StreamParser parser;
  Collector c(&parser);
  Bytes b = ap.autopilotHeartbeat(ids::kAutopilotPx4, 0, 0);
  // MAVLink 2 header: STX len incompat compat seq sys comp msgid(3, little-endian).
  b[7] = 0x33;
  b[8] = 0x22;
  b[9] = 0x11;
  ASSERT_EQ(mavlink_get_msg_entry(0x112233), nullptr);
  parser.feed(b);
  EXPECT_EQ(parser.stats().count(Rejection::kUnknownId), 1u);
  EXPECT_EQ(parser.stats().count(Rejection::kBadCrc), 0u);
  EXPECT_TRUE(c.got.empty());
}

TEST(MavlinkCodec, SequenceGapsAreCountedAndRepeatsDropped) {
  Encoder ap(1, 1);
  StreamParser parser;
  Collector c(&parser);
  std::vector<Bytes> f;
  for (int i = 0; i < 6; ++i) f.push_back(ap.autopilotHeartbeat(ids::kAutopilotPx4, 0, i));
  parser.feed(f[0]);
  parser.feed(f[1]);
  parser.feed(f[4]);  // 2 and 3 lost
  parser.feed(f[4]);  // repeated
  parser.feed(f[2]);  // late
  parser.feed(f[5]);
  EXPECT_EQ(parser.stats().sequence_gaps, 1u);
  EXPECT_EQ(parser.stats().frames_lost, 2u);
  EXPECT_EQ(parser.stats().count(Rejection::kOutOfSequence), 2u);
  ASSERT_EQ(c.got.size(), 4u);
  EXPECT_EQ(c.got[2].heartbeat.custom_mode, 4u);
  EXPECT_EQ(c.got[3].heartbeat.custom_mode, 5u);
}

TEST(MavlinkCodec, ARestartedSequenceIsFollowedAfterThreeFrames) {
  Encoder ap(1, 1);
  StreamParser parser;
  Collector c(&parser);
  ap.setNextSequence(100);
  parser.feed(ap.autopilotHeartbeat(ids::kAutopilotPx4, 0, 0));
  ap.setNextSequence(95);  // within the late window: looks late, but keeps coming
  for (int i = 0; i < 5; ++i) parser.feed(ap.autopilotHeartbeat(ids::kAutopilotPx4, 0, 0));
  EXPECT_EQ(parser.stats().count(Rejection::kOutOfSequence), 2u);
  EXPECT_EQ(c.got.size(), 4u);
}

TEST(MavlinkCodec, OtherSourcesAndBadValuesAreNotDelivered) {
  Encoder gcs(255, 190);
  Encoder ap(1, 1);
  StreamParser parser;
  Collector c(&parser);
  parser.feed(gcs.autopilotHeartbeat(ids::kAutopilotPx4, 0, 0));
  parser.feed(
      ap.attitudeQuaternion(1, Eigen::Quaterniond(std::nan(""), 0, 0, 0), Eigen::Vector3d::Zero()));
  parser.feed(ap.attitudeQuaternion(1, Eigen::Quaterniond(2, 0, 0, 0), Eigen::Vector3d::Zero()));
  EXPECT_EQ(parser.stats().other_source, 1u);
  EXPECT_EQ(parser.stats().count(Rejection::kBadValue), 2u);
  EXPECT_TRUE(c.got.empty());
}

TEST(MavlinkCodec, ByteByByteFeedingGivesTheSameMessages) {
  Encoder ap(1, 1);
  Bytes all;
  for (int i = 0; i < 20; ++i) {
    const Bytes b = ap.highresImu(1000 * i, Eigen::Vector3d(0, 0, -9.81), Eigen::Vector3d::Zero());
    all.insert(all.end(), b.begin(), b.end());
    all.push_back(0x55);  // noise between frames
  }
  StreamParser parser;
  Collector c(&parser);
  for (uint8_t byte : all) parser.feed(&byte, 1);
  EXPECT_EQ(c.got.size(), 20u);
  EXPECT_EQ(parser.stats().totalRejected(), 0u);
  EXPECT_DOUBLE_EQ(c.got[19].imu.autopilot_time_s, 0.019);
}

TEST(MavlinkCodec, TimesyncRoundTrips) {
  Encoder enc(1, 191);
  Encoder ap(1, 1);
  StreamParser parser;
  Collector c(&parser);
  Timesync t;
  t.tc1 = 1234567890123LL;
  t.ts1 = -42;
  parser.feed(ap.timesync(t));
  ASSERT_EQ(c.got.size(), 1u);
  EXPECT_EQ(c.got[0].timesync.tc1, 1234567890123LL);
  EXPECT_EQ(c.got[0].timesync.ts1, -42);
  const auto msgs = decodeAll(enc.timesync(t));
  ASSERT_EQ(msgs.size(), 1u);
  EXPECT_EQ(mavlink_msg_timesync_get_tc1(&msgs[0]), 1234567890123LL);
}

TEST(MavlinkCodec, CorruptedAndChunkedStreamsNeverDeliverAFrameThatWasNotSent) {
  // 2000 HEARTBEATs numbered by custom_mode, one bit flipped in every 50th, fed in random
  // chunks: only intact frames are delivered, each at most once, and a corruption costs at most
  // its own frame and those its damaged length byte swallows (255 bytes: 12 frames of 21).
  std::mt19937 rng(7);
  Encoder ap(1, 1);
  Bytes all;
  std::set<uint32_t> intact;
  int corrupted = 0;
  for (uint32_t i = 0; i < 2000; ++i) {
    Bytes b = ap.autopilotHeartbeat(ids::kAutopilotPx4, 0x81, i);
    if (i % 50 == 3) {
      b[std::uniform_int_distribution<std::size_t>(0, b.size() - 1)(rng)] ^=
          static_cast<uint8_t>(1u << std::uniform_int_distribution<int>(0, 7)(rng));
      ++corrupted;
    } else {
      intact.insert(i);
    }
    all.insert(all.end(), b.begin(), b.end());
  }
  StreamParser parser;
  Collector c(&parser);
  for (std::size_t pos = 0; pos < all.size();) {
    const std::size_t n =
        std::min(all.size() - pos, std::uniform_int_distribution<std::size_t>(1, 300)(rng));
    parser.feed(all.data() + pos, n);
    pos += n;
  }
  std::set<uint32_t> got;
  for (const Decoded& d : c.got) {
    EXPECT_EQ(intact.count(d.heartbeat.custom_mode), 1u) << d.heartbeat.custom_mode;
    EXPECT_TRUE(got.insert(d.heartbeat.custom_mode).second) << "twice: " << d.heartbeat.custom_mode;
  }
  EXPECT_GE(static_cast<int>(got.size()), static_cast<int>(intact.size()) - 12 * corrupted);
  EXPECT_GE(parser.stats().count(Rejection::kBadCrc) + parser.stats().count(Rejection::kUnknownId),
            static_cast<uint64_t>(corrupted) / 2);
  std::printf(
      "%zu of %zu intact frames delivered, %d corrupted; bad_crc %llu, unknown_id %llu, "
      "out_of_sequence %llu, gaps %llu\n",
      got.size(), intact.size(), corrupted,
      static_cast<unsigned long long>(parser.stats().count(Rejection::kBadCrc)),
      static_cast<unsigned long long>(parser.stats().count(Rejection::kUnknownId)),
      static_cast<unsigned long long>(parser.stats().count(Rejection::kOutOfSequence)),
      static_cast<unsigned long long>(parser.stats().sequence_gaps));
}

TEST(MavlinkCodec, RandomBytesAreSurvivedAndRarelyFramed) {
  std::mt19937 rng(11);
  Bytes noise(1 << 20);
  for (uint8_t& b : noise) b = static_cast<uint8_t>(rng());
  StreamParser parser;
  Collector c(&parser);
  parser.feed(noise);
  EXPECT_EQ(parser.stats().bytes, noise.size());
  // A random frame passes the 16-bit CRC about once in 65536 candidates.
  EXPECT_LE(parser.stats().frames, 2u);
  std::printf("1 MiB of noise: %llu frames, %llu bad_crc, %llu unknown_id\n",
              static_cast<unsigned long long>(parser.stats().frames),
              static_cast<unsigned long long>(parser.stats().count(Rejection::kBadCrc)),
              static_cast<unsigned long long>(parser.stats().count(Rejection::kUnknownId)));
}
