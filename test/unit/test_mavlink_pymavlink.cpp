// The MAVLink codec against pymavlink, whose Python parser and encoder share no code with the C
// headers codec.cpp is built on (only the XML definitions): every frame the bridge's Encoder
// sends is decoded by pymavlink's parser (no CRC or length error, nothing lost, every field what
// was meant, byte-identical to pymavlink's own encoding of it), and frames pymavlink encodes with
// random fields arrive through the StreamParser as the values pymavlink's side expects after the
// parser's conversions. The pymavlink side is test/tools/mavlink_pymavlink_crosscheck.py, run
// with /usr/bin/python3 (scripts/install_deps installs pymavlink for it); without pymavlink these
// tests fail.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "pole_quad/mavlink/codec.h"

using namespace pole_quad::mavlink;

namespace {

const std::string kScript =
    std::string(POLE_QUAD_SOURCE_DIR) + "/test/tools/mavlink_pymavlink_crosscheck.py";

// A fresh directory for one test's files, removed with it.
struct TempDir {
  std::string path;
  TempDir() {
    char tmpl[] = "/tmp/test_mavlink_pymavlink_XXXXXX";
    const char* p = mkdtemp(tmpl);
    path = p ? p : "";
  }
  ~TempDir() {
    if (!path.empty()) std::filesystem::remove_all(path);
  }
};

struct PythonRun {
  int exit_code = -1;
  std::string output;
};

PythonRun runPymavlinkSide(const std::string& args, const std::string& dir) {
  const std::string log = dir + "/python.log";
  const std::string cmd = "/usr/bin/python3 " + kScript + " " + args + " >" + log + " 2>&1";
  const int status = std::system(cmd.c_str());
  PythonRun r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  r.output = ss.str();
  return r;
}

// The "pymavlink name count name count ..." summary line of check-sent.
std::map<std::string, long> summaryCounts(const std::string& output) {
  std::map<std::string, long> counts;
  std::istringstream lines(output);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.rfind("pymavlink ", 0) != 0) continue;
    std::istringstream fields(line.substr(10));
    std::string name;
    long n;
    while (fields >> name >> n) counts[name] = n;
  }
  return counts;
}

Bytes readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::string floatBits(float f) {
  uint32_t u;
  std::memcpy(&u, &f, sizeof(u));
  char buf[16];
  std::snprintf(buf, sizeof(buf), "%08" PRIx32, u);
  return buf;
}

// One expected-fields line of check-sent: NAME SEQ SYSID COMPID field=value ...
struct Line {
  std::string s;
  Line(const std::string& name, uint8_t seq, int sysid, int compid)
      : s(name + ' ' + std::to_string(seq) + ' ' + std::to_string(sysid) + ' ' +
          std::to_string(compid)) {}
  Line& raw(const char* field, const std::string& v) {
    s += std::string(" ") + field + "=" + v;
    return *this;
  }
  Line& i(const char* field, long long v) { return raw(field, std::to_string(v)); }
  Line& f(const char* field, std::initializer_list<float> v) {
    std::string bits = "f:";
    for (float x : v) bits += (bits.size() > 2 ? "," : "") + floatBits(x);
    return raw(field, bits);
  }
};

double hexDouble(const std::string& t) { return std::strtod(t.c_str(), nullptr); }

// check-sent on DIR/sent.bin and DIR/sent.txt: no error of any kind, perType frames of each type.
void expectPymavlinkAgrees(const std::string& dir, const std::vector<std::string>& types,
                           int per_type) {
  const PythonRun r = runPymavlinkSide("check-sent " + dir + "/sent.bin " + dir + "/sent.txt", dir);
  ASSERT_NE(r.exit_code, 3) << r.output;  // pymavlink missing
  EXPECT_EQ(r.exit_code, 0) << r.output;
  auto counts = summaryCounts(r.output);
  EXPECT_EQ(counts["frames"], static_cast<long>(types.size()) * per_type) << r.output;
  for (const char* c : {"crc_errors", "length_errors", "other_errors", "lost", "unknown",
                        "field_mismatches", "repack_mismatches"}) {
    ASSERT_EQ(counts.count(c), 1u) << c << "\n" << r.output;
    EXPECT_EQ(counts[c], 0) << c << "\n" << r.output;
  }
  for (const std::string& t : types) {
    EXPECT_NE(r.output.find("type " + t + " " + std::to_string(per_type) + "\n"), std::string::npos)
        << t << "\n"
        << r.output;
  }
}

}  // namespace

// 10,000 frames of each message the bridge sends (mavlink_bridge_nodelet.cpp: HEARTBEAT,
// SET_ATTITUDE_TARGET, COMMAND_LONG as DO_SET_MODE and as SET_MESSAGE_INTERVAL, TIMESYNC), in a
// random order from one Encoder as the bridge has, with random arguments.
TEST(MavlinkPymavlink, EveryFrameTheBridgeSendsDecodesInPymavlink) {
  TempDir dir;
  ASSERT_FALSE(dir.path.empty());
  const int kSys = 1, kComp = 191;  // the bridge's default ids (mavlink_params.h)
  Encoder enc(kSys, kComp);
  std::mt19937_64 rng(20261225);
  auto u32 = [&] { return static_cast<uint32_t>(rng()); };
  auto u8 = [&] { return static_cast<uint8_t>(rng()); };
  auto uniform = [&](double lo, double hi) {
    return std::uniform_real_distribution<>(lo, hi)(rng);
  };
  const int kPerType = 10000;
  std::vector<int> kinds;
  for (int k = 0; k < 5; ++k) kinds.insert(kinds.end(), kPerType, k);
  std::shuffle(kinds.begin(), kinds.end(), rng);

  std::ofstream frames(dir.path + "/sent.bin", std::ios::binary);
  std::ofstream expected(dir.path + "/sent.txt");
  for (int kind : kinds) {
    const uint8_t seq = enc.nextSequence();
    Bytes b;
    std::string line;
    if (kind == 0) {
      b = enc.heartbeat();
      // MAV_TYPE_ONBOARD_CONTROLLER 18, MAV_AUTOPILOT_INVALID 8, MAV_STATE_ACTIVE 4.
      line = Line("HEARTBEAT", seq, kSys, kComp)
                 .i("type", 18)
                 .i("autopilot", 8)
                 .i("system_status", 4)
                 .i("mavlink_version", 3)
                 .s;
    } else if (kind == 1) {
      AttitudeTarget t;
      do {
        t.ned_from_frd.coeffs() << uniform(-1, 1), uniform(-1, 1), uniform(-1, 1), uniform(-1, 1);
      } while (t.ned_from_frd.norm() < 0.1);
      t.body_yaw_rate_radps = uniform(-20.0, 20.0);
      t.thrust = uniform(0.0, 1.0);
      const uint32_t ms = u32();
      const uint8_t ts = u8(), tc = u8();
      b = enc.setAttitudeTarget(ms, ts, tc, t);
      // The encoder's conversion: the quaternion normalised, then each double to float.
      const Eigen::Quaterniond q = t.ned_from_frd.normalized();
      line = Line("SET_ATTITUDE_TARGET", seq, kSys, kComp)
                 .i("time_boot_ms", ms)
                 .i("target_system", ts)
                 .i("target_component", tc)
                 .i("type_mask", 3)  // BODY_ROLL_RATE_IGNORE 1 | BODY_PITCH_RATE_IGNORE 2
                 .f("q", {float(q.w()), float(q.x()), float(q.y()), float(q.z())})
                 .f("body_yaw_rate", {float(t.body_yaw_rate_radps)})
                 .f("thrust", {float(t.thrust)})
                 .s;
    } else if (kind == 2) {
      const uint8_t ts = u8(), tc = u8();
      const uint32_t mode = u32(), sub = u32();
      b = enc.doSetMode(ts, tc, mode, sub);
      // MAV_CMD_DO_SET_MODE 176: MAV_MODE_FLAG_CUSTOM_MODE_ENABLED (1), mode, sub mode as floats.
      line = Line("COMMAND_LONG:do_set_mode", seq, kSys, kComp)
                 .i("target_system", ts)
                 .i("target_component", tc)
                 .i("command", 176)
                 .f("param1", {1.0f})
                 .f("param2", {float(mode)})
                 .f("param3", {float(sub)})
                 .s;
    } else if (kind == 3) {
      const uint8_t ts = u8(), tc = u8();
      const uint32_t id = u32() & 0xffffff;  // MAVLink 2 ids have 24 bits
      const int sign = static_cast<int>(rng() % 3);
      const double rate =
          sign == 0 ? uniform(1e-3, 2000.0) : (sign == 1 ? 0.0 : uniform(-100, -1e-3));
      b = enc.setMessageInterval(ts, tc, id, rate);
      // MAV_CMD_SET_MESSAGE_INTERVAL 511: the id, the interval [us] (-1 stop, 0 default).
      const float interval = rate > 0 ? float(1e6 / rate) : (rate < 0 ? -1.0f : 0.0f);
      line = Line("COMMAND_LONG:set_message_interval", seq, kSys, kComp)
                 .i("target_system", ts)
                 .i("target_component", tc)
                 .i("command", 511)
                 .f("param1", {float(id)})
                 .f("param2", {interval})
                 .s;
    } else {
      Timesync t;
      t.tc1 = static_cast<int64_t>(rng());
      t.ts1 = static_cast<int64_t>(rng());
      b = enc.timesync(t);
      line = Line("TIMESYNC", seq, kSys, kComp).i("tc1", t.tc1).i("ts1", t.ts1).s;
    }
    frames.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
    expected << line << '\n';
  }
  frames.close();
  expected.close();
  expectPymavlinkAgrees(dir.path,
                        {"HEARTBEAT", "SET_ATTITUDE_TARGET", "COMMAND_LONG:do_set_mode",
                         "COMMAND_LONG:set_message_interval", "TIMESYNC"},
                        kPerType);
}

// The messages the Encoder writes for the simulated autopilot (sim::SimulatedMavlinkAutopilot,
// the SIL's PX4), so that what the bridge is tested against in the SIL is MAVLink as pymavlink
// reads it. Arguments random within what the encoder's integer fields hold.
TEST(MavlinkPymavlink, EveryFrameTheSimulatedAutopilotSendsDecodesInPymavlink) {
  TempDir dir;
  ASSERT_FALSE(dir.path.empty());
  const int kSys = 1, kComp = 1;
  Encoder enc(kSys, kComp);
  std::mt19937_64 rng(20261226);
  auto u32 = [&] { return static_cast<uint32_t>(rng()); };
  auto u8 = [&] { return static_cast<uint8_t>(rng()); };
  auto uniform = [&](double lo, double hi) {
    return std::uniform_real_distribution<>(lo, hi)(rng);
  };
  auto vec = [&](double r) {
    return Eigen::Vector3d(uniform(-r, r), uniform(-r, r), uniform(-r, r));
  };
  const int kPerType = 2000, kTypes = 9;
  std::vector<int> kinds;
  for (int k = 0; k < kTypes; ++k) kinds.insert(kinds.end(), kPerType, k);
  std::shuffle(kinds.begin(), kinds.end(), rng);
  auto f = [](double x) { return static_cast<float>(x); };
  std::ofstream frames(dir.path + "/sent.bin", std::ios::binary);
  std::ofstream expected(dir.path + "/sent.txt");
  for (int kind : kinds) {
    Line l("", enc.nextSequence(), kSys, kComp);
    Bytes b;
    const uint32_t ms = u32();
    if (kind == 0) {
      const uint8_t ap = u8(), base = u8();
      const uint32_t custom = u32();
      b = enc.autopilotHeartbeat(ap, base, custom);
      l = Line("HEARTBEAT", enc.nextSequence() - 1, kSys, kComp);
      l.i("type", 2).i("autopilot", ap).i("base_mode", base).i("custom_mode", custom);
      l.i("system_status", 4).i("mavlink_version", 3);  // MAV_TYPE_QUADROTOR, MAV_STATE_ACTIVE
    } else if (kind == 1) {
      const Eigen::Quaterniond q(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
      const Eigen::Vector3d w = vec(10);
      b = enc.attitudeQuaternion(ms, q, w);
      l = Line("ATTITUDE_QUATERNION", enc.nextSequence() - 1, kSys, kComp);
      l.i("time_boot_ms", ms).f("q1", {f(q.w())}).f("q2", {f(q.x())}).f("q3", {f(q.y())});
      l.f("q4", {f(q.z())}).f("rollspeed", {f(w.x())}).f("pitchspeed", {f(w.y())});
      l.f("yawspeed", {f(w.z())});
    } else if (kind == 2) {
      const Eigen::Vector3d e = vec(3.2), w = vec(10);
      b = enc.attitude(ms, e.x(), e.y(), e.z(), w);
      l = Line("ATTITUDE", enc.nextSequence() - 1, kSys, kComp);
      l.i("time_boot_ms", ms).f("roll", {f(e.x())}).f("pitch", {f(e.y())}).f("yaw", {f(e.z())});
      l.f("rollspeed", {f(w.x())}).f("pitchspeed", {f(w.y())}).f("yawspeed", {f(w.z())});
    } else if (kind == 3) {
      const uint64_t us = rng();
      const Eigen::Vector3d a = vec(100), w = vec(30);
      b = enc.highresImu(us, a, w);
      l = Line("HIGHRES_IMU", enc.nextSequence() - 1, kSys, kComp);
      l.raw("time_usec", std::to_string(us)).f("xacc", {f(a.x())}).f("yacc", {f(a.y())});
      l.f("zacc", {f(a.z())}).f("xgyro", {f(w.x())}).f("ygyro", {f(w.y())});
      l.f("zgyro", {f(w.z())}).i("fields_updated", 0x3f);
    } else if (kind == 4) {
      // +-300 m/s^2 and +-30 rad/s stay inside int16 as mg and mrad/s.
      const Eigen::Vector3d a = vec(300), w = vec(30);
      b = enc.scaledImu(ms, a, w);
      const double mg = 1000.0 / 9.80665;
      l = Line("SCALED_IMU", enc.nextSequence() - 1, kSys, kComp);
      l.i("time_boot_ms", ms).i("xacc", std::lround(a.x() * mg)).i("yacc", std::lround(a.y() * mg));
      l.i("zacc", std::lround(a.z() * mg)).i("xgyro", std::lround(w.x() * 1e3));
      l.i("ygyro", std::lround(w.y() * 1e3)).i("zgyro", std::lround(w.z() * 1e3));
    } else if (kind == 5) {
      const double r = uniform(0, 600), lo = uniform(0, 1), hi = uniform(1, 600);
      const double var = rng() % 4 == 0 ? -1.0 : uniform(0, 0.03);
      const uint8_t orient = u8(), id = u8();
      b = enc.distanceSensor(ms, r, lo, hi, orient, var, id);
      l = Line("DISTANCE_SENSOR", enc.nextSequence() - 1, kSys, kComp);
      l.i("time_boot_ms", ms).i("current_distance", std::lround(r * 100));
      l.i("min_distance", std::lround(lo * 100)).i("max_distance", std::lround(hi * 100));
      l.i("type", 1).i("id", id).i("orientation", orient);  // MAV_DISTANCE_SENSOR_ULTRASOUND
      l.i("covariance", var < 0 ? 255 : std::min(254L, std::lround(var * 1e4)));
    } else if (kind == 6) {
      std::vector<double> cells(rng() % 11);
      for (double& c : cells) c = uniform(0, 6);
      const double amps = rng() % 4 == 0 ? -1.0 : uniform(0, 300);
      const int remaining = static_cast<int>(rng() % 102) - 1;
      b = enc.batteryStatus(cells, amps, remaining);
      std::ostringstream mv;
      for (std::size_t i = 0; i < 10; ++i)
        mv << (i ? "," : "") << (i < cells.size() ? std::lround(cells[i] * 1000) : 65535);
      l = Line("BATTERY_STATUS", enc.nextSequence() - 1, kSys, kComp);
      l.raw("voltages", mv.str());
      l.i("current_battery", amps < 0 ? -1 : std::lround(amps * 100));
      l.i("battery_remaining", remaining).i("temperature", 32767);  // INT16_MAX: unknown
      l.i("current_consumed", -1).i("energy_consumed", -1);
    } else if (kind == 7) {
      const double v = uniform(0, 65), amps = rng() % 4 == 0 ? -1.0 : uniform(0, 300);
      const int remaining = static_cast<int>(rng() % 102) - 1;
      b = enc.sysStatus(v, amps, remaining);
      l = Line("SYS_STATUS", enc.nextSequence() - 1, kSys, kComp);
      l.i("voltage_battery", std::lround(v * 1000));
      l.i("current_battery", amps < 0 ? -1 : std::lround(amps * 100));
      l.i("battery_remaining", remaining);
    } else {
      const uint16_t cmd = static_cast<uint16_t>(rng());
      const uint8_t result = u8();
      b = enc.commandAck(cmd, result);
      l = Line("COMMAND_ACK", enc.nextSequence() - 1, kSys, kComp);
      l.i("command", cmd).i("result", result);
    }
    frames.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
    expected << l.s << '\n';
  }
  frames.close();
  expected.close();
  expectPymavlinkAgrees(
      dir.path,
      {"HEARTBEAT", "ATTITUDE_QUATERNION", "ATTITUDE", "HIGHRES_IMU", "SCALED_IMU",
       "DISTANCE_SENSOR", "BATTERY_STATUS", "SYS_STATUS", "COMMAND_ACK"},
      kPerType);
}

// Frames of every message the StreamParser reads, encoded by pymavlink with random fields, fed in
// random chunks: each delivered as the value the Python side computed on its own (REP-103 / SI).
TEST(MavlinkPymavlink, PymavlinkFramesOfEveryReadMessageDecodeToTheSameValues) {
  TempDir dir;
  ASSERT_FALSE(dir.path.empty());
  const int kPerType = 2000;
  const PythonRun r = runPymavlinkSide("encode-read 1 " + std::to_string(kPerType) + " " +
                                           dir.path + "/read.bin " + dir.path + "/read.txt",
                                       dir.path);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Bytes bytes = readFile(dir.path + "/read.bin");
  std::vector<std::vector<std::string>> lines;
  {
    std::ifstream in(dir.path + "/read.txt");
    std::string line;
    while (std::getline(in, line)) {
      std::istringstream ss(line);
      std::vector<std::string> tok;
      std::string t;
      while (ss >> t) tok.push_back(t);
      lines.push_back(tok);
    }
  }
  ASSERT_EQ(lines.size(), 10u * kPerType);

  StreamParser parser;
  std::vector<Decoded> got;
  parser.setHandler([&](const Decoded& d) { got.push_back(d); });
  std::mt19937 rng(5);
  for (std::size_t i = 0; i < bytes.size();) {
    const std::size_t n = std::min<std::size_t>(1 + rng() % 300, bytes.size() - i);
    parser.feed(bytes.data() + i, n);
    i += n;
  }
  const ParserStats& st = parser.stats();
  EXPECT_EQ(st.bytes, bytes.size());
  EXPECT_EQ(st.frames, lines.size());
  for (int k = 0; k < kRejectionCount; ++k)
    EXPECT_EQ(st.rejected[k], 0u) << rejectionName(static_cast<Rejection>(k));
  EXPECT_EQ(st.not_used, 0u);
  EXPECT_EQ(st.other_source, 0u);
  EXPECT_EQ(st.frames_lost, 0u);
  ASSERT_EQ(got.size(), lines.size());

  // Quaternion components: a few products and sums of unit-sized terms, in another order than
  // Eigen's (up to ~20 roundings of 1.1e-16 each), x4 margin. Heading: its atan2 arguments differ
  // as little, divided by their length cos(pitch): above 0.07 for ATTITUDE (pitch within 1.5 rad),
  // below 1e-5 for a random quaternion with a probability of 5e-11, so 1e-9 rad has a margin.
  const double kQuatTol = 1e-14, kHeadingTol = 1e-9;
  int frames_after_failure = 0;
  for (std::size_t i = 0; i < got.size() && frames_after_failure < 10; ++i) {
    const Decoded& d = got[i];
    const std::vector<std::string>& e = lines[i];
    const std::string& kind = e[0];
    SCOPED_TRACE("frame " + std::to_string(i) + ": " + kind);
    EXPECT_EQ(d.system_id, 1);
    EXPECT_EQ(d.component_id, 1);
    if (kind == "heartbeat") {
      ASSERT_EQ(d.kind, Decoded::Kind::kHeartbeat);
      EXPECT_EQ(d.heartbeat.type, std::stoul(e[1]));
      EXPECT_EQ(d.heartbeat.autopilot, std::stoul(e[2]));
      EXPECT_EQ(d.heartbeat.base_mode, std::stoul(e[3]));
      EXPECT_EQ(d.heartbeat.custom_mode, std::stoul(e[4]));
      EXPECT_EQ(d.heartbeat.system_status, std::stoul(e[5]));
      EXPECT_EQ(d.heartbeat.armed, e[6] == "1");
    } else if (kind == "attitude") {
      ASSERT_EQ(d.kind, Decoded::Kind::kAttitude);
      EXPECT_EQ(d.message_id, std::stoul(e[1]));
      EXPECT_EQ(d.attitude.autopilot_time_s, hexDouble(e[2]));
      const Eigen::Quaterniond& q = d.attitude.enu_from_flu;
      EXPECT_NEAR(q.w(), hexDouble(e[3]), kQuatTol);
      EXPECT_NEAR(q.x(), hexDouble(e[4]), kQuatTol);
      EXPECT_NEAR(q.y(), hexDouble(e[5]), kQuatTol);
      EXPECT_NEAR(q.z(), hexDouble(e[6]), kQuatTol);
      for (int k = 0; k < 3; ++k) EXPECT_EQ(d.attitude.rate_flu_radps[k], hexDouble(e[7 + k]));
      EXPECT_NEAR(d.attitude.heading_ned_rad, hexDouble(e[10]), kHeadingTol);
    } else if (kind == "imu") {
      ASSERT_EQ(d.kind, Decoded::Kind::kImu);
      EXPECT_EQ(d.message_id, std::stoul(e[1]));
      EXPECT_EQ(d.imu.autopilot_time_s, hexDouble(e[2]));
      for (int k = 0; k < 3; ++k) {
        EXPECT_EQ(d.imu.accel_flu_mps2[k], hexDouble(e[3 + k])) << k;
        EXPECT_EQ(d.imu.gyro_flu_radps[k], hexDouble(e[6 + k])) << k;
      }
      EXPECT_EQ(d.imu.from_highres, e[9] == "1");
    } else if (kind == "range") {
      ASSERT_EQ(d.kind, Decoded::Kind::kRange);
      EXPECT_EQ(d.range.autopilot_time_s, hexDouble(e[1]));
      EXPECT_EQ(d.range.range_m, hexDouble(e[2]));
      EXPECT_EQ(d.range.min_m, hexDouble(e[3]));
      EXPECT_EQ(d.range.max_m, hexDouble(e[4]));
      EXPECT_EQ(d.range.variance_m2, hexDouble(e[5]));
      EXPECT_EQ(d.range.sensor_id, std::stoul(e[6]));
      EXPECT_EQ(d.range.orientation, std::stoul(e[7]));
    } else if (kind == "battery") {
      ASSERT_EQ(d.kind, Decoded::Kind::kBattery);
      EXPECT_EQ(d.message_id, std::stoul(e[1]));
      EXPECT_EQ(d.battery.voltage_v, hexDouble(e[2]));
      EXPECT_EQ(d.battery.current_a, hexDouble(e[3]));
      EXPECT_EQ(d.battery.remaining, hexDouble(e[4]));
      EXPECT_EQ(d.battery.from_sys_status, e[5] == "1");
    } else if (kind == "timesync") {
      ASSERT_EQ(d.kind, Decoded::Kind::kTimesync);
      EXPECT_EQ(d.timesync.tc1, std::stoll(e[1]));
      EXPECT_EQ(d.timesync.ts1, std::stoll(e[2]));
    } else if (kind == "ack") {
      ASSERT_EQ(d.kind, Decoded::Kind::kCommandAck);
      EXPECT_EQ(d.ack.command, std::stoul(e[1]));
      EXPECT_EQ(d.ack.result, std::stoul(e[2]));
    } else {
      ADD_FAILURE() << "unknown line " << kind;
    }
    if (HasFailure()) ++frames_after_failure;  // stop soon rather than print thousands
  }
}

// pymavlink frames with one deliberate fault each: counted by reason, the good frames around them
// still delivered (test/tools/mavlink_pymavlink_crosscheck.py encode-corrupt says which).
TEST(MavlinkPymavlink, CorruptedPymavlinkFramesAreCountedByReason) {
  TempDir dir;
  ASSERT_FALSE(dir.path.empty());
  const PythonRun r = runPymavlinkSide("encode-corrupt " + dir.path, dir.path);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream in(dir.path + "/cases.txt");
  std::string name;
  uint64_t delivered, bad_crc, unknown_id, out_of_sequence, mavlink1;
  int cases = 0;
  while (in >> name >> delivered >> bad_crc >> unknown_id >> out_of_sequence >> mavlink1) {
    SCOPED_TRACE(name);
    ++cases;
    StreamParser parser;
    uint64_t n = 0;
    parser.setHandler([&](const Decoded&) { ++n; });
    const Bytes b = readFile(dir.path + "/" + name + ".bin");
    ASSERT_FALSE(b.empty());
    parser.feed(b);
    const ParserStats& st = parser.stats();
    EXPECT_EQ(n, delivered);
    EXPECT_EQ(st.count(Rejection::kBadCrc), bad_crc);
    EXPECT_EQ(st.count(Rejection::kUnknownId), unknown_id);
    EXPECT_EQ(st.count(Rejection::kOutOfSequence), out_of_sequence);
    EXPECT_EQ(st.count(Rejection::kBadValue), 0u);
    EXPECT_EQ(st.mavlink1, mavlink1);
    EXPECT_EQ(st.bytes, b.size());
  }
  EXPECT_EQ(cases, 7);
}
