// The simulated FlightCtrl's software-in-the-loop hooks: a sample source replaces what the D
// frames report (the FC's own model unused), ExternControl still reaches the command handler,
// and the byte-corruption fault alters the requested fraction of the wire's bytes,
// which the bridge's decoder counts as bad frames instead of delivering them.
#include <gtest/gtest.h>

#include "pole_quad/mikrokopter/flight_ctrl_sample.h"
#include "pole_quad/mikrokopter/frame_codec.h"
#include "pole_quad/mikrokopter/stream_decoder.h"
#include "pole_quad/sim/simulated_flight_ctrl.h"

using namespace pole_quad::mikrokopter;
using pole_quad::sim::SimulatedFlightCtrl;

namespace {
struct Wire {
  SimulatedFlightCtrl fc;
  StreamDecoder rx;
  std::vector<Frame> frames;
  std::string buf;
  std::size_t bytes = 0;
  double t = 0.0;
  Wire() {
    rx.setFrameHandler([this](const Frame& f, std::size_t) { frames.push_back(f); });
    fc.step(0.0, buf);
    fc.receive(encodeFrame(1, 'd', {1}), 0.0);
  }
  void runUntil(double t_end) {
    while (t < t_end - 1e-12) {
      t += 0.001;
      buf.clear();
      fc.step(t, buf);
      bytes += buf.size();
      rx.feed(buf);
    }
  }
  int debugFrames() const {
    int n = 0;
    for (const auto& f : frames) n += f.command == 'D';
    return n;
  }
};
}  // namespace

TEST(SilFlightCtrl, SampleSourceSuppliesTheDebugFrames) {
  Wire w;
  int calls = 0;
  double last_t = -1.0;
  w.fc.setSampleSource([&](double t) {
    ++calls;
    EXPECT_GE(t, last_t);
    last_t = t;
    FlightCtrlSample s;
    s.roll_rad = 0.1;
    s.pitch_rad = -0.2;
    s.acc_z_mps2 = -9.80665;
    s.altitude_m = 1.23;
    s.voltage_v = 11.5;
    return s;
  });
  // Even with an ExternControl that would tilt the FC's own model, the frames carry the source.
  ExternControl e;
  e.nick = 20;
  e.config = 1;
  ExternControl seen;
  w.fc.setCommandHandler([&](const ExternControl& c, double) { seen = c; });
  w.fc.receive(encodeFrame(1, 'b', e.pack()), 0.0);
  EXPECT_EQ(seen.nick, 20);
  w.runUntil(1.0);
  ASSERT_GT(w.debugFrames(), 55);
  EXPECT_EQ(calls, w.debugFrames());
  DebugOut d;
  ASSERT_TRUE(DebugOut::unpack(w.frames.back().payload, d));
  const FlightCtrlSample s = sampleFromDebug(d, AnalogMap());
  EXPECT_NEAR(s.roll_rad, 0.1, 0.001);
  EXPECT_NEAR(s.pitch_rad, -0.2, 0.001);
  EXPECT_NEAR(s.acc_z_mps2, -9.80665, 0.16);  // 64 counts per g
  EXPECT_NEAR(s.altitude_m, 1.23, 0.005);
  EXPECT_NEAR(s.voltage_v, 11.5, 0.05);
  EXPECT_EQ(d.status[0], 0x01);  // the FC's own external-control flag is kept
}

TEST(SilFlightCtrl, ByteCorruptionAltersTheRequestedFraction) {
  Wire clean, noisy;
  noisy.fc.setByteCorruption(0.01);
  clean.runUntil(10.0);
  noisy.runUntil(10.0);
  EXPECT_EQ(clean.fc.stats().corrupted_bytes_sent, 0u);
  EXPECT_EQ(clean.rx.stats().totalRejectedFrames(), 0u);
  // About 612 D frames of 94 bytes: 1% of 57.6 kB corrupted (binomial, 3 sigma = 71).
  const double n = static_cast<double>(noisy.bytes);
  EXPECT_NEAR(static_cast<double>(noisy.fc.stats().corrupted_bytes_sent), 0.01 * n,
              3.0 * std::sqrt(0.01 * n) + 1.0);
  // A frame with one altered byte has P = 1 - 0.99^94 = 61% of being hit: the decoder
  // delivers the clean ones and counts the rest (CRC, framing), it never delivers a bad one.
  const int good = noisy.debugFrames();
  EXPECT_GT(good, 0.25 * clean.debugFrames());
  EXPECT_LT(good, 0.55 * clean.debugFrames());
  EXPECT_GT(noisy.rx.stats().totalRejectedFrames(), 0.3 * clean.debugFrames());
  for (const auto& f : noisy.frames) {
    if (f.command != 'D') continue;
    DebugOut d;
    ASSERT_TRUE(DebugOut::unpack(f.payload, d));
    const FlightCtrlSample s = sampleFromDebug(d, AnalogMap());
    EXPECT_NEAR(s.acc_z_mps2, -9.80665, 0.2);  // the FC's own hover model: every frame intact
  }
  // Bad input: out of range is clamped, NaN turns it off.
  noisy.fc.setByteCorruption(3.0);
  EXPECT_DOUBLE_EQ(noisy.fc.byteCorruption(), 1.0);
  noisy.fc.setByteCorruption(std::nan(""));
  EXPECT_DOUBLE_EQ(noisy.fc.byteCorruption(), 0.0);
}
