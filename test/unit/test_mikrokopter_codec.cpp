// MikroKopter frame codec: hand-computed frames, round trips on random payloads of 0-200 bytes,
// and every malformed frame rejected with its reason.
#include <gtest/gtest.h>

#include <random>

#include "pole_quad/mikrokopter/frame_codec.h"
#include "pole_quad/mikrokopter/messages.h"

using namespace pole_quad::mikrokopter;

TEST(MikroKopterCodec, HandComputedFrames) {
  // '#'+'b'+'v' = 251 = 3*64 + 59 -> '@' 'x'.
  EXPECT_EQ(encodeFrame(kFlightCtrl, 'v', {}), "#bv@x\r");
  // {1}: 0, 16, 0, 0 -> "=M=="; CRC 493 = 7*64 + 45 -> 'D' 'j'.
  EXPECT_EQ(encodeFrame(kFlightCtrl, 'd', {1}), "#bd=M==Dj\r");
  std::string s;
  const uint8_t bytes[3] = {0x01, 0x02, 0x03};
  encodePayload(bytes, 3, s);
  EXPECT_EQ(s, "=ME@");
  const uint8_t ff[3] = {0xff, 0xff, 0xff};
  s.clear();
  encodePayload(ff, 3, s);
  EXPECT_EQ(s, "||||");  // '=' + 63
}

TEST(MikroKopterCodec, FrameLengthsAndWireTime) {
  EXPECT_EQ(frameBytes(DebugOut::kSize), 94u);
  EXPECT_EQ(frameBytes(ExternControl::kSize), 22u);
  EXPECT_NEAR(wireTimeS(94, 57600), 0.016319, 1e-6);  // the issue's 16.3 ms
}

TEST(MikroKopterCodec, RandomRoundTrip0To200Bytes) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> byte(0, 255), addr(0, kMaxAddress);
  for (std::size_t n = 0; n <= 200; ++n) {
    for (int rep = 0; rep < 5; ++rep) {
      std::vector<uint8_t> p(n);
      for (auto& b : p) b = static_cast<uint8_t>(byte(rng));
      const uint8_t a = static_cast<uint8_t>(addr(rng));
      const char c = static_cast<char>('A' + rep);
      const std::string f = encodeFrame(a, c, p);
      ASSERT_EQ(f.size(), frameBytes(n));
      Frame out;
      ASSERT_EQ(decodeFrame(f, out), FrameError::kNone) << "n=" << n;
      EXPECT_EQ(out.address, a);
      EXPECT_EQ(out.command, c);
      // 3 * (chars / 4) bytes come back: the payload, then zero pad bytes.
      ASSERT_EQ(out.payload.size(), 3 * ((n + 2) / 3));
      for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(out.payload[i], p[i]);
      for (std::size_t i = n; i < out.payload.size(); ++i) ASSERT_EQ(out.payload[i], 0);
    }
  }
}

TEST(MikroKopterCodec, EverySingleCharacterChangeIsRejected) {
  // Changing any one character of a frame by +1 changes the sum: CRC must catch it (or the
  // frame becomes structurally invalid); it must never decode as valid.
  const std::string f = encodeFrame(kFlightCtrl, 'D', DebugOut().pack());
  for (std::size_t i = 1; i + 1 < f.size(); ++i) {
    std::string g = f;
    g[i] = static_cast<char>(g[i] + 1);
    Frame out;
    EXPECT_NE(decodeFrame(g, out), FrameError::kNone) << "position " << i;
  }
}

TEST(MikroKopterCodec, MalformedFramesGiveTheirReason) {
  Frame out;
  EXPECT_EQ(decodeFrame(std::string("#bv@"), out), FrameError::kTooShort);
  EXPECT_EQ(decodeFrame(std::string(""), out), FrameError::kTooShort);
  EXPECT_EQ(decodeFrame(std::string("!bv@x\r"), out), FrameError::kNoStart);
  EXPECT_EQ(decodeFrame(std::string("#bv@y\r"), out), FrameError::kBadCrc);
  // CRC characters outside '='..'|' are a CRC failure, not an out-of-range read.
  EXPECT_EQ(decodeFrame(std::string("#bv\x01\x02\r"), out), FrameError::kBadCrc);
  // Valid CRC over a payload of 3 characters (not a multiple of 4).
  auto withCrc = [](std::string body) {
    const uint16_t crc = frameCrc(body.data(), body.size());
    body.push_back(static_cast<char>('=' + crc / 64));
    body.push_back(static_cast<char>('=' + crc % 64));
    return body + "\r";
  };
  EXPECT_EQ(decodeFrame(withCrc("#bD==="), out), FrameError::kBadLength);
  EXPECT_EQ(decodeFrame(withCrc("#bD===~"), out), FrameError::kBadCharacter);  // '~' > '|'
  EXPECT_EQ(decodeFrame(withCrc("#bD<==="), out), FrameError::kBadCharacter);  // '<' < '='
  EXPECT_EQ(decodeFrame(withCrc("#{D===="), out), FrameError::kBadAddress);
  EXPECT_EQ(decodeFrame(withCrc("#bD===="), out), FrameError::kNone);
  std::vector<uint8_t> bytes;
  EXPECT_EQ(decodePayload("=M=", 3, bytes), FrameError::kBadLength);
  EXPECT_TRUE(bytes.empty());
}

TEST(MikroKopterMessages, PackUnpackAndShortPayloads) {
  ExternControl e;
  e.nick = -100;
  e.roll = 55;
  e.yaw = -1;
  e.gas = 200;
  e.frame = 9;
  e.config = 1;
  ASSERT_EQ(e.pack().size(), ExternControl::kSize);
  Frame f;
  ASSERT_EQ(decodeFrame(encodeFrame(kFlightCtrl, 'b', e.pack()), f), FrameError::kNone);
  ASSERT_EQ(f.payload.size(), 12u);  // 11 bytes + 1 pad
  ExternControl back;
  ASSERT_TRUE(ExternControl::unpack(f.payload, back));
  EXPECT_EQ(back.nick, -100);
  EXPECT_EQ(back.roll, 55);
  EXPECT_EQ(back.yaw, -1);
  EXPECT_EQ(back.gas, 200);
  EXPECT_EQ(back.frame, 9);
  EXPECT_TRUE(back.valid());
  // A payload shorter than the struct is refused, not read past its end.
  EXPECT_FALSE(ExternControl::unpack(std::vector<uint8_t>(10), back));
  DebugOut d;
  EXPECT_FALSE(DebugOut::unpack(std::vector<uint8_t>(65), d));
  d.analog[0] = -1234;
  d.analog[31] = 32767;
  d.status[1] = 0x80;
  DebugOut d2;
  ASSERT_TRUE(DebugOut::unpack(d.pack(), d2));
  EXPECT_EQ(d2.analog[0], -1234);
  EXPECT_EQ(d2.analog[31], 32767);
  EXPECT_EQ(d2.status[1], 0x80);
  // Little endian on the wire.
  EXPECT_EQ(d.pack()[2], 0x2e);  // -1234 = 0xfb2e
  EXPECT_EQ(d.pack()[3], 0xfb);
  AnalogLabel l;
  l.index = 5;
  l.label = "Height Value";
  AnalogLabel l2;
  ASSERT_TRUE(AnalogLabel::unpack(l.pack(), l2));
  EXPECT_EQ(l2.index, 5);
  EXPECT_EQ(l2.label, "Height Value");
  VersionInfo v{0, 84, 11, 0, 2, {0, 0, 0, 0, 0}};
  EXPECT_EQ(v.toString(), "0.84c (protocol 11.0)");
}
