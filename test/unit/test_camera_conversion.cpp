// Pixel conversion to mono8, the monotonic->ROS clock offset estimator, the frame stamper and
// the sequence-gap counter: the ROS-free pieces between the V4L2 buffer and the published image.
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "pole_quad/camera/clock_offset_estimator.h"
#include "pole_quad/camera/frame_stamper.h"
#include "pole_quad/camera/pixel_conversion.h"
#include "pole_quad/camera/sequence_gap_counter.h"

using namespace pole_quad::camera;

TEST(CameraConversion, FourccNames) {
  EXPECT_EQ("YUYV", fourccToString(kFourccYuyv));
  EXPECT_EQ("GREY", fourccToString(kFourccGrey));
  EXPECT_EQ("?AB?", fourccToString(fourcc('\x01', 'A', 'B', '\x7f')));
  EXPECT_TRUE(isConvertibleToMono8(kFourccYuyv));
  EXPECT_FALSE(isConvertibleToMono8(fourcc('M', 'J', 'P', 'G')));
}

TEST(CameraConversion, YuyvKeepsLumaAndHonoursStride) {
  const int w = 6, h = 3, stride = 16;  // 12 bytes of pixels + 4 of padding per row
  std::vector<uint8_t> raw(stride * h, 0xEE);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      raw[y * stride + 2 * x] = static_cast<uint8_t>(10 * y + x);
      raw[y * stride + 2 * x + 1] = static_cast<uint8_t>(200 + x);  // chroma: ignored
    }
  }
  cv::Mat out(h, w, CV_8UC1, cv::Scalar(0));
  const uint8_t* storage = out.data;
  // The last row needs only its 12 pixel bytes, not the padding.
  ASSERT_TRUE(convertToMono8(raw.data(), raw.size() - 4, kFourccYuyv, w, h, stride, &out));
  EXPECT_EQ(storage, out.data) << "converted into a new buffer instead of in place";
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) EXPECT_EQ(10 * y + x, out.at<uint8_t>(y, x));
  }
}

TEST(CameraConversion, GreyIsCopiedRowByRow) {
  const int w = 5, h = 2, stride = 8;
  std::vector<uint8_t> raw(stride * h, 0xEE);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) raw[y * stride + x] = static_cast<uint8_t>(x * y + 1);
  }
  cv::Mat out;
  ASSERT_TRUE(convertToMono8(raw.data(), raw.size(), kFourccGrey, w, h, stride, &out));
  ASSERT_EQ(CV_8UC1, out.type());
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) EXPECT_EQ(x * y + 1, out.at<uint8_t>(y, x));
  }
}

TEST(CameraConversion, BadInputsAreRefusedAndLeaveTheOutputAlone) {
  std::vector<uint8_t> raw(320 * 240 * 2, 1);
  cv::Mat out(240, 320, CV_8UC1, cv::Scalar(7));
  // A short frame (truncated USB transfer): one byte missing.
  EXPECT_FALSE(convertToMono8(raw.data(), raw.size() - 1, kFourccYuyv, 320, 240, 0, &out));
  // A format with no mono8 path.
  EXPECT_FALSE(
      convertToMono8(raw.data(), raw.size(), fourcc('M', 'J', 'P', 'G'), 320, 240, 0, &out));
  // A stride smaller than a row.
  EXPECT_FALSE(convertToMono8(raw.data(), raw.size(), kFourccYuyv, 320, 240, 100, &out));
  // Null data and empty sizes.
  EXPECT_FALSE(convertToMono8(nullptr, raw.size(), kFourccYuyv, 320, 240, 0, &out));
  EXPECT_FALSE(convertToMono8(raw.data(), raw.size(), kFourccYuyv, 0, 240, 0, &out));
  EXPECT_EQ(7, out.at<uint8_t>(0, 0));
}

TEST(CameraClockOffset, RecoversTheOffsetWithinTheNarrowestBracket) {
  // Monotonic time near 5000 s since boot, ROS (wall) time near 1.77e9 s.
  const double true_offset = 1.77e9 - 5000.0 + 0.123456;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> bracket(2e-6, 2e-3);  // preemption widens some
  std::uniform_real_distribution<double> where(0.0, 1.0);
  ClockOffsetEstimator est(64);
  EXPECT_FALSE(est.valid());
  double mono = 5000.0;
  for (int i = 0; i < 200; ++i) {
    mono += 0.01;
    const double width = bracket(rng);
    const double read_at = mono + where(rng) * width;  // the ROS clock read inside the bracket
    ASSERT_TRUE(est.addSample(mono, read_at + true_offset, mono + width));
  }
  ASSERT_TRUE(est.valid());
  EXPECT_EQ(64u, est.sampleCount());
  // The error is bounded by the half bracket of the chosen sample (double rounding ~2.4e-7 s
  // at 1.8e9 s adds to it).
  EXPECT_LE(std::abs(est.offsetS() - true_offset), est.uncertaintyS() + 1e-6);
  EXPECT_LT(est.uncertaintyS(), 1e-4);  // 64 samples: one bracket is narrower than 0.2 ms
  EXPECT_NEAR(5100.0 + true_offset, est.toRos(5100.0), est.uncertaintyS() + 1e-6);
  EXPECT_EQ(0, est.jumps());
}

TEST(CameraClockOffset, WallClockStepIsFollowedAtOnce) {
  ClockOffsetEstimator est(64, 0.05);
  for (int i = 0; i < 10; ++i) est.addSample(i, 1000.0 + i + 1e-6, i + 2e-6);
  EXPECT_NEAR(1000.0, est.offsetS(), 2e-6);
  // The wall clock is set 2 s ahead (NTP step); the next sample has a wide bracket, yet the
  // old, narrow samples must not keep the stale offset.
  est.addSample(10.0, 1012.0 + 1e-3, 10.002);
  EXPECT_EQ(1, est.jumps());
  EXPECT_NEAR(1002.0, est.offsetS(), 2e-3);
  EXPECT_EQ(1u, est.sampleCount());
}

TEST(CameraClockOffset, InvalidSamplesAreIgnored) {
  ClockOffsetEstimator est;
  ASSERT_TRUE(est.addSample(1.0, 101.0, 1.0));
  EXPECT_FALSE(est.addSample(2.0, 102.5, 1.9));  // inverted bracket
  EXPECT_FALSE(est.addSample(std::numeric_limits<double>::quiet_NaN(), 5.0, 6.0));
  EXPECT_FALSE(est.addSample(1.0, std::numeric_limits<double>::infinity(), 1.0));
  EXPECT_DOUBLE_EQ(100.0, est.offsetS());
  EXPECT_EQ(1u, est.sampleCount());
}

TEST(CameraSequence, GapsWrapAndRestarts) {
  SequenceGapCounter c;
  EXPECT_EQ(0u, c.update(17));  // the first frame counts no gap, whatever its number
  EXPECT_EQ(0u, c.update(18));
  EXPECT_EQ(2u, c.update(21));
  EXPECT_EQ(2u, c.dropped());
  // Wrap-around of the 32-bit counter is a normal step.
  SequenceGapCounter w;
  w.update(0xFFFFFFFEu);
  EXPECT_EQ(0u, w.update(0xFFFFFFFFu));
  EXPECT_EQ(0u, w.update(0u));
  EXPECT_EQ(1u, w.update(2u));
  // Backwards or repeated: a new numbering, not four billion drops.
  EXPECT_EQ(0u, c.update(3));
  EXPECT_EQ(0u, c.update(3));
  EXPECT_EQ(2u, c.restarts());
  EXPECT_EQ(2u, c.dropped());
  // After reset() (stream restarted) the first number counts no gap.
  c.reset();
  EXPECT_EQ(0u, c.update(1000));
  EXPECT_EQ(6u, c.delivered());
}

TEST(CameraFrameStamper, CaptureStampsAreConvertedToRosTime) {
  // Monotonic clock near 4000 s since boot; ROS time = monotonic + offset.
  const double offset = 1.7e9 + 0.25;
  FrameStamper stamper;
  FrameInfo info;
  info.clock = StampClock::kMonotonic;
  double previous = 0.0;
  for (int n = 0; n < 100; ++n) {
    const double capture = 4000.0 + 0.01 * n;
    const double receipt = capture + 0.012 + 0.001 * (n % 3);  // USB transfer + wake-up
    const double bracket = (n % 5 == 1) ? 5e-4 : 3e-6;         // some readings preempted
    const double read_at = receipt + bracket * (n % 7) / 6.0;  // anywhere inside the bracket
    info.stamp_s = capture;
    const auto r = stamper.stamp(info, receipt, read_at + offset, receipt + bracket);
    ASSERT_TRUE(r.from_capture) << n;
    // 3 us brackets bound the error; 2.4e-7 s is double rounding at 1.7e9 s.
    EXPECT_NEAR(capture + offset, r.stamp_s, 2e-6) << n;
    EXPECT_NEAR(read_at - capture, r.latency_s, 2e-6) << n;  // against the ROS reading
    if (n > 0) {
      EXPECT_GT(r.stamp_s, previous) << "stamps must increase";
    }
    previous = r.stamp_s;
  }
  EXPECT_EQ(0u, stamper.fallbacks());
}

TEST(CameraFrameStamper, StampsOnNoKnownClockOrOutOfBoundsUseTheReceipt) {
  FrameStamper stamper(1.0, 0.005);
  FrameInfo info;
  info.clock = StampClock::kUnknown;  // e.g. a driver stamping with gettimeofday
  info.stamp_s = 1.7e9;
  auto r = stamper.stamp(info, 100.0, 500.0, 100.0);
  EXPECT_FALSE(r.from_capture);
  EXPECT_DOUBLE_EQ(500.0, r.stamp_s);
  info.clock = StampClock::kMonotonic;
  info.stamp_s = 98.5;  // 1.5 s before receipt: not this frame's capture time
  r = stamper.stamp(info, 100.0, 500.0, 100.0);
  EXPECT_FALSE(r.from_capture);
  EXPECT_DOUBLE_EQ(500.0, r.stamp_s);
  info.stamp_s = 100.1;  // in the future of its own receipt
  r = stamper.stamp(info, 100.0, 500.0, 100.0);
  EXPECT_FALSE(r.from_capture);
  info.stamp_s = 99.99;  // 10 ms old: fine
  r = stamper.stamp(info, 100.0, 500.0, 100.0);
  EXPECT_TRUE(r.from_capture);
  EXPECT_NEAR(499.99, r.stamp_s, 1e-9);
  EXPECT_EQ(3u, stamper.fallbacks());
}
